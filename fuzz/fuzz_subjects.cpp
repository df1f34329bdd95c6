// Harness: the subjects CSV of `exoleg batch --subjects FILE` (src/commands/batch_subjects.hpp:
// parse_subjects, the text batch gets from io/bounded_read.hpp). Input: the CSV text.
// Contract: rejected -> UsageError "--subjects: subjects.csv:LINE: ..." (the CSV reader's one
// format) naming the column, the field count or the out-of-range field (height, mass,
// initial_state, torque), or "--subjects: 'subjects.csv' has no header line or no subject
// rows"; accepted -> at least one case, each
// with a finite subject and problem within the documented ranges (validate), the shared
// options and end time kept, and a leg model that builds (the batch cannot fail later on it).
#include <cctype>
#include <cmath>
#include <string>
#include <vector>

#include "commands/batch_subjects.hpp"
#include "harness.hpp"

namespace {

bool names_what(const std::string& m) {
  static const char* const kWords[] = {"column", "fields", "subjects",      "height",
                                       "mass",   "torque", "initial_state", "header"};
  for (const char* w : kWords) {
    if (m.find(w) != std::string::npos) return true;
  }
  return false;
}

}  // namespace

EXOLEG_FUZZ_TARGET(subjects) {
  exoleg::fuzz::Input in(data, size);
  const std::string text = in.rest();
  exoleg::SimulationProblem<double> base;
  base.t_end = 1;
  base.dt_out = 0.01;
  const exoleg::ModelOptions<double> options{};
  std::vector<exoleg::BatchCase<double>> cases;
  try {
    cases = exoleg::cli::parse_subjects(text, "subjects.csv", base, options);
  } catch (const exoleg::cli::UsageError& e) {
    const std::string m = e.what();
    if (m.rfind("--subjects: 'subjects.csv' has no header line or no subject rows", 0) == 0) {
      return 0;
    }
    const std::string prefix = "--subjects: subjects.csv:";
    EXOLEG_FUZZ_CHECK(m.rfind(prefix, 0) == 0, m);
    std::size_t i = prefix.size();
    while (i < m.size() && std::isdigit(static_cast<unsigned char>(m[i])) != 0) ++i;
    EXOLEG_FUZZ_CHECK(i > prefix.size() && m.compare(i, 2, ": ") == 0, m);
    EXOLEG_FUZZ_CHECK(names_what(m.substr(i)), m);
    return 0;
  }
  EXOLEG_FUZZ_CHECK(!cases.empty(), text);
  for (const exoleg::BatchCase<double>& c : cases) {
    EXOLEG_FUZZ_CHECK(std::isfinite(c.subject.height) && std::isfinite(c.subject.mass), text);
    EXOLEG_FUZZ_CHECK(c.problem.initial_state.allFinite() && c.problem.torque.constant.allFinite(),
                      text);
    EXOLEG_FUZZ_CHECK(!exoleg::validate(c.subject), text);
    EXOLEG_FUZZ_CHECK(!exoleg::validate(c.problem), text);
    EXOLEG_FUZZ_CHECK(c.problem.t_end == base.t_end && c.problem.dt_out == base.dt_out, text);
    EXOLEG_FUZZ_CHECK(exoleg::try_make_leg_model(c.subject, c.model_options).ok(), text);
  }
  return 0;
}
