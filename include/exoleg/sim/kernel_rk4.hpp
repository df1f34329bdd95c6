// exoleg: one classical RK4 step (sim/rk4.hpp; Hairer, Norsett, Wanner, "Solving Ordinary
// Differential Equations I", 2nd ed., sec. II.1, Table 1.2) of the dynamics kernel
// (dynamics/kernel.hpp) with anchored stages: the firmware's prediction of the next tick.
//
// With a trigonometry policy that sets kAnchoredSteps (SincosTrig, the default, and FastTrig),
// the trigonometry of the three later stages is not evaluated afresh: their angles differ from
// the step's start by the increments d = c h k that rk4_step_from hands each stage (as
// computed, not recovered as theta_stage - theta), and sin/cos(theta + d) follow from the
// angle-sum identity with sin d, cos d from their Taylor series (float-accurate in float, to
// the rounding of the angle sum in double). The rotation holds for d1^2 + d2^2 <=
// kAnchorMaxShift^2 (kAnchorMaxShift = 1/32 rad: joint speeds up to ~30 rad/s at 1 kHz);
// beyond, and for non-finite angles, a stage takes the policy's full sincos. One sincos per
// angle per step instead of four. With StdTrig every stage is evaluated afresh, and the step
// equals rk4_step over exoleg::state_derivative to rounding (tested).
// Fixed size, allocation-free, noexcept, no double literal in float (the motor-controller loop).
#pragma once

#include "exoleg/core/config.hpp"  // EXOLEG_FLATTEN
#include "exoleg/dynamics/kernel.hpp"
#include "exoleg/sim/rk4.hpp"

#include <type_traits>

namespace exoleg {

/// Largest sqrt(d1^2 + d2^2) [rad] for which an RK4 stage reuses the step's trigonometry
/// (so each |d| is at most this).
inline constexpr double kAnchorMaxShift = 1.0 / 32.0;

/// Whether a <= b: the anchored stages' test of a scalar step (a = d1^2 + d2^2 [rad^2],
/// b = kAnchorMaxShift^2). A batch's Lanes have their own overload (core/lanes.hpp: every
/// lane), found by argument-dependent lookup.
template <class Scalar>
bool all_at_most(const Scalar& a, const Scalar& b) noexcept {
  return a <= b;
}

namespace detail {
// The kernel's Scalar is deduced from the kernel alone (x, u and h are identity_t of
// core/types.hpp), so that they convert as they did for a member function.

/// The coefficients of rotate_series in every lane of T: sin d = d (1 + z (s3 + s5 z +
/// s7 z^2)), cos d = one + z (c2 + c4 z + c6 z^2 + c8 z^3), z = d^2 (Taylor series).
template <class T>
struct RotationSeries {
  T s3, s5, s7, c2, c4, c6, c8, one;
};
template <class T>
inline constexpr RotationSeries<T> kRotationSeries = {
    splat<T>(-1.0 / 6.0),  splat<T>(1.0 / 120.0),  splat<T>(-1.0 / 5040.0),
    splat<T>(-0.5),        splat<T>(1.0 / 24.0),   splat<T>(-1.0 / 720.0),
    splat<T>(1.0 / 40320.0), splat<T>(1.0)};

/// The double series of rotate() for T = double or a two-lane SSE2 vector of doubles (each
/// lane an angle), with the constants k (kRotationSeries<T>):
/// sin d = d + d z ((-1/6 + z/120) - z^2/5040), cos d = 1 + z ((-1/2 + z/24) +
/// z^2 (-1/720 + z/40320)), z = d^2.
template <class T>
void rotate_series(const T& s, const T& c, const T& d, T& s_out, T& c_out,
                   const RotationSeries<T>& k) noexcept {
  const T z = d * d;
  const T z2 = z * z;
  const T sp = (k.s3 + z * k.s5) + z2 * k.s7;
  const T cp = (k.c2 + z * k.c4) + z2 * (k.c6 + z * k.c8);
  const T sd = d + d * z * sp;
  const T cd = k.one + z * cp;
  s_out = s * cd + c * sd;
  c_out = c * cd - s * sd;
}

/// sin, cos of (theta + d) from s = sin theta, c = cos theta and a small d [rad] by the
/// angle-sum identity, with sin d and cos d from their Taylor series, z = d^2. float: sin d =
/// d (1 - d^2/6), cos d = 1 - d^2/2 (for |d| <= kAnchorMaxShift the truncation is below
/// d^5/120 = 2.5e-10 and d^4/24 = 4.1e-8, a third of an ulp of 1 in float: float-accurate;
/// FastTrig's own error is up to 9.2e-8). double (and any other scalar): up to d^7 and d^8,
/// the truncation below d^9/9! = 7.3e-20 and d^10/10! = 3.1e-22, under the rounding of the
/// angle sum itself (ulp(1/32) = 3.5e-18 in s sin d + c cos d). The series' history:
/// docs/firmware.md, "The RK4 step in 345 instructions".
template <class Scalar>
void rotate(const Scalar& s, const Scalar& c, const Scalar& d, const Scalar& z, Scalar& s_out,
            Scalar& c_out) noexcept {
  if constexpr (!std::is_same_v<Scalar, float>) {
    rotate_series(s, c, d, s_out, c_out, kRotationSeries<Scalar>);
  } else {
    const Scalar sd = d - d * z * Scalar(1.0 / 6.0);
    const Scalar cd = Scalar(1) - z * Scalar(0.5);
    s_out = s * cd + c * sd;
    c_out = c * cd - s * sd;
  }
}

/// rotate() of both joint angles, theta1 by d1 and theta2 by d2 [rad], z1 = d1^2 and
/// z2 = d2^2 (from the anchor check). In double on SSE2 the two in the lanes of one register
/// (rotate_series, lane by lane), which squares d again: one multiplication of the register
/// costs less than packing z1 and z2 into it (measured: 4 instructions more per RK4 step).
/// Its constants are read through detail::opaque (sincos.hpp: loaded, not rebuilt from
/// scalars by two instructions each).
template <class AngleTrig, class Scalar>
void rotate_both(const AngleTrig& b, const Scalar& d1, const Scalar& d2, const Scalar& z1,
                 const Scalar& z2, AngleTrig& a) noexcept {
#if defined(__SSE2__) && defined(__GNUC__)
  if constexpr (std::is_same_v<Scalar, double>) {
    using V = V2d;
    V so;
    V co;
    rotate_series(V{b.s1, b.s2}, V{b.c1, b.c2}, V{d1, d2}, so, co, *opaque(&kRotationSeries<V>));
    a.s1 = so[0];
    a.s2 = so[1];
    a.c1 = co[0];
    a.c2 = co[1];
    return;
  }
#endif
  rotate(b.s1, b.c1, d1, z1, a.s1, a.c1);
  rotate(b.s2, b.c2, d2, z2, a.s2, a.c2);
}
}  // namespace detail

/// rk4_step(kernel, x, u, h) given the trigonometry of x's angles, base =
/// kernel.trig_of(x(0), x(2)), for a caller that needs it too (the firmware's effort estimator
/// keeps base.c2 for M(q) of the next tick instead of a second sincos). The same step, bit for
/// bit.
template <class Scalar, class Trig>
EXOLEG_FLATTEN State<Scalar> rk4_step(
    const DynamicsKernel<Scalar, Trig>& kernel,
    const typename DynamicsKernel<Scalar, Trig>::AngleTrig& base,
    const detail::identity_t<State<Scalar>>& x, const detail::identity_t<Vector2<Scalar>>& u,
    const detail::identity_t<Scalar>& h) noexcept {
  using AngleTrig = typename DynamicsKernel<Scalar, Trig>::AngleTrig;
  if constexpr (Trig::kAnchoredSteps) {
    auto later_stage = [&kernel, &base](const Scalar& /*t*/, const State<Scalar>& xs,
                                        const Vector2<Scalar>& us,
                                        const State<Scalar>& d) noexcept {
      const Scalar d1 = d(0);  // the stage's angles are theta + d (rk4_step_from)
      const Scalar d2 = d(2);
      const Scalar z1 = d1 * d1;  // also the rotation's d^2
      const Scalar z2 = d2 * d2;
      // d1^2 + d2^2 <= kAnchorMaxShift^2, so |d1|, |d2| <= kAnchorMaxShift (false for NaN).
      if (all_at_most(Scalar(z1 + z2), Scalar(kAnchorMaxShift * kAnchorMaxShift))) {
        AngleTrig a;
        detail::rotate_both(base, d1, d2, z1, z2, a);
        return kernel.state_derivative(a, xs, us);
      }
      return kernel.state_derivative(kernel.trig_of(xs(0), xs(2)), xs, us);
    };
    return exoleg::rk4_step_from(later_stage, Scalar(0), x, kernel.state_derivative(base, x, u),
                                 u, h);
  } else {
    auto f = [&kernel](const Scalar& /*t*/, const State<Scalar>& xs, const Vector2<Scalar>& us,
                       const State<Scalar>& /*d*/) noexcept {
      return kernel.state_derivative(xs, us);
    };
    return exoleg::rk4_step_from(f, Scalar(0), x, kernel.state_derivative(base, x, u), u, h);
  }
}

/// One RK4 step of h [s] from x = [t1 [rad], w1 [rad/s], t2, w2] with u = [tau1, tau2] [N m]
/// held (zero-order hold), through the library's rk4_step_from with the anchored stages above.
/// \return the state at t + h
template <class Scalar, class Trig>
EXOLEG_FLATTEN State<Scalar> rk4_step(const DynamicsKernel<Scalar, Trig>& kernel,
                                      const detail::identity_t<State<Scalar>>& x,
                                      const detail::identity_t<Vector2<Scalar>>& u,
                                      const detail::identity_t<Scalar>& h) noexcept {
  return rk4_step(kernel, kernel.trig_of(x(0), x(2)), x, u, h);
}

/// rk4_step(kernel, x, u, h) of the 3-link kernel given base = kernel.trig_of(angles(x)): the
/// same anchored stages as the 2-link step above (each joint angle's sine and cosine rotated
/// by its stage increment while d1^2 + d2^2 + d3^2 <= kAnchorMaxShift^2, the policy's sincos
/// beyond). One sincos per angle per step instead of four.
template <class Scalar, class Trig>
EXOLEG_FLATTEN JointState<Scalar, 3> rk4_step(
    const ThreeLinkKernel<Scalar, Trig>& kernel,
    const typename ThreeLinkKernel<Scalar, Trig>::AngleTrig& base,
    const detail::identity_t<JointState<Scalar, 3>>& x,
    const detail::identity_t<JointVector<Scalar, 3>>& u,
    const detail::identity_t<Scalar>& h) noexcept {
  using AngleTrig = typename ThreeLinkKernel<Scalar, Trig>::AngleTrig;
  using StateN = JointState<Scalar, 3>;
  using VectorN = JointVector<Scalar, 3>;
  if constexpr (Trig::kAnchoredSteps) {
    auto later_stage = [&kernel, &base](const Scalar& /*t*/, const StateN& xs,
                                        const VectorN& us, const StateN& d) noexcept {
      const Scalar d1 = d(0);
      const Scalar d2 = d(2);
      const Scalar d3 = d(4);
      const Scalar z1 = d1 * d1;
      const Scalar z2 = d2 * d2;
      const Scalar z3 = d3 * d3;
      if (all_at_most(Scalar(z1 + z2 + z3), Scalar(kAnchorMaxShift * kAnchorMaxShift))) {
        AngleTrig a;
        detail::rotate(base.s1, base.c1, d1, z1, a.s1, a.c1);
        detail::rotate(base.s2, base.c2, d2, z2, a.s2, a.c2);
        detail::rotate(base.s3, base.c3, d3, z3, a.s3, a.c3);
        return kernel.state_derivative(a, xs, us);
      }
      return kernel.state_derivative(kernel.trig_of(angles(xs)), xs, us);
    };
    return exoleg::rk4_step_from(later_stage, Scalar(0), x, kernel.state_derivative(base, x, u),
                                 u, h);
  } else {
    auto f = [&kernel](const Scalar& /*t*/, const StateN& xs, const VectorN& us,
                       const StateN& /*d*/) noexcept { return kernel.state_derivative(xs, us); };
    return exoleg::rk4_step_from(f, Scalar(0), x, kernel.state_derivative(base, x, u), u, h);
  }
}

/// One RK4 step of h [s] of the 3-link kernel from x [rad, rad/s] with u [N m] held.
template <class Scalar, class Trig>
EXOLEG_FLATTEN JointState<Scalar, 3> rk4_step(
    const ThreeLinkKernel<Scalar, Trig>& kernel,
    const detail::identity_t<JointState<Scalar, 3>>& x,
    const detail::identity_t<JointVector<Scalar, 3>>& u,
    const detail::identity_t<Scalar>& h) noexcept {
  return rk4_step(kernel, kernel.trig_of(angles(x)), x, u, h);
}

}  // namespace exoleg
