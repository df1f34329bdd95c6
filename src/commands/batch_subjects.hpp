// exoleg batch: the subjects CSV of --subjects, parsed from its text
// (commands/batch_subjects.cpp). Separate from commands/batch.cpp so that the fuzzer
// (fuzz/fuzz_subjects.cpp) reaches the reader.
#pragma once

#include <string>
#include <vector>

#include "common/cli.hpp"
#include "exoleg/sim/batch.hpp"

namespace exoleg::cli {

/// Largest number of subject rows of a subjects file.
inline constexpr std::size_t kMaxSubjects = 1000000;

/// The cases of a subjects file of a leg of N joints (2 or 3) from its text: a header naming
/// columns of height, mass [m, kg] (required), theta1, omega1, ..., thetaN, omegaN [rad, rad/s],
/// tau1 ... tauN [N m] (each at most once; those not named come from `base`), then one row per
/// subject; blank lines and lines starting with '#' are skipped. Every case has `model_options`
/// and `base` with its row's values, and passes validate(subject) and validate(problem) (the
/// subject's and the state's and torque's documented ranges). `path` names the file in the
/// messages. Throws UsageError "--subjects: PATH:LINE: ..." (io/csv_reader.hpp) naming the
/// column (unknown, twice, missing, a bad field: "column theta1") or the field count, or
/// "--subjects: 'PATH' has no header line or no subject rows". Instantiated for N = 2 and 3.
template <int N>
std::vector<BatchCase<double, N>> parse_subjects(
    const std::string& text, const std::string& path, const SimulationProblem<double, N>& base,
    const typename BatchLeg<double, N>::Options& model_options);

}  // namespace exoleg::cli
