// exoleg: the forward dynamics with precomputed coefficients and a trigonometry policy, for
// code that evaluates the model many times per millisecond (the firmware's RK4 prediction).
//
// Same equations as dynamics.hpp (paper eq. 18-21 corrected as in docs/model.md, errata 1-3), with
// three changes of evaluation order only: the coefficients (coefficients.hpp) and 1/k5 are
// computed once (`make`); cos(t1 + t2) comes from the angle-sum identity cos t1 cos t2 -
// sin t1 sin t2, so one sincos per joint angle is all the trigonometry an evaluation needs; and
// in float (the firmware) M qdd = r is solved by elimination with the constant M22 = k5 as the
// pivot (dynamics.hpp's solve_mass_matrix(M, r, inv_m22)) instead of Cramer's rule. M and the bias
// come from dynamics.hpp's mass_matrix_cos and bias_torque, as everywhere. The default policy
// SincosTrig (exoleg::sincos, within 2 ulp) is what exoleg::forward_dynamics uses for float and
// double; with StdTrig the kernel agrees with exoleg::forward_dynamics to rounding (tested);
// FastTrig is the firmware's path (anchored RK4 stages).
#pragma once

#include "exoleg/core/config.hpp"  // EXOLEG_FLATTEN
#include "exoleg/dynamics/dynamics.hpp"
#include "exoleg/dynamics/fast_trig.hpp"
#include "exoleg/sim/rk4.hpp"

#include <type_traits>


namespace exoleg {

namespace detail {
/// The coefficients of DynamicsKernel::rotate_series in every lane of T: sin d = d (1 + z (s3 +
/// s5 z + s7 z^2)), cos d = one + z (c2 + c4 z + c6 z^2 + c8 z^3), z = d^2 (Taylor series).
template <class T>
struct RotationSeries {
  T s3, s5, s7, c2, c4, c6, c8, one;
};
template <class T>
inline constexpr RotationSeries<T> kRotationSeries = {
    splat<T>(-1.0 / 6.0),  splat<T>(1.0 / 120.0),  splat<T>(-1.0 / 5040.0),
    splat<T>(-0.5),        splat<T>(1.0 / 24.0),   splat<T>(-1.0 / 720.0),
    splat<T>(1.0 / 40320.0), splat<T>(1.0)};
}  // namespace detail

/// Largest sqrt(d1^2 + d2^2) [rad] for which an RK4 stage reuses the step's trigonometry
/// (so each |d| is at most this).
inline constexpr double kAnchorMaxShift = 1.0 / 32.0;

/// Invariant: `coef` is valid (from a valid LegModel, or from try_make_coefficients).
template <class Scalar, class Trig = SincosTrig>
struct DynamicsKernel {
  DynamicsCoefficients<Scalar> coef{};  ///< k1..k5, h, g1, g2, b1, b2 [kg m^2], [N m], [N m s/rad]
  /// 1 / coef.k5 [1/(kg m^2)] (set by make): the pivot of the float kernel's solve (double
  /// solves by Cramer's rule and does not read it).
  Scalar inv_k5{};

  /// The kernel of a set of coefficients.
  static DynamicsKernel make(const DynamicsCoefficients<Scalar>& k) noexcept {
    DynamicsKernel d;
    d.coef = k;
    d.inv_k5 = Scalar(1) / k.k5;
    return d;
  }
  /// The kernel of a model (computes its coefficients once).
  static DynamicsKernel make(const LegModel<Scalar>& m) noexcept { return make(coefficients(m)); }

  /// sin and cos of both joint angles.
  struct AngleTrig {
    Scalar s1, c1;  ///< sin, cos of theta1
    Scalar s2, c2;  ///< sin, cos of theta2
  };

  /// The trigonometry of angles q [rad] through the policy (one sincos per angle).
  static AngleTrig trig_of(const Scalar& theta1, const Scalar& theta2) noexcept {
    AngleTrig a;
    Trig::sincos2(theta1, theta2, a.s1, a.c1, a.s2, a.c2);
    return a;
  }

  /// What M and the bias need, with cos(t1 + t2) = cos t1 cos t2 - sin t1 sin t2.
  static JointTrig<Scalar> joint_trig_of(const AngleTrig& a) noexcept {
    return JointTrig<Scalar>{a.c1, a.s2, a.c2, a.c1 * a.c2 - a.s1 * a.s2};
  }

  /// qdd = M^-1 (tau - c - G - B qd) [rad/s^2] given the trigonometry of q, qd [rad/s] and
  /// tau [N m]: exoleg::forward_dynamics's M and bias; in float solved with k5 as the pivot,
  /// otherwise exoleg::forward_dynamics itself (Cramer's rule).
  Vector2<Scalar> forward_dynamics(const AngleTrig& a, const Vector2<Scalar>& qd,
                                   const Vector2<Scalar>& tau) const noexcept {
    const JointTrig<Scalar> t = joint_trig_of(a);
    if constexpr (std::is_same_v<Scalar, float>) {
      // The firmware's kernel (an in-order Cortex-M4F, where instructions are cycles): the
      // pivot-k5 elimination, 4 operations fewer per evaluation.
      const Vector2<Scalar> r = tau - bias_torque(coef, t, qd);
      return solve_mass_matrix(mass_matrix_cos(coef, t.c2), r, inv_k5);
    } else {
      // Out of order (the desktop's double) the step is bound by its dependency chain, which
      // Cramer's rule keeps shorter: RK4 step 187-198 ns against 217-223 ns with the pivot
      // elimination (x86-64 Xeon, 2026-12-17). exoleg::forward_dynamics, bit for bit.
      return exoleg::forward_dynamics(coef, t, qd, tau);
    }
  }

  /// qdd = M^-1 (tau - c - G - B qd) [rad/s^2]; q [rad], qd [rad/s], tau [N m].
  Vector2<Scalar> forward_dynamics(const Vector2<Scalar>& q, const Vector2<Scalar>& qd,
                                   const Vector2<Scalar>& tau) const noexcept {
    return forward_dynamics(trig_of(q(0), q(1)), qd, tau);
  }

  /// xdot = [w1, qdd1, w2, qdd2] for x = [t1, w1, t2, w2], u = [tau1, tau2] [N m].
  State<Scalar> state_derivative(const State<Scalar>& x, const Vector2<Scalar>& u) const noexcept {
    return derivative(trig_of(x(0), x(2)), x, u);
  }

  /// One RK4 step of h [s] with u held, through the library's rk4_step. With a policy that
  /// sets kAnchoredSteps (SincosTrig, the default, and FastTrig), the trigonometry of the three
  /// later stages is not evaluated afresh: their angles differ from the step's start by the
  /// increments d = c h k that rk4_step_from hands each stage (as computed, not recovered as
  /// theta_stage - theta), and sin/cos(theta + d) follow from the angle-sum identity with
  /// sin d, cos d from their Taylor series (`rotate`: float-accurate in float, to the
  /// rounding of the angle sum in double, both angles in one SSE2 register; d1^2 + d2^2 <=
  /// kAnchorMaxShift^2, kAnchorMaxShift = 1/32 rad, i.e. joint speeds up to ~30 rad/s at
  /// 1 kHz, checked on the squares the float rotation needs anyway; beyond, and for
  /// non-finite angles, the policy's full sincos). One sincos
  /// per angle per step instead of four, and the three later stages no longer wait for a
  /// range reduction. The first stage, at the step's start, is evaluated here from that one
  /// sincos and handed to rk4_step_from.
  EXOLEG_FLATTEN State<Scalar> rk4_step(const State<Scalar>& x, const Vector2<Scalar>& u,
                                        const Scalar& h) const noexcept {
    return rk4_step(trig_of(x(0), x(2)), x, u, h);
  }

  /// rk4_step() given the trigonometry of x's angles, base = trig_of(x(0), x(2)), for a
  /// caller that needs it too (the firmware's effort estimator keeps base.c2 for M(q) of the
  /// next tick instead of a second sincos). The same step, bit for bit.
  EXOLEG_FLATTEN State<Scalar> rk4_step(const AngleTrig& base, const State<Scalar>& x,
                                        const Vector2<Scalar>& u, const Scalar& h) const noexcept {
    if constexpr (Trig::kAnchoredSteps) {
      auto later_stage = [this, &base](const Scalar& /*t*/, const State<Scalar>& xs,
                                       const Vector2<Scalar>& us, const State<Scalar>& d) noexcept {
        const Scalar d1 = d(0);  // the stage's angles are theta + d (rk4_step_from)
        const Scalar d2 = d(2);
        const Scalar z1 = d1 * d1;  // also the rotation's d^2
        const Scalar z2 = d2 * d2;
        // d1^2 + d2^2 <= kAnchorMaxShift^2, so |d1|, |d2| <= kAnchorMaxShift (false for NaN).
        if (z1 + z2 <= Scalar(kAnchorMaxShift * kAnchorMaxShift)) {
          AngleTrig a;
          rotate_both(base, d1, d2, z1, z2, a);
          return derivative(a, xs, us);
        }
        return derivative(trig_of(xs(0), xs(2)), xs, us);
      };
      return exoleg::rk4_step_from(later_stage, Scalar(0), x, derivative(base, x, u), u, h);
    } else {
      auto f = [this](const Scalar& /*t*/, const State<Scalar>& xs, const Vector2<Scalar>& us,
                      const State<Scalar>& /*d*/) noexcept { return state_derivative(xs, us); };
      return exoleg::rk4_step_from(f, Scalar(0), x, derivative(base, x, u), u, h);
    }
  }

 private:
  State<Scalar> derivative(const AngleTrig& a, const State<Scalar>& x,
                           const Vector2<Scalar>& u) const noexcept {
    return state_rate(x, forward_dynamics(a, velocities(x), u));
  }

  /// sin, cos of (theta + d) from s = sin theta, c = cos theta and a small d [rad] by the
  /// angle-sum identity, with sin d and cos d from their Taylor series. float: sin d =
  /// d (1 - d^2/6), cos d = 1 - d^2/2 (for |d| <= kAnchorMaxShift the truncation is below
  /// d^5/120 = 2.5e-10 and d^4/24 = 4.1e-8, a third of an ulp of 1 in float: float-accurate;
  /// FastTrig's own error is up to 9.2e-8; the d^4/24 term, two operations per angle, went on
  /// 2026-12-17). double (and any other scalar):
  /// up to d^7 and d^8, the truncation below d^9/9! = 7.3e-20 and d^10/10! = 3.1e-22, under the
  /// rounding of the angle sum itself (ulp(1/32) = 3.5e-18 in s sin d + c cos d; before
  /// 2026-12-17 the series went to d^9 and d^10, five more operations per angle for nothing).
  static void rotate(const Scalar& s, const Scalar& c, const Scalar& d, const Scalar& z,
                     Scalar& s_out, Scalar& c_out) noexcept {
    if constexpr (!std::is_same_v<Scalar, float>) {
      rotate_series(s, c, d, s_out, c_out, detail::kRotationSeries<Scalar>);
    } else {
      const Scalar sd = d - d * z * Scalar(1.0 / 6.0);
      const Scalar cd = Scalar(1) - z * Scalar(0.5);
      s_out = s * cd + c * sd;
      c_out = c * cd - s * sd;
    }
  }

  /// The double series of rotate() for T = double or a two-lane SSE2 vector of doubles (each
  /// lane an angle), with the constants k (detail::kRotationSeries<T>):
  /// sin d = d + d z ((-1/6 + z/120) - z^2/5040), cos d = 1 + z ((-1/2 + z/24) +
  /// z^2 (-1/720 + z/40320)), z = d^2.
  template <class T>
  static void rotate_series(const T& s, const T& c, const T& d, T& s_out, T& c_out,
                            const detail::RotationSeries<T>& k) noexcept {
    const T z = d * d;
    const T z2 = z * z;
    const T sp = (k.s3 + z * k.s5) + z2 * k.s7;
    const T cp = (k.c2 + z * k.c4) + z2 * (k.c6 + z * k.c8);
    const T sd = d + d * z * sp;
    const T cd = k.one + z * cp;
    s_out = s * cd + c * sd;
    c_out = c * cd - s * sd;
  }

  /// rotate() of both joint angles, theta1 by d1 and theta2 by d2 [rad], z1 = d1^2 and
  /// z2 = d2^2 (from the anchor check). In double on SSE2 the two in the lanes of one register
  /// (rotate_series, lane by lane), which squares d again: one multiplication of the register
  /// costs less than packing z1 and z2 into it (measured: 4 instructions more per RK4 step).
  /// Its constants are read through detail::opaque (sincos.hpp: loaded, not rebuilt from
  /// scalars by two instructions each).
  static void rotate_both(const AngleTrig& b, const Scalar& d1, const Scalar& d2,
                          const Scalar& z1, const Scalar& z2, AngleTrig& a) noexcept {
#if defined(__SSE2__) && defined(__GNUC__)
    if constexpr (std::is_same_v<Scalar, double>) {
      using V = detail::V2d;
      V so;
      V co;
      rotate_series(V{b.s1, b.s2}, V{b.c1, b.c2}, V{d1, d2}, so, co,
                    *detail::opaque(&detail::kRotationSeries<V>));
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
};

}  // namespace exoleg
