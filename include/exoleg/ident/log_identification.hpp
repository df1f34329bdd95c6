// exoleg: from a logged session (time, angles, torques, optionally velocities) to the base
// parameters: zero-phase low-pass filtering and differentiation, the regressor of every
// sample (in SIMD lanes: batch.hpp), batch least squares with the prior (least_squares.hpp).
//
// The low-pass is a 4th-order Butterworth filter (bilinear transform with pre-warping, two
// biquad sections; Oppenheim and Schafer, "Discrete-Time Signal Processing", 3rd ed.,
// sec. 7.2), run forward and then backward ("filtfilt"; Gustafsson, IEEE Trans. Signal Proc.
// 44(4), 1996): zero phase, gain 1 / (1 + (f / f_c)^8), flat to 0.4 % up to f_c / 2. The angles
// (or, when the log has velocities, the velocities) are filtered and then differentiated by
// central differences; the measured torques are filtered by the same filter ("parallel
// filtering": both sides of tau = Y theta lose the same band, so the low-pass does not bias
// the inertias), and the equations are decimated to one every f_s / (2 f_c) samples, so that
// the residuals are nearly white and the standard errors of least_squares.hpp apply (Gautier,
// "Dynamic identification of robots with power model", ICRA 1997, sec. 4). The filter length
// L = 2 f_s / f_c samples (two periods of the cut-off, where the start-up transient has died
// out) is dropped at each end.
//
// The cut-off, unless given, is the one that predicts the measured torques best on data it was
// not fitted to: two-fold cross-validation over alternating blocks of one second (each half
// fitted without the prior, the other half's logged torques predicted; the sum of both joints'
// squared prediction errors), over cut-offs from f_s / 8 down to 0.5 Hz in steps of 2^(1/4);
// the highest cut-off whose error is within 2 % of the smallest is taken (the minimum is flat).
// Too low a cut-off distorts the motion, too high one lets the encoder noise through the double
// differentiation; both raise the prediction error (docs/identification.md).
//
// This is the desktop path (std::vector, double); the firmware uses rls.hpp.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>
#include <vector>

#include "exoleg/core/constants.hpp"
#include "exoleg/core/error.hpp"
#include "exoleg/ident/batch.hpp"
#include "exoleg/ident/least_squares.hpp"
#include "exoleg/ident/regressor.hpp"

namespace exoleg::ident {

/// A logged session of N joints: t [s] (increasing, uniformly sampled), q [rad], tau [N m], and
/// qd [rad/s] (empty when the log has no velocities).
template <int N>
struct JointLog {
  std::vector<double> t;
  std::vector<JointVector<double, N>> q;
  std::vector<JointVector<double, N>> tau;
  std::vector<JointVector<double, N>> qd;
};
/// The 2-link (knee, ankle) session log.
using SessionLog = JointLog<2>;
/// The 3-link (hip, knee, ankle) session log.
using SessionLog3 = JointLog<3>;

/// Order of the Butterworth low-pass (run twice: forward and backward).
inline constexpr int kFilterOrder = 4;
/// Fewest samples a log must keep after the filter's edges are dropped.
inline constexpr long kMinSamples = 200;
/// Fewest decimated samples (each two equations) per parameter.
inline constexpr long kMinSamplesPerParameter = 5;
/// Largest condition number of the column-scaled regressor accepted without a prior: above it
/// some combination of parameters is not excited (docs/identification.md).
inline constexpr double kMaxConditionNumber = 1e4;
/// Smallest range of each angle's motion [rad] below which the leg did not move at all.
inline constexpr double kMinMotion = 0.01;
/// Relative excess over the smallest cross-validated error within which the highest cut-off
/// is taken (choose_cutoff).
inline constexpr double kCutoffTolerance = 0.02;
/// Relative tolerance on the sampling interval's uniformity.
inline constexpr double kSamplingTolerance = 0.01;

/// Filter length L [samples] for cut-off fc [Hz] at sampling rate fs [Hz]: two periods of fc.
inline int filter_length(double fc, double fs) noexcept {
  return static_cast<int>(std::ceil(std::min(2 * fs / fc, 1e8)));
}

/// Decimation of the equations for cut-off fc [Hz] at sampling rate fs [Hz]: fs / (2 fc).
inline int decimation(double fc, double fs) noexcept {
  return std::max(1, static_cast<int>(std::floor(std::min(fs / (2 * fc), 1e8))));
}

/// Zero-phase 4th-order Butterworth low-pass of x (cut-off fc [Hz], rate fs [Hz], fc < fs / 2):
/// two biquads (pole pairs at Q = 1 / (2 cos(pi/8)) and 1 / (2 cos(3 pi/8))) forward, then
/// backward; each pass starts in the steady state of its first sample.
template <class V>
std::vector<V> filtfilt(const std::vector<V>& x, double fc, double fs) {
  const double K = std::tan(kPi * fc / fs);
  struct Biquad {
    double b0, b1, b2, a1, a2;
  };
  Biquad sections[2];
  const double Q[2] = {1 / (2 * std::cos(kPi / 8)), 1 / (2 * std::cos(3 * kPi / 8))};
  for (int s = 0; s < 2; ++s) {
    const double norm = 1 / (1 + K / Q[s] + K * K);
    const double b0 = K * K * norm;
    sections[s] = Biquad{b0, 2 * b0, b0, 2 * (K * K - 1) * norm, (1 - K / Q[s] + K * K) * norm};
  }
  std::vector<V> y = x;
  auto pass = [&](auto begin, auto end) {
    for (const Biquad& f : sections) {
      // Direct form II transposed, in the steady state of the first input.
      V z2 = (f.b2 - f.a2) * *begin;
      V z1 = (1 - f.b0) * *begin;
      for (auto it = begin; it != end; ++it) {
        const V in = *it;
        const V out = f.b0 * in + z1;
        z1 = f.b1 * in - f.a1 * out + z2;
        z2 = f.b2 * in - f.a2 * out;
        *it = out;
      }
    }
  };
  if (y.empty()) return y;
  pass(y.begin(), y.end());
  pass(y.rbegin(), y.rend());
  return y;
}

/// The filtered samples of a log of N joints: what the regressor needs, for samples
/// m .. n-1-m.
template <int N>
struct FilteredJointLog {
  std::vector<double> t;
  std::vector<JointVector<double, N>> q, qd, qdd;
  std::vector<JointVector<double, N>> tau;  ///< the measured torque, smoothed as the angles are
  std::vector<JointVector<double, N>> tau_raw;  ///< the measured torque as logged
  double cutoff_hz = 0;                  ///< [Hz]
  int filter_length = 0;                 ///< L: samples dropped at each end
  int stride = 1;                        ///< the equations use every stride-th sample (decimation)
};
/// The filtered 2-link log.
using FilteredLog = FilteredJointLog<2>;

/// Checks a log: sizes, finiteness, increasing and uniform time, enough samples, motion.
/// Errors: out_of_range "q", "qd" or "tau" (value: its length, allowed: t's length) when the
/// columns differ in length; out_of_range "samples" (too few); bad_row with `index` the sample
/// (IndexKind::row, from 0) and `field` the column: not finite (value NaN or inf, in "t", "q",
/// "qd" or "tau"), "t" not after the previous time (value t [s], min the previous t), "dt" the
/// sampling interval t[i] - t[i-1] outside 1 % of the mean (value and [min, max] [s]);
/// out_of_range "motion" (value: the largest angle range [rad], min kMinMotion).
template <int N>
Error validate(const JointLog<N>& log) noexcept {
  const std::size_t n = log.t.size();
  const auto nd = static_cast<double>(n);
  const std::pair<const char*, std::size_t> columns[] = {
      {"q", log.q.size()}, {"tau", log.tau.size()}, {"qd", log.qd.empty() ? n : log.qd.size()}};
  for (const auto& [name, size] : columns) {
    if (size != n) return Error{Errc::out_of_range, name, static_cast<double>(size), nd, nd, ""};
  }
  if (static_cast<long>(n) < kMinSamples + 2 * kFilterOrder) {
    return Error{Errc::out_of_range,
                 "samples",
                 static_cast<double>(n),
                 static_cast<double>(kMinSamples + 2 * kFilterOrder),
                 1e12,
                 ""};
  }
  constexpr double kInf = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < n; ++i) {
    const auto row = static_cast<long>(i);
    // The first non-finite value of the row, in the order t, q, qd, tau.
    auto nonfinite = [row](const char* name, double v) {
      return at(Error{Errc::bad_row, name, v, -kInf, kInf, ""}, row, IndexKind::row);
    };
    if (!std::isfinite(log.t[i])) return nonfinite("t", log.t[i]);
    for (int j = 0; j < N; ++j) {
      if (!std::isfinite(log.q[i](j))) return nonfinite("q", log.q[i](j));
      if (!log.qd.empty() && !std::isfinite(log.qd[i](j))) return nonfinite("qd", log.qd[i](j));
    }
    for (int j = 0; j < N; ++j) {
      if (!std::isfinite(log.tau[i](j))) return nonfinite("tau", log.tau[i](j));
    }
    if (i > 0 && !(log.t[i] > log.t[i - 1])) {
      return at(Error{Errc::bad_row, "t", log.t[i], log.t[i - 1], kInf, "s"}, row, IndexKind::row);
    }
  }
  const double dt = (log.t[n - 1] - log.t[0]) / static_cast<double>(n - 1);
  for (std::size_t i = 1; i < n; ++i) {
    const double interval = log.t[i] - log.t[i - 1];
    if (std::abs(interval - dt) > kSamplingTolerance * dt) {
      return at(Error{Errc::bad_row, "dt", interval, dt * (1 - kSamplingTolerance),
                      dt * (1 + kSamplingTolerance), "s"},
                static_cast<long>(i), IndexKind::row);
    }
  }
  JointVector<double, N> lo = log.q[0], hi = log.q[0];
  for (const JointVector<double, N>& q : log.q) {
    lo = lo.cwiseMin(q);
    hi = hi.cwiseMax(q);
  }
  const double motion = (hi - lo).maxCoeff();
  if (!(motion >= kMinMotion))
    return Error{Errc::out_of_range, "motion", motion, kMinMotion, kInf, "rad"};
  return Error{};
}

/// Mean sampling rate of a (valid) log [Hz].
template <int N>
double sampling_rate(const JointLog<N>& log) noexcept {
  return static_cast<double>(log.t.size() - 1) / (log.t.back() - log.t.front());
}

/// Filters a (valid) log with cut-off fc [Hz]: the angles (or the logged velocities) and the
/// torques through filtfilt(), then central differences D (qd = D q_f, qdd = D^2 q_f; or
/// qd = v_f, qdd = D v_f), whose own relative error (w dt)^2 / 12 is below 1e-4 for
/// w dt < 0.03. Keeps the samples L .. n - 1 - L (L = filter_length).
template <int N>
FilteredJointLog<N> filter_log(const JointLog<N>& log, double fc) {
  const double fs = sampling_rate(log);
  const double dt = 1 / fs;
  const bool has_qd = !log.qd.empty();
  FilteredJointLog<N> f;
  f.cutoff_hz = fc;
  f.filter_length = filter_length(fc, fs);
  f.stride = decimation(fc, fs);
  const std::size_t n = log.t.size();
  const std::size_t L = static_cast<std::size_t>(f.filter_length);
  if (n <= 2 * L + 2) return f;
  using V = JointVector<double, N>;
  const std::vector<V> qf = filtfilt(log.q, fc, fs);
  const std::vector<V> vf = has_qd ? filtfilt(log.qd, fc, fs) : qf;
  const std::vector<V> tf = filtfilt(log.tau, fc, fs);
  const std::size_t count = n - 2 * L;
  f.t.reserve(count);
  f.q.reserve(count);
  f.qd.reserve(count);
  f.qdd.reserve(count);
  f.tau.reserve(count);
  f.tau_raw.reserve(count);
  for (std::size_t i = L; i + L < n; ++i) {
    f.t.push_back(log.t[i]);
    f.q.push_back(qf[i]);
    if (has_qd) {
      f.qd.push_back(vf[i]);
      f.qdd.push_back((vf[i + 1] - vf[i - 1]) / (2 * dt));
    } else {
      f.qd.push_back((qf[i + 1] - qf[i - 1]) / (2 * dt));
      f.qdd.push_back((qf[i + 1] - 2 * qf[i] + qf[i - 1]) / (dt * dt));
    }
    f.tau.push_back(tf[i]);
    f.tau_raw.push_back(log.tau[i]);
  }
  return f;
}

namespace detail {
/// f(i0, count) for each run of the samples i0, i0 + stride, ... (count of them) with keep(i),
/// i < n: the stretches a regressor batch (batch.hpp) takes at once.
template <class Keep, class F>
void for_each_kept_run(std::size_t n, std::size_t stride, Keep&& keep, F&& f) {
  std::size_t i = 0;
  while (i < n) {
    if (!keep(i)) {
      i += stride;
      continue;
    }
    const std::size_t i0 = i;
    std::size_t count = 0;
    for (; i < n && keep(i); i += stride) ++count;
    f(i0, count);
  }
}
}  // namespace detail

/// The normal equations of the decimated filtered samples i (every stride-th) with keep(i),
/// through the regressor batch (batch.hpp).
template <int P, class Keep>
NormalEquations<double, P> normal_equations(const FilteredJointLog<kJointsOfParameters<P>>& f,
                                            Keep&& keep,
                                            double velocity_scale = kCoulombVelocityScale) {
  constexpr std::size_t N = static_cast<std::size_t>(kJointsOfParameters<P>);
  static_assert(sizeof(JointVector<double, kJointsOfParameters<P>>) == N * sizeof(double),
                "a log's samples are rows of N doubles");
  NormalEquations<double, P> ne;
  const auto stride = static_cast<std::size_t>(f.stride);
  detail::for_each_kept_run(f.t.size(), stride, keep, [&](std::size_t i0, std::size_t count) {
    add_samples_batch<P>(ne, count, stride, f.q[i0].data(), f.qd[i0].data(), f.qdd[i0].data(),
                         f.tau[i0].data(), velocity_scale);
  });
  return ne;
}

/// The sum of squared prediction errors of the logged (unfiltered) torques by theta over the
/// samples with keep(i) [N^2 m^2], through the regressor batch (batch.hpp).
template <int P, class Keep>
double prediction_error(const FilteredJointLog<kJointsOfParameters<P>>& f,
                        const ParameterVector<double, P>& theta, Keep&& keep,
                        double velocity_scale = kCoulombVelocityScale) {
  double s = 0;
  detail::for_each_kept_run(f.t.size(), 1, keep, [&](std::size_t i0, std::size_t count) {
    s += residual_sum_batch<P>(count, 1, f.q[i0].data(), f.qd[i0].data(), f.qdd[i0].data(),
                               f.tau_raw[i0].data(), theta, velocity_scale);
  });
  return s;
}

/// The two-fold cross-validated prediction error of cut-off fc [Hz] (blocks of one second),
/// or +infinity when a fold cannot be fitted.
template <int P>
double cross_validated_error(const JointLog<kJointsOfParameters<P>>& log, double fc) {
  const FilteredJointLog<kJointsOfParameters<P>> f = filter_log(log, fc);
  if (static_cast<long>(f.t.size()) < kMinSamples) return std::numeric_limits<double>::infinity();
  const double t0 = f.t.front();
  const double block = std::min(1.0, (f.t.back() - t0) / 8);
  auto fold = [&](std::size_t i) { return static_cast<long>((f.t[i] - t0) / block) % 2; };
  double total = 0;
  for (long k = 0; k < 2; ++k) {
    const auto ne = normal_equations<P>(f, [&](std::size_t i) { return fold(i) == k; });
    if (ne.samples < 2 * P) return std::numeric_limits<double>::infinity();
    const auto r = solve(ne);
    if (!r.ok()) return std::numeric_limits<double>::infinity();
    total += prediction_error<P>(f, r.value().theta, [&](std::size_t i) { return fold(i) != k; });
  }
  return total;
}

/// The cut-off [Hz] the cross-validation picks for a (valid) log (see the file's comment).
template <int P>
double choose_cutoff(const JointLog<kJointsOfParameters<P>>& log) {
  const double fs = sampling_rate(log);
  std::vector<std::pair<double, double>> errors;  // (cut-off, error), highest cut-off first
  double best = std::numeric_limits<double>::infinity();
  for (double fc = fs / 8; fc >= 0.5; fc /= std::pow(2.0, 0.25)) {
    const long left = static_cast<long>(log.t.size()) - 2 * filter_length(fc, fs);
    if (left < kMinSamples || left / decimation(fc, fs) < 2 * kMinSamplesPerParameter * P) break;
    errors.emplace_back(fc, cross_validated_error<P>(log, fc));
    best = std::min(best, errors.back().second);
  }
  // The highest cut-off within kCutoffTolerance of the smallest error: the minimum is flat,
  // and the higher cut-off keeps more equations (smaller standard errors) and less distortion.
  for (const auto& fe : errors) {
    if (fe.second <= (1 + kCutoffTolerance) * best) return fe.first;
  }
  return fs / 8;
}

/// What identify_log() found.
template <int P>
struct LogIdentification {
  Estimate<double, P> estimate;
  FilteredJointLog<kJointsOfParameters<P>> filtered;  ///< the samples used (predictions, figures)
};

/// The options of identify_log().
template <int P>
struct LogIdentificationOptions {
  double cutoff_hz = 0;  ///< 0: chosen by cross-validation
  const Prior<double, P>* prior = nullptr;
  double velocity_scale = kCoulombVelocityScale;  ///< of the Coulomb sign [rad/s]
};

/// Identifies the base parameters (P = 7; 12 for three links) or with Coulomb friction (P = 9;
/// 15) from a log.
/// Errors: those of validate(log); "cutoff" (out of range: value the cut-off, max fs / 4);
/// out_of_range "samples" when the filter leaves too few, decimated "samples" (value: the
/// decimated samples, min: those needed) when decimation leaves too few; "regressor"
/// (singular: the condition number) when the system cannot be solved or, without a prior, its
/// condition number is above kMaxConditionNumber.
template <int P>
Result<LogIdentification<P>> identify_log(const JointLog<kJointsOfParameters<P>>& log,
                                          const LogIdentificationOptions<P>& o = {}) {
  if (Error e = validate(log)) return e;
  const double fs = sampling_rate(log);
  double fc = o.cutoff_hz;
  if (fc != 0) {
    if (!(fc > 0) || !(fc < fs / 4))
      return Error{Errc::out_of_range, "cutoff", fc, 0, fs / 4, "Hz"};
  } else {
    fc = choose_cutoff<P>(log);
  }
  LogIdentification<P> out;
  out.filtered = filter_log(log, fc);
  if (static_cast<long>(out.filtered.t.size()) < kMinSamples) {
    return Error{Errc::out_of_range,
                 "samples",
                 static_cast<double>(out.filtered.t.size()),
                 static_cast<double>(kMinSamples),
                 1e12,
                 ""};
  }
  const auto ne = normal_equations<P>(
      out.filtered, [](std::size_t) { return true; }, o.velocity_scale);
  if (ne.samples < kMinSamplesPerParameter * P) {
    return Error{Errc::decimated,
                 "samples",
                 static_cast<double>(ne.samples),
                 static_cast<double>(kMinSamplesPerParameter * P),
                 1e12,
                 ""};
  }
  const Result<Estimate<double, P>> r = solve(ne, o.prior);
  if (!r.ok()) return r.error();
  if (o.prior == nullptr && !(r.value().condition_number <= kMaxConditionNumber)) {
    return Error{Errc::singular,      "regressor", r.value().condition_number, 0,
                 kMaxConditionNumber, ""};
  }
  out.estimate = r.value();
  return out;
}

}  // namespace exoleg::ident
