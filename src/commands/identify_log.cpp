// exoleg identify: the log CSV of --input from its text (commands/identify_log.hpp), read by
// the CLI's one CSV reader (io/csv_reader.hpp).
#include "commands/identify_log.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "io/csv_reader.hpp"

namespace exoleg::cli {

LogFile parse_log(const std::string& content, const std::string& path) {
  CsvReader csv(content, path, "--input");
  if (!csv.read_header()) throw UsageError("--input: '" + path + "' is empty");
  const std::vector<std::string>& header = csv.header();
  const char* required[] = {"t", "theta1", "theta2", "tau1", "tau2"};
  long c[5];
  for (int i = 0; i < 5; ++i) {
    c[i] = csv.column(required[i]);
    if (c[i] < 0) {
      throw UsageError("--input: '" + path + "' has no column '" + required[i] +
                       "' (the header must name t, theta1, theta2, tau1, tau2; omega1, omega2 "
                       "optional)");
    }
  }
  const long w1 = csv.column("omega1"), w2 = csv.column("omega2");
  const bool has_qd = w1 >= 0 && w2 >= 0;
  long need = *std::max_element(c, c + 5);
  if (has_qd) need = std::max(need, std::max(w1, w2));
  LogFile file;
  ident::SessionLog& log = file.log;
  while (csv.next_row()) {
    if (log.t.size() >= kMaxLogRows) {
      throw UsageError("--input: '" + path + "' has more than " + std::to_string(kMaxLogRows) +
                       " rows");
    }
    const std::vector<std::string>& f = csv.fields();
    if (static_cast<long>(f.size()) <= need) csv.fail("too few columns");
    const std::string where = csv.where() + "column ";
    auto num = [&](long col) {
      const auto i = static_cast<std::size_t>(col);
      return parse_number(f[i], where + header[i]);
    };
    log.t.push_back(num(c[0]));
    log.q.emplace_back(num(c[1]), num(c[2]));
    log.tau.emplace_back(num(c[3]), num(c[4]));
    if (has_qd) log.qd.emplace_back(num(w1), num(w2));
    file.line.push_back(csv.line());
  }
  return file;
}

std::string describe_log_error(const Error& e, const LogFile& file, const std::string& path) {
  const std::string field = e.field == nullptr ? "" : e.field;
  // A bad row's index is its sample; blank lines are skipped, so its line is looked up. The
  // message begins as the CSV reader's do: "--input: FILE:LINE: ".
  const auto at_line = [&] {
    const auto i = static_cast<std::size_t>(e.index >= 0 ? e.index : 0);
    return where_in_file("--input", path,
                         i < file.line.size() ? file.line[i] : static_cast<long>(i) + 2);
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
