// exoleg: the regressor of every sample of a log at once, in the lanes of SIMD registers
// (dynamics/batch.hpp's machinery: the ISA chosen at run time, core/isa.hpp).
//
//   regressor_batch<P>(n, q, qd, qdd, Y)                 Y_i = Y(q_i, qd_i, qdd_i) (regressor.hpp)
//   add_samples_batch<P>(ne, n, stride, q, qd, qdd, tau) ne += the n samples' normal equations
//   residual_sum_batch<P>(n, stride, q, qd, qdd, tau, theta)   sum_i |tau_i - Y_i theta|^2
//
// P is a regressor's column count (regressor.hpp: 7 to 10 for the knee and ankle, 12 or 15 for
// hip, knee and ankle), N = kJointsOfParameters<P> its joints. The arrays are rows of N numbers
// (q [rad], qd [rad/s], qdd [rad/s^2], tau [N m]: the layout of std::vector<JointVector<double,
// N>>, of a log's columns and of NumPy's (n, N)); with `stride` s the samples are the rows
// 0, s, 2 s, ... (n of them: a decimated log). Y holds n regressors of N x P numbers, each in
// Eigen's column-major order (Eigen::Map<const Regressor<double, P>>(Y + i N P)).
//
// Each block of W samples evaluates regressor.hpp's own regressor_from_trig or
// regressor3_from_trig with the scalar Lanes<W> (core/lanes.hpp), from the trigonometry of the
// dynamics kernels (dynamics/kernel.hpp: one sincos an angle, the angle sums by their
// identities). Against the scalar regressor (std::cos, and cos(t1 + t2) of the summed angle):
// each entry within 2 ulp or 1e-15 of its terms' size (tests/ident/test_regressor_batch.cpp,
// every ISA the machine runs). The normal equations and the residual sum are accumulated in
// the lanes (W partial sums of every entry, added at the end); they differ from the scalar
// sample-by-sample sums by the rounding of another summation order, a relative 1e-15 times
// the number of samples at most. The accumulators of add_samples_batch are the upper triangle
// of Y_k' Y_k per joint (P (P + 1) / 2 lanes each); the lower one is its mirror.
//
// Desktop code in double (the log identification, log_identification.hpp); the firmware's
// recursive estimator (rls.hpp) takes one sample a tick. Allocation-free and noexcept; the
// inputs are evaluated as given (the log is validated before: log_identification.hpp).
#pragma once

#include <cstddef>

#include "exoleg/core/lanes.hpp"
#include "exoleg/dynamics/batch.hpp"
#include "exoleg/ident/least_squares.hpp"
#include "exoleg/ident/regressor.hpp"

#if defined(__GNUC__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wpsabi"
#endif

namespace exoleg::ident {
namespace detail {

using exoleg::detail::for_each_block;
using exoleg::detail::load_block;
using exoleg::detail::load_rows;
using exoleg::detail::vector_of;

/// A block's input of N numbers a row from rows i0, i0 + 1, ... of the samples `stride` rows
/// apart (the rows past `count` copies of the last, as dynamics/batch.hpp pads).
template <int W, int N>
EXOLEG_SINCOS_INLINE void load_samples(const double* a, std::size_t stride, std::size_t i0,
                                       std::size_t count,
                                       Lanes<W> (&out)[static_cast<std::size_t>(N)]) noexcept {
  if (stride == 1) {
    load_block<W, N>(a, i0, count, out);
    return;
  }
  constexpr std::size_t kN = static_cast<std::size_t>(N);
  double block[static_cast<std::size_t>(W * N)];
  for (std::size_t j = 0; j < static_cast<std::size_t>(W); ++j) {
    const std::size_t r = (i0 + (j < count ? j : count - 1)) * stride;
    for (std::size_t c = 0; c < kN; ++c) block[j * kN + c] = a[r * kN + c];
  }
  load_rows<W, N>(block, out);
}

/// The regressor of P columns of a block of samples in lanes: regressor.hpp's formulas with the
/// dynamics kernels' trigonometry (one sincos an angle).
template <int P, class L>
EXOLEG_SINCOS_INLINE Regressor<L, P> regressor_lanes(
    const JointVector<L, kJointsOfParameters<P>>& q,
    const JointVector<L, kJointsOfParameters<P>>& qd,
    const JointVector<L, kJointsOfParameters<P>>& qdd, const L& velocity_scale) noexcept {
  if constexpr (kJointsOfParameters<P> == 2) {
    using K = DynamicsKernel<L, LanesTrig>;
    const JointTrig<L> t = K::joint_trig_of(K::trig_of(q));
    return regressor_from_trig<L, P>(t.c1, t.c2, t.s2, t.c12, qd, qdd, velocity_scale);
  } else {
    using K = ThreeLinkKernel<L, LanesTrig>;
    return regressor3_from_trig<L, P>(K::joint_trig_of(K::trig_of(q)), qd, qdd, velocity_scale);
  }
}

/// The lanes' sum in lane order [the lanes' unit].
template <int W>
EXOLEG_SINCOS_INLINE double lane_sum(const Lanes<W>& x) noexcept {
  double s = 0;
  for (int j = 0; j < W; ++j) s += x.v[j];
  return s;
}

/// 1 in the first `count` lanes, 0 past them (a padded block's rows count nothing).
template <int W>
EXOLEG_SINCOS_INLINE Lanes<W> lane_mask(std::size_t count) noexcept {
  Lanes<W> m;
  for (int j = 0; j < W; ++j) m.v[j] = static_cast<std::size_t>(j) < count ? 1.0 : 0.0;
  return m;
}

// What a regressor batch does with each block's regressor Y and torques tau (lanes): `start`
// makes its accumulator (in lanes), `block` adds a block to it (the first `count` lanes
// valid), `finish` writes the result.
/// Stores every sample's Y.
template <int P>
struct StoreRegressor {
  static constexpr int N = kJointsOfParameters<P>;
  double* Y;
  struct Acc {};
  template <int W>
  EXOLEG_SINCOS_INLINE Acc start() const noexcept {
    return {};
  }
  template <int W>
  EXOLEG_SINCOS_INLINE void block(Acc& /*acc*/, const Regressor<Lanes<W>, P>& y,
                                  const JointVector<Lanes<W>, N>& /*tau*/, std::size_t i0,
                                  std::size_t count) const noexcept {
    constexpr std::size_t kSize = static_cast<std::size_t>(N * P);
    for (std::size_t j = 0; j < count; ++j) {
      double* out = Y + (i0 + j) * kSize;
      for (int c = 0; c < P; ++c) {
        for (int r = 0; r < N; ++r) out[c * N + r] = y(r, c).v[j];
      }
    }
  }
  template <int W>
  EXOLEG_SINCOS_INLINE void finish(const Acc& /*acc*/) const noexcept {}
};

/// Adds the normal equations (least_squares.hpp: A_k += y_k' y_k, b_k += y_k' tau_k, c_k +=
/// tau_k^2 for each joint k, y_k row k of Y).
template <int P>
struct AccumulateNormalEquations {
  static constexpr int N = kJointsOfParameters<P>;
  static constexpr int kUpper = P * (P + 1) / 2;  ///< entries of the upper triangle
  NormalEquations<double, P>* ne;
  template <int W>
  struct Acc {
    Lanes<W> A[static_cast<std::size_t>(N)][static_cast<std::size_t>(
        kUpper)];  ///< row by row: (0, 0), (0, 1), ... (0, P - 1), (1, 1), ...
    Lanes<W> b[static_cast<std::size_t>(N)][static_cast<std::size_t>(P)];
    Lanes<W> c[static_cast<std::size_t>(N)];
  };
  template <int W>
  EXOLEG_SINCOS_INLINE Acc<W> start() const noexcept {
    Acc<W> acc;
    for (int k = 0; k < N; ++k) {
      for (int e = 0; e < kUpper; ++e) acc.A[k][e] = Lanes<W>(0.0);
      for (int a = 0; a < P; ++a) acc.b[k][a] = Lanes<W>(0.0);
      acc.c[k] = Lanes<W>(0.0);
    }
    return acc;
  }
  template <int W>
  EXOLEG_SINCOS_INLINE void block(Acc<W>& acc, const Regressor<Lanes<W>, P>& y,
                                  const JointVector<Lanes<W>, N>& tau, std::size_t /*i0*/,
                                  std::size_t count) const noexcept {
    const bool full = count == static_cast<std::size_t>(W);
    const Lanes<W> m = lane_mask<W>(count);
    for (int k = 0; k < N; ++k) {
      Lanes<W> row[static_cast<std::size_t>(P)];
      for (int a = 0; a < P; ++a) row[a] = full ? y(k, a) : y(k, a) * m;
      const Lanes<W> t = full ? tau(k) : tau(k) * m;
      int e = 0;
      for (int a = 0; a < P; ++a) {
        for (int b = a; b < P; ++b) acc.A[k][e++] += row[a] * row[b];
        acc.b[k][a] += row[a] * t;
      }
      acc.c[k] += t * t;
    }
  }
  template <int W>
  EXOLEG_SINCOS_INLINE void finish(const Acc<W>& acc) const noexcept {
    for (int k = 0; k < N; ++k) {
      const std::size_t kk = static_cast<std::size_t>(k);
      int e = 0;
      for (int a = 0; a < P; ++a) {
        for (int b = a; b < P; ++b) {
          const double s = lane_sum(acc.A[k][e++]);
          ne->A[kk](a, b) += s;
          if (b != a) ne->A[kk](b, a) += s;
        }
        ne->b[kk](a) += lane_sum(acc.b[k][a]);
      }
      ne->c[kk] += lane_sum(acc.c[k]);
    }
  }
};

/// The sum of the squared residuals tau - Y theta [N^2 m^2].
template <int P>
struct ResidualSum {
  static constexpr int N = kJointsOfParameters<P>;
  const ParameterVector<double, P>* theta;
  double* out;
  template <int W>
  struct Acc {
    Lanes<W> s;
  };
  template <int W>
  EXOLEG_SINCOS_INLINE Acc<W> start() const noexcept {
    return Acc<W>{Lanes<W>(0.0)};
  }
  template <int W>
  EXOLEG_SINCOS_INLINE void block(Acc<W>& acc, const Regressor<Lanes<W>, P>& y,
                                  const JointVector<Lanes<W>, N>& tau, std::size_t /*i0*/,
                                  std::size_t count) const noexcept {
    const bool full = count == static_cast<std::size_t>(W);
    const Lanes<W> m = lane_mask<W>(count);
    for (int k = 0; k < N; ++k) {
      Lanes<W> r = tau(k);
      for (int a = 0; a < P; ++a) r -= y(k, a) * Lanes<W>((*theta)(a));
      if (!full) r *= m;
      acc.s += r * r;
    }
  }
  template <int W>
  EXOLEG_SINCOS_INLINE void finish(const Acc<W>& acc) const noexcept {
    *out = lane_sum(acc.s);
  }
};

/// The one skeleton of the regressor batches: each block's lanes of q, qd, qdd (and tau), its
/// regressor, Task's accumulation (run_batch's operation: dynamics/batch.hpp).
template <int P, class Task>
struct RegressorRows {
  static constexpr int N = kJointsOfParameters<P>;
  std::size_t n;
  std::size_t stride;
  const double* in[4];  ///< q, qd, qdd, tau (tau null for a task without it)
  double velocity_scale;
  Task task;

  template <int W>
  EXOLEG_SINCOS_INLINE void run() const noexcept {
    using L = Lanes<W>;
    constexpr std::size_t kN = static_cast<std::size_t>(N);
    auto acc = task.template start<W>();
    const L vs(velocity_scale);
    for_each_block<W>(n, [&](std::size_t i0, std::size_t count) EXOLEG_BLOCK_INLINE {
      L q[kN], qd[kN], qdd[kN], tau[kN];
      load_samples<W, N>(in[0], stride, i0, count, q);
      load_samples<W, N>(in[1], stride, i0, count, qd);
      load_samples<W, N>(in[2], stride, i0, count, qdd);
      if (in[3] != nullptr) {
        load_samples<W, N>(in[3], stride, i0, count, tau);
      } else {
        for (std::size_t j = 0; j < kN; ++j) tau[j] = L(0.0);
      }
      const Regressor<L, P> y =
          regressor_lanes<P>(vector_of<W, N>(q), vector_of<W, N>(qd), vector_of<W, N>(qdd), vs);
      task.template block<W>(acc, y, vector_of<W, N>(tau), i0, count);
    });
    task.template finish<W>(acc);
  }
};

}  // namespace detail

/// The regressors Y_i (regressor.hpp) of n samples, rows of N numbers q [rad], qd [rad/s],
/// qdd [rad/s^2]; Y: n blocks of N P numbers [1, rad/s^2, rad/s], column-major (see the file
/// comment). velocity_scale [rad/s] of the Coulomb sign.
template <int P>
void regressor_batch(std::size_t n, const double* q, const double* qd, const double* qdd, double* Y,
                     double velocity_scale = kCoulombVelocityScale) noexcept {
  exoleg::detail::run_batch(detail::RegressorRows<P, detail::StoreRegressor<P>>{
      n, 1, {q, qd, qdd, nullptr}, velocity_scale, {Y}});
}

/// Adds n samples (the rows 0, stride, 2 stride, ... of q [rad], qd [rad/s], qdd [rad/s^2] and
/// tau [N m], N numbers a row) to the normal equations ne (least_squares.hpp); stride >= 1.
template <int P>
void add_samples_batch(NormalEquations<double, P>& ne, std::size_t n, std::size_t stride,
                       const double* q, const double* qd, const double* qdd, const double* tau,
                       double velocity_scale = kCoulombVelocityScale) noexcept {
  exoleg::detail::run_batch(detail::RegressorRows<P, detail::AccumulateNormalEquations<P>>{
      n, stride, {q, qd, qdd, tau}, velocity_scale, {&ne}});
  ne.samples += static_cast<long>(n);
}

/// The sum over n samples (rows 0, stride, ... as add_samples_batch) of |tau_i - Y_i theta|^2
/// [N^2 m^2].
template <int P>
double residual_sum_batch(std::size_t n, std::size_t stride, const double* q, const double* qd,
                          const double* qdd, const double* tau,
                          const ParameterVector<double, P>& theta,
                          double velocity_scale = kCoulombVelocityScale) noexcept {
  double s = 0;
  exoleg::detail::run_batch(detail::RegressorRows<P, detail::ResidualSum<P>>{
      n, stride, {q, qd, qdd, tau}, velocity_scale, {&theta, &s}});
  return s;
}

}  // namespace exoleg::ident

#if defined(__GNUC__)
#pragma GCC diagnostic pop
#endif
