// exoleg identify: the library's errors about a log as the CLI's one line
// (commands/identify_log.hpp).
#include "commands/identify_log.hpp"

#include <cmath>
#include <cstdio>
#include <string>

#include "io/csv_reader.hpp"

namespace exoleg::cli {

std::string describe_log_error(const Error& e, const std::vector<long>& lines,
                               const std::string& path) {
  const std::string field = e.field == nullptr ? "" : e.field;
  // A bad row's index is its sample; blank lines are skipped, so its line is looked up. The
  // message begins as the CSV reader's do: "--input: FILE:LINE: ".
  const auto at_line = [&] {
    const auto i = static_cast<std::size_t>(e.index >= 0 ? e.index : 0);
    return where_in_file("--input", path,
                         i < lines.size() ? lines[i] : static_cast<long>(i) + 2);
  };
  char buf[256];
  if (field == "samples" && (e.code == Errc::out_of_range || e.code == Errc::decimated)) {
    std::snprintf(buf, sizeof buf, "has too few samples (%.0f%s; at least %.0f are needed)",
                  e.value, e.code == Errc::decimated ? " after filtering and decimation" : "",
                  e.min);
    return "--input: '" + path + "' " + buf;
  }
  if (e.code == Errc::bad_row) {
    if (!std::isfinite(e.value)) return at_line() + "a value is not finite";
    if (field == "t") return at_line() + "t must increase";
    if (field == "dt") {
      return at_line() + "the sampling interval is not uniform (allowed: within 1 % of the mean)";
    }
  }
  if (field == "motion") {
    std::snprintf(buf, sizeof buf,
                  "the leg does not move (angle range %.3g rad; at least %.3g rad needed)", e.value,
                  e.min);
    return "--input: '" + path + "': " + buf;
  }
  if (field == "regressor") {
    std::snprintf(buf, sizeof buf,
                  "the log does not excite every parameter (condition number %.3g; at most %.3g "
                  "without a prior): give --height and --mass for a prior, or log a richer "
                  "motion (exoleg excite)",
                  e.value, ident::kMaxConditionNumber);
    return "--input: '" + path + "': " + buf;
  }
  if (field == "cutoff") {
    std::snprintf(buf, sizeof buf,
                  "--cutoff: %g Hz; allowed (0, %g) Hz (a quarter of the log's "
                  "sampling rate)",
                  e.value, e.max);
    return buf;
  }
  return "--input: '" + path + "': " + to_string(e);
}

}  // namespace exoleg::cli
