// exoleg io: the run an animation draws (io/animation_run.hpp), read by the one CSV reader.
#include "io/animation_run.hpp"

#include <algorithm>
#include <cstdio>

#include "io/bounded_read.hpp"
#include "io/csv_reader.hpp"
#include "io/error.hpp"
#include "io/number.hpp"

namespace exoleg::io {

AnimationRun parse_animation_run(const std::string& text, const std::string& path,
                                 const std::string& option, int joints) {
  if (joints != 2 && joints != 3) {
    throw InputError(option + ": a leg of " + std::to_string(joints) +
                     " joints; allowed: 2 (knee, ankle) or 3 (hip, knee, ankle)");
  }
  CsvReader csv(text, path, option);
  if (!csv.read_header()) {
    throw InputError(option + ": '" + path + "' is empty (expected a CSV with a header line)");
  }
  // The columns of one group, for joints 1..N: "theta" -> theta1, theta2[, theta3].
  auto group = [joints](const std::string& stem) {
    std::vector<std::string> g;
    for (int j = 1; j <= joints; ++j) g.push_back(stem + std::to_string(j));
    return g;
  };
  AnimationRun run;
  std::vector<std::string> required = {"t"};
  for (const std::string& name : group("theta")) required.push_back(name);
  for (const std::string& name : required) {
    if (csv.column(name) < 0) {
      std::string needs;
      for (const std::string& r : required) needs += (needs.empty() ? "" : ", ") + r;
      throw InputError(option + ": '" + path + "' has no column " + name + " (needs " + needs +
                       ": a CSV of exoleg simulate or exoleg control" +
                       (joints == 3 ? " with --links 3)" : ")"));
    }
    run.columns.push_back(name);
  }
  // The optional groups are drawn only when every column of one is there.
  for (const char* stem : {"tau", "ref_theta"}) {
    const std::vector<std::string> g = group(stem);
    if (std::all_of(g.begin(), g.end(), [&csv](const std::string& n) {
          return csv.column(n) >= 0;
        })) {
      run.columns.insert(run.columns.end(), g.begin(), g.end());
    }
  }
  std::vector<std::size_t> index;
  for (const std::string& name : run.columns) {
    index.push_back(static_cast<std::size_t>(csv.column(name)));
  }
  const std::size_t width = run.columns.size();
  double t_prev = 0;
  while (csv.next_row()) {
    if (run.rows() >= kMaxAnimationRows) {
      throw InputError(option + ": '" + path + "' has more than " +
                       std::to_string(kMaxAnimationRows) + " rows");
    }
    csv.require_header_width();
    for (std::size_t c = 0; c < width; ++c) {
      run.values.push_back(
          parse_number(csv.fields()[index[c]], csv.where() + "column " + run.columns[c]));
    }
    const double t = run.values[run.values.size() - width];
    if (run.rows() > 1 && !(t > t_prev)) {
      char when[96];
      std::snprintf(when, sizeof when, "t must increase (t = %.9g s after %.9g s)", t, t_prev);
      csv.fail(std::string(when) + "; animate one run at a time");
    }
    t_prev = t;
  }
  if (run.rows() == 0) {
    throw InputError(option + ": '" + path + "' has a header but no data rows");
  }
  return run;
}

AnimationRun read_animation_run(const std::string& path, const std::string& option,
                                int joints) {
  return parse_animation_run(read_text_file(path, option), path, option, joints);
}

}  // namespace exoleg::io
