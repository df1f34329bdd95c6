// exoleg io: the run an animation draws (io/animation_run.hpp), read by the one CSV reader.
#include "io/animation_run.hpp"

#include <cstdio>

#include "io/bounded_read.hpp"
#include "io/csv_reader.hpp"
#include "io/error.hpp"
#include "io/number.hpp"

namespace exoleg::io {

AnimationRun parse_animation_run(const std::string& text, const std::string& path,
                                 const std::string& option) {
  CsvReader csv(text, path, option);
  if (!csv.read_header()) {
    throw InputError(option + ": '" + path + "' is empty (expected a CSV with a header line)");
  }
  AnimationRun run;
  for (const char* name : {"t", "theta1", "theta2"}) {
    if (csv.column(name) < 0) {
      throw InputError(option + ": '" + path + "' has no column " + name +
                       " (needs t, theta1, theta2: a CSV of exoleg simulate or exoleg control)");
    }
    run.columns.emplace_back(name);
  }
  // The optional pairs are drawn only when both columns are there.
  const char* const pairs[][2] = {{"tau1", "tau2"}, {"ref_theta1", "ref_theta2"}};
  for (const auto& pair : pairs) {
    if (csv.column(pair[0]) >= 0 && csv.column(pair[1]) >= 0) {
      run.columns.emplace_back(pair[0]);
      run.columns.emplace_back(pair[1]);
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

AnimationRun read_animation_run(const std::string& path, const std::string& option) {
  return parse_animation_run(read_text_file(path, option), path, option);
}

}  // namespace exoleg::io
