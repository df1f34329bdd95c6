// Harness: the subjects CSV of `exoleg batch --subjects FILE` (src/commands/batch_subjects.hpp:
// parse_subjects, the text batch gets from io/bounded_read.hpp), for the 2-link leg and the
// 3-link one (--links 3: the columns theta3, omega3, tau3). Input: the CSV text, read as both.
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

/// The contract for the leg of N joints.
template <int N>
void check_subjects(const std::string& text) {
  exoleg::SimulationProblem<double, N> base;
  base.t_end = 1;
  base.dt_out = 0.01;
  const typename exoleg::BatchLeg<double, N>::Options options{};
  std::vector<exoleg::BatchCase<double, N>> cases;
  try {
    cases = exoleg::cli::parse_subjects<N>(text, "subjects.csv", base, options);
  } catch (const exoleg::cli::UsageError& e) {
    const std::string m = e.what();
    if (m.rfind("--subjects: 'subjects.csv' has no header line or no subject rows", 0) == 0) {
      return;
    }
    const std::string prefix = "--subjects: subjects.csv:";
    EXOLEG_FUZZ_CHECK(m.rfind(prefix, 0) == 0, m);
    std::size_t i = prefix.size();
    while (i < m.size() && std::isdigit(static_cast<unsigned char>(m[i])) != 0) ++i;
    EXOLEG_FUZZ_CHECK(i > prefix.size() && m.compare(i, 2, ": ") == 0, m);
    EXOLEG_FUZZ_CHECK(names_what(m.substr(i)), m);
    return;
  }
  EXOLEG_FUZZ_CHECK(!cases.empty(), text);
  for (const exoleg::BatchCase<double, N>& c : cases) {
    EXOLEG_FUZZ_CHECK(std::isfinite(c.subject.height) && std::isfinite(c.subject.mass), text);
    EXOLEG_FUZZ_CHECK(c.problem.initial_state.allFinite() && c.problem.torque.constant.allFinite(),
                      text);
    EXOLEG_FUZZ_CHECK(!exoleg::validate(c.subject), text);
    EXOLEG_FUZZ_CHECK(!exoleg::validate(c.problem), text);
    EXOLEG_FUZZ_CHECK(c.problem.t_end == base.t_end && c.problem.dt_out == base.dt_out, text);
    const bool builds = exoleg::BatchLeg<double, N>::make(c.subject, c.model_options).ok();
    EXOLEG_FUZZ_CHECK(builds, text);
  }
}

}  // namespace

EXOLEG_FUZZ_TARGET(subjects) {
  exoleg::fuzz::Input in(data, size);
  const std::string text = in.rest();
  check_subjects<2>(text);
  check_subjects<3>(text);
  return 0;
}
