// exoleg: one RK4 step of many states, or of many legs, at once: dynamics/batch.hpp's lanes
// and run-time ISA (core/isa.hpp) for sim/kernel_rk4.hpp's step.
//
//   rk4_step_batch(k, n, x, u, h, x_next)   x_next_i = rk4_step(kernel of k, x_i, u_i, h)
//   rk4_integrate_batch(k, n, x, u, h, steps, x_next)   `steps` such steps, u held
//
// `k` one leg's coefficients or a pointer to n of them (row i the leg k[i]): DynamicsCoefficients
// (knee and ankle: x and x_next rows of 4, [t1, w1, t2, w2] [rad, rad/s], u rows of 2 [N m]) or
// ThreeLinkCoefficients (hip, knee and ankle: rows of 6 and 3); u held over the step, h [s]
// (x_next may be x). Each block evaluates kernel_rk4.hpp's step (the anchored stages: a block's
// later stages rotate the step's trigonometry when every lane's shift is below kAnchorMaxShift, and
// take the full sincos otherwise) with the scalar Lanes<W>; the accuracy, the layout and the
// allocation-free contract are dynamics/batch.hpp's. Measured: docs/benchmarks.md, "Batches".
#pragma once

#include <cstddef>

#include "exoleg/dynamics/batch.hpp"
#include "exoleg/sim/kernel_rk4.hpp"

#if defined(__GNUC__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wpsabi"
#endif

namespace exoleg {
namespace detail {

/// The kernel of a leg's coefficients in lanes: the 2-link DynamicsKernel, the 3-link
/// ThreeLinkKernel (dynamics/kernel.hpp), and its joint count.
template <template <class> class Coef, class L>
struct Rk4Kernel;
template <class L>
struct Rk4Kernel<DynamicsCoefficients, L> {
  using Type = DynamicsKernel<L, LanesTrig>;
  static constexpr int kJoints = 2;
};
template <class L>
struct Rk4Kernel<ThreeLinkCoefficients, L> {
  using Type = ThreeLinkKernel<L, LanesTrig>;
  static constexpr int kJoints = 3;
};

/// `steps` RK4 steps of each row (rk4_step_batch: one; rk4_integrate_batch): a block's state,
/// input and leg stay in registers over all its steps (loaded and stored once).
template <template <class> class Coef, class Scalar, bool PerLeg, bool kInterleave>
struct Rk4Rows {
  BatchLegs<Coef, Scalar, PerLeg> legs;
  std::size_t n;
  const Scalar* x;
  const Scalar* u;
  double h;
  long steps;
  Scalar* x_next;

  /// W0: the ISA's doubles a register. A block's steps are one dependency chain (each step
  /// needs the last), so over many steps (kInterleave: rk4_integrate_batch) a block of one
  /// register waits on its latency; on AVX2 and AVX-512 two registers' worth of rows a block
  /// (W = 2 W0) gives the processor two independent chains to overlap (measured,
  /// docs/benchmarks.md: 8.0 instead of 10.7-14.5 ns a leg-step on AVX-512, 27 instead of
  /// 33-40 on AVX2; four registers spill, and so do two on the baseline's 16 xmm registers: 52
  /// instead of 40 ns). One step a call (rk4_step_batch) overlaps its blocks anyway, and two
  /// registers a block only spill there (17 instead of 9.5 ns on AVX-512). The same holds for
  /// the 3-link leg (256 legs x 1280 steps: 8.0 instead of 10.5 ns on AVX-512, 29 instead of 35
  /// on AVX2).
  template <int W0>
  EXOLEG_SINCOS_INLINE void run() const noexcept {
    constexpr int N = Rk4Kernel<Coef, Lanes<W0>>::kJoints;
    constexpr int W = kInterleave && W0 != 2 ? 2 * W0 : W0;
    using L = Lanes<W>;
    using Kernel = typename Rk4Kernel<Coef, L>::Type;
    const Kernel one_leg = Kernel::make(legs.template lanes<W>(0, 1));
    const L step(h);
    for_each_block<W>(n, [&](std::size_t i0, std::size_t count) EXOLEG_BLOCK_INLINE {
      L s[static_cast<std::size_t>(2 * N)], c[static_cast<std::size_t>(N)];
      load_block<W, 2 * N>(x, i0, count, s);
      load_block<W, N>(u, i0, count, c);
      const Kernel kernel = PerLeg ? Kernel::make(legs.template lanes<W>(i0, count)) : one_leg;
      const JointVector<L, N> torque = vector_of<W, N>(c);
      JointState<L, N> state;
      for (int j = 0; j < 2 * N; ++j) state(j) = s[j];
      for (long k = 0; k < steps; ++k) state = exoleg::rk4_step(kernel, state, torque, step);
      for (int j = 0; j < 2 * N; ++j) s[j] = state(j);
      store_block<W, 2 * N>(s, x_next, i0, count);
    });
  }
};

}  // namespace detail

/// One RK4 step of h [s] of each of n rows of one leg: x_next_i = rk4_step(kernel, x_i, u_i, h)
/// (sim/kernel_rk4.hpp, the anchored stages; x, x_next rows of 4 [rad, rad/s], u rows of 2
/// [N m] held over the step).
template <class Scalar>
void rk4_step_batch(const DynamicsCoefficients<Scalar>& k, std::size_t n, const Scalar* x,
                    const Scalar* u, Scalar h, Scalar* x_next) noexcept {
  detail::run_batch(detail::Rk4Rows<DynamicsCoefficients, Scalar, false, false>{
      {&k}, n, x, u, double(h), 1L, x_next});
}
/// rk4_step_batch with row i of leg k[i].
template <class Scalar>
void rk4_step_batch(const DynamicsCoefficients<Scalar>* k, std::size_t n, const Scalar* x,
                    const Scalar* u, Scalar h, Scalar* x_next) noexcept {
  detail::run_batch(detail::Rk4Rows<DynamicsCoefficients, Scalar, true, false>{
      {k}, n, x, u, double(h), 1L, x_next});
}

/// `steps` RK4 steps of h [s] of each of n rows of one leg with u held (steps >= 0): the steps
/// of `steps` calls of rk4_step_batch (equal to rounding: the compiler may fuse another
/// multiply-add in either), with each block of rows kept in registers over its steps (a
/// population's fixed-step simulation between two outputs: simulate_batch).
template <class Scalar>
void rk4_integrate_batch(const DynamicsCoefficients<Scalar>& k, std::size_t n, const Scalar* x,
                         const Scalar* u, Scalar h, long steps, Scalar* x_next) noexcept {
  detail::run_batch(detail::Rk4Rows<DynamicsCoefficients, Scalar, false, true>{
      {&k}, n, x, u, double(h), steps, x_next});
}
/// rk4_integrate_batch with row i of leg k[i].
template <class Scalar>
void rk4_integrate_batch(const DynamicsCoefficients<Scalar>* k, std::size_t n, const Scalar* x,
                         const Scalar* u, Scalar h, long steps, Scalar* x_next) noexcept {
  detail::run_batch(detail::Rk4Rows<DynamicsCoefficients, Scalar, true, true>{
      {k}, n, x, u, double(h), steps, x_next});
}

/// The 3-link leg's (ThreeLinkCoefficients: hip, knee, ankle): one RK4 step of h [s] of each of
/// n rows, x_next_i = rk4_step(ThreeLinkKernel of k, x_i, u_i, h) (sim/kernel_rk4.hpp's 3-link
/// anchored step; x, x_next rows of 6 [t1, w1, t2, w2, t3, w3] [rad, rad/s], u rows of 3 [N m]).
template <class Scalar>
void rk4_step_batch(const ThreeLinkCoefficients<Scalar>& k, std::size_t n, const Scalar* x,
                    const Scalar* u, Scalar h, Scalar* x_next) noexcept {
  detail::run_batch(detail::Rk4Rows<ThreeLinkCoefficients, Scalar, false, false>{
      {&k}, n, x, u, double(h), 1L, x_next});
}
/// The 3-link rk4_step_batch with row i of leg k[i].
template <class Scalar>
void rk4_step_batch(const ThreeLinkCoefficients<Scalar>* k, std::size_t n, const Scalar* x,
                    const Scalar* u, Scalar h, Scalar* x_next) noexcept {
  detail::run_batch(detail::Rk4Rows<ThreeLinkCoefficients, Scalar, true, false>{
      {k}, n, x, u, double(h), 1L, x_next});
}
/// The 3-link leg's rk4_integrate_batch (rows of 6 and 3).
template <class Scalar>
void rk4_integrate_batch(const ThreeLinkCoefficients<Scalar>& k, std::size_t n, const Scalar* x,
                         const Scalar* u, Scalar h, long steps, Scalar* x_next) noexcept {
  detail::run_batch(detail::Rk4Rows<ThreeLinkCoefficients, Scalar, false, true>{
      {&k}, n, x, u, double(h), steps, x_next});
}
/// The 3-link rk4_integrate_batch with row i of leg k[i].
template <class Scalar>
void rk4_integrate_batch(const ThreeLinkCoefficients<Scalar>* k, std::size_t n, const Scalar* x,
                         const Scalar* u, Scalar h, long steps, Scalar* x_next) noexcept {
  detail::run_batch(detail::Rk4Rows<ThreeLinkCoefficients, Scalar, true, true>{
      {k}, n, x, u, double(h), steps, x_next});
}

}  // namespace exoleg

#if defined(__GNUC__)
#pragma GCC diagnostic pop
#endif
