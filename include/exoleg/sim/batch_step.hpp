// exoleg: one RK4 step of many states, or of many legs, at once: dynamics/batch.hpp's lanes
// and run-time ISA (core/isa.hpp) for sim/kernel_rk4.hpp's step.
//
//   rk4_step_batch(k, n, x, u, h, x_next)   x_next_i = rk4_step(kernel of k, x_i, u_i, h)
//   rk4_integrate_batch(k, n, x, u, h, steps, x_next)   `steps` such steps, u held
//
// `k` one leg's coefficients or a pointer to n of them (row i the leg k[i]); x and x_next rows
// of 4 ([t1, w1, t2, w2] [rad, rad/s]), u rows of 2 [N m] held over the step, h [s] (x_next may
// be x). Each block evaluates kernel_rk4.hpp's step (the anchored stages: a block's later
// stages rotate the step's trigonometry when every lane's shift is below kAnchorMaxShift, and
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

/// `steps` RK4 steps of each row (rk4_step_batch: one; rk4_integrate_batch): a block's state,
/// input and leg stay in registers over all its steps (loaded and stored once).
template <class Scalar, bool PerLeg, bool kInterleave>
struct Rk4Rows {
  BatchLegs<DynamicsCoefficients, Scalar, PerLeg> legs;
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
  /// registers a block only spill there (17 instead of 9.5 ns on AVX-512).
  template <int W0>
  EXOLEG_SINCOS_INLINE void run() const noexcept {
    constexpr int W = kInterleave && W0 != 2 ? 2 * W0 : W0;
    using L = Lanes<W>;
    const auto one_leg = DynamicsKernel<L, LanesTrig>::make(legs.template lanes<W>(0, 1));
    const L step(h);
    for_each_block<W>(n, [&](std::size_t i0, std::size_t count) EXOLEG_BLOCK_INLINE {
      L s[4], c[2];
      load_block<W, 4>(x, i0, count, s);
      load_block<W, 2>(u, i0, count, c);
      const auto kernel =
          PerLeg ? DynamicsKernel<L, LanesTrig>::make(legs.template lanes<W>(i0, count)) : one_leg;
      const Vector2<L> torque = vector_of<W, 2>(c);
      State<L> state(s[0], s[1], s[2], s[3]);
      for (long k = 0; k < steps; ++k) state = exoleg::rk4_step(kernel, state, torque, step);
      const L out[4] = {state(0), state(1), state(2), state(3)};
      store_block<W, 4>(out, x_next, i0, count);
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
  detail::run_batch(detail::Rk4Rows<Scalar, false, false>{{&k}, n, x, u, double(h), 1L, x_next});
}
/// rk4_step_batch with row i of leg k[i].
template <class Scalar>
void rk4_step_batch(const DynamicsCoefficients<Scalar>* k, std::size_t n, const Scalar* x,
                    const Scalar* u, Scalar h, Scalar* x_next) noexcept {
  detail::run_batch(detail::Rk4Rows<Scalar, true, false>{{k}, n, x, u, double(h), 1L, x_next});
}

/// `steps` RK4 steps of h [s] of each of n rows of one leg with u held (steps >= 0): the steps
/// of `steps` calls of rk4_step_batch (equal to rounding: the compiler may fuse another
/// multiply-add in either), with each block of rows kept in registers over its steps (a
/// population's fixed-step simulation between two outputs: simulate_batch).
template <class Scalar>
void rk4_integrate_batch(const DynamicsCoefficients<Scalar>& k, std::size_t n, const Scalar* x,
                         const Scalar* u, Scalar h, long steps, Scalar* x_next) noexcept {
  detail::run_batch(detail::Rk4Rows<Scalar, false, true>{{&k}, n, x, u, double(h), steps, x_next});
}
/// rk4_integrate_batch with row i of leg k[i].
template <class Scalar>
void rk4_integrate_batch(const DynamicsCoefficients<Scalar>* k, std::size_t n, const Scalar* x,
                         const Scalar* u, Scalar h, long steps, Scalar* x_next) noexcept {
  detail::run_batch(detail::Rk4Rows<Scalar, true, true>{{k}, n, x, u, double(h), steps, x_next});
}

}  // namespace exoleg

#if defined(__GNUC__)
#pragma GCC diagnostic pop
#endif
