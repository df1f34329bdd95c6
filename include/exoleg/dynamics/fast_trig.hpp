// exoleg: trigonometry policies for the dynamics kernel.
//
// Every policy has sincos(x, s, c) and sincos2(x1, x2, s1, c1, s2, c2) (x [rad] -> sin, cos
// [1]; sincos2 for the two joint angles, the same bits as two sincos calls), noexcept and
// allocation-free, and kAnchoredSteps: whether DynamicsKernel::rk4_step may derive the three
// later stages' trigonometry from the first (kernel.hpp).
// - `StdTrig`: std::sin/std::cos (the reference behaviour).
// - `SincosTrig` (the kernel's default): exoleg::sincos (core/sincos.hpp: float and double
//   within 2 ulp for every argument, std::sin/std::cos for generic scalars); what
//   exoleg::forward_dynamics and the control layer's gravity compensation use.
// - `FastTrig`: the firmware's opt-in policy for its RK4 prediction; in float the float kernel
//   of core/sincos.hpp without its compensation terms, within 2.5e-7 absolute of the exact
//   value for |x| <= kFastTrigMaxArg (tests/firmware/test_fast_trig.cpp), std::sin/std::cos
//   beyond and for NaN/infinity; exoleg::sincos for other scalars.
#pragma once

#include <cmath>
#include <cstdint>
#include <type_traits>

#include "exoleg/core/sincos.hpp"

namespace exoleg {

/// sin and cos of one angle through the standard library (the reference behaviour).
struct StdTrig {
  /// Whether DynamicsKernel::rk4_step may derive the later stages' trigonometry from the first.
  static constexpr bool kAnchoredSteps = false;
  /// exoleg::sincos's template for every scalar (explicit template argument: never the float
  /// or double kernel): std::sin and std::cos.
  template <class Scalar>
  static void sincos(const Scalar& x, Scalar& s, Scalar& c) noexcept {
    exoleg::sincos<Scalar>(x, s, c);
  }
  /// sincos() of two angles.
  template <class Scalar>
  static void sincos2(const Scalar& x1, const Scalar& x2, Scalar& s1, Scalar& c1, Scalar& s2,
                      Scalar& c2) noexcept {
    exoleg::sincos<Scalar>(x1, s1, c1);
    exoleg::sincos<Scalar>(x2, s2, c2);
  }
};

/// sin and cos of one angle through exoleg::sincos (within 2 ulp for float and double).
struct SincosTrig {
  /// DynamicsKernel::rk4_step derives the later stages' trigonometry from the first by
  /// polynomials accurate to the scalar's precision (kernel.hpp, `rotate`).
  static constexpr bool kAnchoredSteps = true;
  template <class Scalar>
  static void sincos(const Scalar& x, Scalar& s, Scalar& c) noexcept {
    exoleg::sincos(x, s, c);
  }
  /// sincos() of two angles: exoleg::sincos2 (double: both in one SSE2 register).
  template <class Scalar>
  static void sincos2(const Scalar& x1, const Scalar& x2, Scalar& s1, Scalar& c1, Scalar& s2,
                      Scalar& c2) noexcept {
    exoleg::sincos2(x1, x2, s1, c1, s2, c2);
  }
};

/// Largest |x| [rad] FastTrig reduces itself in float: k = round(x / (pi/2)) stays below 2^13
/// (the truncation of the two-part pi/2 then adds at most 9e-12 rad).
inline constexpr double kFastTrigMaxArg = 8192.0;

/// The firmware's policy: in float, the one float kernel of core/sincos.hpp without its
/// compensation terms (detail::sincos_float_kernel<false>: a two-part reduction by fused
/// multiply-adds and the same polynomials; accurate to 2.5e-7 absolute, which is all the
/// firmware's RK4 prediction needs: its anchored stages are float-accurate anyway) for
/// |x| <= kFastTrigMaxArg, std::sin/std::cos beyond and for NaN/infinity. The same bits on the
/// Cortex-M4F (VFMA) and on a host (std::fma, exact in software). Other scalars: exoleg::sincos
/// (double: within 2 ulp; a float policy needs no less).
struct FastTrig {
  static constexpr bool kAnchoredSteps = true;
  template <class Scalar>
  EXOLEG_SINCOS_INLINE static void sincos(const Scalar& x, Scalar& s, Scalar& c) noexcept {
    if constexpr (std::is_same_v<Scalar, float>) {
      if (!(std::fabs(x) <= static_cast<float>(kFastTrigMaxArg))) {  // also for NaN
        StdTrig::sincos(x, s, c);
        return;
      }
      detail::sincos_float_kernel<false>(x, s, c);
    } else {
      exoleg::sincos(x, s, c);
    }
  }
  /// sincos() of two angles x1, x2 [rad] (the dynamics' joint angles), the same bits, with one
  /// range check for the pair in float (|x1| + |x2| <= kFastTrigMaxArg, else each alone).
  template <class Scalar>
  EXOLEG_SINCOS_INLINE static void sincos2(const Scalar& x1, const Scalar& x2, Scalar& s1,
                                           Scalar& c1, Scalar& s2, Scalar& c2) noexcept {
    if constexpr (std::is_same_v<Scalar, float>) {
      if (!(std::fabs(x1) + std::fabs(x2) <= static_cast<float>(kFastTrigMaxArg))) {
        sincos(x1, s1, c1);
        sincos(x2, s2, c2);
        return;
      }
      // Both reductions and polynomials first (they share the constants' loads), then both
      // quadrants.
      float sr1, cr1, sr2, cr2;
      const std::uint32_t q1 = detail::sincos_float_reduced<false>(x1, sr1, cr1);
      const std::uint32_t q2 = detail::sincos_float_reduced<false>(x2, sr2, cr2);
      detail::place_quadrant(q1, sr1, cr1, s1, c1);
      detail::place_quadrant(q2, sr2, cr2, s2, c2);
    } else {
      exoleg::sincos2(x1, x2, s1, c1, s2, c2);
    }
  }
};

}  // namespace exoleg
