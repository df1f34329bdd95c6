// exoleg: trigonometry policies for the dynamics kernel.
//
// `StdTrig` calls std::sin/std::cos (the reference behaviour). `SincosTrig` (the kernel's
// default) calls exoleg::sincos (core/sincos.hpp: float and double within 2 ulp, argument
// reduction exact to 2^20 rad, std::sin/std::cos for generic scalars); what
// exoleg::forward_dynamics and the control layer's gravity compensation use for float and
// double. `FastTrig` is the firmware's opt-in policy for its RK4 prediction: Cody-Waite
// reduction by multiples of pi/2 in three parts, then the minimax polynomials of Cephes'
// sinf/cosf on [-pi/4, pi/4] (S. L. Moshier, "Methods and Programs for Mathematical
// Functions", 1989, ch. 6; coefficients of cephes/single/sinf.c). Accuracy against double
// std::sin/std::cos for |x| <= kFastTrigMaxArg: in float within 2.5e-7 absolute (largest seen
// 9.2e-8), in double within 1e-7 (largest seen 2.7e-9): FastTrig is a float policy
// (tests/firmware/test_fast_trig.cpp). Outside that range, and for NaN/infinity, it falls back
// to std::sin/std::cos. Both SincosTrig and FastTrig let DynamicsKernel::rk4_step derive the
// three later stages' trigonometry from the first (kAnchoredSteps, kernel.hpp). Every policy
// has sincos(x, s, c) and sincos2(x1, x2, ...) for the two joint angles (the same bits as two
// sincos; SincosTrig's is exoleg::sincos2 in double, FastTrig's shares its constants).
#pragma once

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <type_traits>

#include "exoleg/core/sincos.hpp"

namespace exoleg {

/// sin and cos of one angle through the standard library (the reference behaviour).
struct StdTrig {
  /// Whether DynamicsKernel::rk4_step may derive the later stages' trigonometry from the first.
  static constexpr bool kAnchoredSteps = false;
  template <class Scalar>
  static void sincos(const Scalar& x, Scalar& s, Scalar& c) noexcept {
    using std::cos;
    using std::sin;
    s = sin(x);
    c = cos(x);
  }
  /// sincos() of two angles.
  template <class Scalar>
  static void sincos2(const Scalar& x1, const Scalar& x2, Scalar& s1, Scalar& c1, Scalar& s2,
                      Scalar& c2) noexcept {
    sincos(x1, s1, c1);
    sincos(x2, s2, c2);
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

/// Largest |x| [rad] the fast path reduces exactly: k = round(x / (pi/2)) stays below 2^13, so
/// k times each part of the three-part pi/2 (at most 11 significant bits each) is exact in float.
inline constexpr double kFastTrigMaxArg = 8192.0;

/// Whether FastTrig reduces float arguments with fused multiply-adds: where the hardware has
/// them for float (__ARM_FEATURE_FMA: the Cortex-M4F's VFMA; __FP_FAST_FMAF).
#if defined(__ARM_FEATURE_FMA) || defined(__FP_FAST_FMAF)
inline constexpr bool kFastTrigFused = true;
#else
inline constexpr bool kFastTrigFused = false;
#endif

/// sin and cos of one angle by one range reduction and two short polynomials (50 instructions
/// on a Cortex-M4F, against ~90 for each of sinf and cosf of newlib): accurate to 2.5e-7
/// absolute, which is all the firmware's RK4 prediction needs (its anchored stages are
/// float-accurate anyway). exoleg::sincos (SincosTrig), within 2 ulp, costs 77 instructions
/// there (firmware/REPORT.md): the exact reduction and the compensated 1 - z/2.
/// Fused = true (float only; FastTrig where the hardware has float FMA): pi/2 in two parts
/// instead of three, each subtraction one fused multiply-add (see `reduced`). Both variants
/// are tested on the host (std::fma in software is exact).
template <bool Fused>
struct BasicFastTrig {
  static constexpr bool kAnchoredSteps = true;
  template <class Scalar>
  static void sincos(const Scalar& x, Scalar& s, Scalar& c) noexcept {
    using std::abs;
    // Also false for NaN: NaN and infinities take the std path (which returns NaN).
    if (!(abs(x) <= Scalar(kFastTrigMaxArg))) {
      StdTrig::sincos(x, s, c);
      return;
    }
    Scalar sr, cr;
    const std::uint32_t q = reduced(x, sr, cr);
    place(q, sr, cr, s, c);
  }
  /// sincos() of two angles x1, x2 [rad] (the dynamics' joint angles), the same bits: both
  /// reductions and polynomials first, so that they share the constants' loads, then both
  /// quadrants; one range check for the pair (|x1| + |x2| <= kFastTrigMaxArg, else each alone).
  template <class Scalar>
  static void sincos2(const Scalar& x1, const Scalar& x2, Scalar& s1, Scalar& c1, Scalar& s2,
                      Scalar& c2) noexcept {
    using std::abs;
    if (!(abs(x1) + abs(x2) <= Scalar(kFastTrigMaxArg))) {  // also for NaN
      sincos(x1, s1, c1);
      sincos(x2, s2, c2);
      return;
    }
    Scalar sr1, cr1, sr2, cr2;
    const std::uint32_t q1 = reduced(x1, sr1, cr1);
    const std::uint32_t q2 = reduced(x2, sr2, cr2);
    place(q1, sr1, cr1, s1, c1);
    place(q2, sr2, cr2, s2, c2);
  }

 private:
  /// sin r and cos r of r = x - k pi/2, |r| <= pi/4, for |x| <= kFastTrigMaxArg; returns k.
  template <class Scalar>
  static std::uint32_t reduced(const Scalar& x, Scalar& sr, Scalar& cr) noexcept {
    // k = round(x / (pi/2)): adding and subtracting 1.5 * 2^(p-1) (p = mantissa digits: 2^23
    // for float, 2^52 for double) rounds to the nearest integer for |y| < 2^(p-2), in the
    // default round-to-nearest mode (two instructions, no branch). Needs strict IEEE
    // evaluation: never build this with -ffast-math, which would fold it away.
    const Scalar magic =
        Scalar(1.5) * Scalar(std::uint64_t{1} << (std::numeric_limits<Scalar>::digits - 1));
    const Scalar y = x * Scalar(0.636619772367581343);
    const Scalar t = y + magic;
    const Scalar kf = t - magic;
    Scalar r;
    if constexpr (Fused && std::is_same_v<Scalar, float>) {
      // pi/2 = P1 + P2 - 1.7e-15, P1 the float nearest pi/2 (above it) and P2 < 0 the float
      // nearest the rest.
      // fma(-k, P1, x) is exact: k P1 is exact inside the fma, and x - k P1, a multiple of
      // 2^-24 (|x| < 1, k = 0 or +-1) or of 2^-23 (|x| >= 1: ulp(x) and ulp(P1) = 2^-23 divide
      // it) with |x - k P1| < 1, has at most 24 significant bits. The second fma rounds once;
      // the truncation of pi/2 adds |k| 1.7e-15 <= 9e-12 for |x| <= kFastTrigMaxArg.
      r = std::fma(-kf, -0x1.777a5cp-25f, std::fma(-kf, 0x1.921fb6p+0f, x));
    } else {
      // pi/2 = 1.5703125 + 4.837512969970703125e-4 + 7.54978995489188216e-8 (Cephes DP1..DP3
      // x 2)
      r = ((x - kf * Scalar(1.5703125)) - kf * Scalar(4.837512969970703125e-4)) -
          kf * Scalar(7.54978995489188216e-8);
    }
    const Scalar z = r * r;
    sr = r + r * z *
                 ((Scalar(-1.9515295891e-4) * z + Scalar(8.3321608736e-3)) * z -
                  Scalar(1.6666654611e-1));
    cr = Scalar(1) - Scalar(0.5) * z +
         z * z *
             ((Scalar(2.443315711809948e-5) * z - Scalar(1.388731625493765e-3)) * z +
              Scalar(4.166664568298827e-2));
    // k mod 4 from t's representation: t = 1.5 * 2^(p-1) + k holds 2^(p-2) + k in the low
    // bits of its significand (|k| < 2^(p-2)), and 2^(p-2) is a multiple of 4.
    std::conditional_t<sizeof(Scalar) == 4, std::uint32_t, std::uint64_t> bits;
    static_assert(sizeof bits == sizeof t);
    std::memcpy(&bits, &t, sizeof t);
    return static_cast<std::uint32_t>(bits & 3u);
  }
  /// sin x, cos x from sin r, cos r and the quadrant k mod 4.
  template <class Scalar>
  static void place(std::uint32_t k, const Scalar& sr, const Scalar& cr, Scalar& s,
                    Scalar& c) noexcept {
    switch (k & 3u) {
      case 0u:
        s = sr;
        c = cr;
        break;
      case 1u:
        s = cr;
        c = -sr;
        break;
      case 2u:
        s = -sr;
        c = -cr;
        break;
      default:
        s = -cr;
        c = sr;
        break;
    }
  }
};

/// The firmware's policy: BasicFastTrig with fused multiply-adds where the hardware has them.
using FastTrig = BasicFastTrig<kFastTrigFused>;

}  // namespace exoleg
