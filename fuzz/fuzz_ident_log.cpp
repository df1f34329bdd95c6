// Harness: the identification log of `exoleg identify --input LOG.csv`
// (src/commands/identify_log.hpp: parse_log, the text identify gets from io/bounded_read.hpp;
// then the library's checks, ident::validate and ident::identify_log, whose errors
// describe_log_error words). Input: the CSV text. Contract: rejected by the reader ->
// UsageError starting with "--input: " naming the missing column ("no column 't'"), the line
// ("--input: log.csv:N: ", the CSV reader's one format) or the emptiness; rejected by the library -> a message starting with "--input: "
// that names the line of the offending sample (t not increasing, sampling not uniform) or the
// quantity (samples, motion, regressor); accepted -> every value finite, t strictly increasing
// and uniform within 1 %, the angles moving by at least kMinMotion, and an identification that
// is finite or an error worded as above. The same text is read as a 2-link log (theta1, theta2,
// tau1, tau2) and as a 3-link one (`exoleg identify --links 3`: theta1..3, tau1..3).
#include <cmath>
#include <string>

#include "commands/identify_log.hpp"
#include "harness.hpp"

namespace {

bool starts_with(const std::string& s, const char* prefix) { return s.rfind(prefix, 0) == 0; }
bool contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

/// The contract for a log of N joints.
template <int N>
void check_log(const std::string& text) {
  namespace id = exoleg::ident;
  exoleg::cli::JointLogFile<N> f;
  try {
    if constexpr (N == 2) {
      f = exoleg::cli::parse_log(text, "log.csv");
    } else {
      f = exoleg::cli::parse_log3(text, "log.csv");
    }
  } catch (const exoleg::cli::UsageError& e) {
    const std::string m = e.what();
    EXOLEG_FUZZ_CHECK(starts_with(m, "--input: "), m);
    EXOLEG_FUZZ_CHECK(starts_with(m, "--input: log.csv:") || contains(m, "has no column '") ||
                          contains(m, "is empty") || contains(m, " rows"),
                      m);
    return;
  }
  const id::JointLog<N>& log = f.log;
  const std::size_t n = log.t.size();
  EXOLEG_FUZZ_CHECK(f.line.size() == n && log.q.size() == n && log.tau.size() == n &&
                        (log.qd.empty() || log.qd.size() == n),
                    text);
  for (std::size_t i = 0; i < n; ++i) {
    EXOLEG_FUZZ_CHECK(std::isfinite(log.t[i]) && log.q[i].allFinite() && log.tau[i].allFinite() &&
                          (log.qd.empty() || log.qd[i].allFinite()),
                      text);
    EXOLEG_FUZZ_CHECK(f.line[i] >= 2 && (i == 0 || f.line[i] > f.line[i - 1]), text);
  }
  if (const exoleg::Error e = id::validate(log)) {
    const std::string m = exoleg::cli::describe_log_error(e, f.line, "log.csv");
    EXOLEG_FUZZ_CHECK(starts_with(m, "--input: "), m);
    const std::string field = e.field == nullptr ? "" : e.field;
    if (e.code == exoleg::Errc::bad_row) {  // t not increasing, or dt (sampling) not uniform
      EXOLEG_FUZZ_CHECK(field == "t" || field == "dt", m);
      EXOLEG_FUZZ_CHECK(e.index_kind == exoleg::IndexKind::row, m);
      const auto i = static_cast<std::size_t>(e.index);
      EXOLEG_FUZZ_CHECK(e.index >= 1 && i < n, m);
      EXOLEG_FUZZ_CHECK(contains(m, "--input: log.csv:" + std::to_string(f.line[i]) + ": "), m);
      if (field == "t") EXOLEG_FUZZ_CHECK(!(log.t[i] > log.t[i - 1]), m);
    } else {
      EXOLEG_FUZZ_CHECK(field == "samples" || field == "motion", m);
    }
    return;
  }
  EXOLEG_FUZZ_CHECK(static_cast<long>(n) >= id::kMinSamples + 2 * id::kFilterOrder, text);
  const double dt = (log.t[n - 1] - log.t[0]) / static_cast<double>(n - 1);
  Eigen::Matrix<double, N, 1> lo = log.q[0], hi = log.q[0];
  for (std::size_t i = 1; i < n; ++i) {
    EXOLEG_FUZZ_CHECK(log.t[i] > log.t[i - 1], text);
    EXOLEG_FUZZ_CHECK(std::abs(log.t[i] - log.t[i - 1] - dt) <= id::kSamplingTolerance * dt, text);
    lo = lo.cwiseMin(log.q[i]);
    hi = hi.cwiseMax(log.q[i]);
  }
  EXOLEG_FUZZ_CHECK((hi - lo).maxCoeff() >= id::kMinMotion, text);
  const double fs = id::sampling_rate(log);
  EXOLEG_FUZZ_CHECK(std::isfinite(fs) && fs > 0, text);
  // The identification itself (no prior): finite, or an error worded for the user.
  const auto r = id::identify_log<id::kBaseParametersOf<N>>(log);
  if (!r.ok()) {
    const std::string m = exoleg::cli::describe_log_error(r.error(), f.line, "log.csv");
    EXOLEG_FUZZ_CHECK(starts_with(m, "--input: "), m);
    return;
  }
  const auto& est = r.value().estimate;
  EXOLEG_FUZZ_CHECK(est.theta.allFinite() && est.std_errors.allFinite(), text);
  EXOLEG_FUZZ_CHECK(est.condition_number >= 1 && est.condition_number <= id::kMaxConditionNumber,
                    text);
}

}  // namespace

EXOLEG_FUZZ_TARGET(ident_log) {
  exoleg::fuzz::Input in(data, size);
  const std::string text = in.rest();
  check_log<2>(text);
  check_log<3>(text);
  return 0;
}
