// exoleg: the forward dynamics with precomputed coefficients and a trigonometry policy, for
// code that evaluates the model many times per millisecond (the firmware's RK4 prediction).
//
// Same equations as dynamics.hpp (paper eq. 18-21 corrected as in docs/model.md, errata 1-3), with
// two changes of evaluation order only: the coefficients of M, c and G are computed once
// (`make`), and cos(t1 + t2) comes from the angle-sum identity cos t1 cos t2 - sin t1 sin t2,
// so one sincos per joint angle is all the trigonometry an evaluation needs. With StdTrig it
// agrees with exoleg::forward_dynamics to rounding (tested); FastTrig is the opt-in fast path.
#pragma once

#include "exoleg/dynamics/dynamics.hpp"
#include "exoleg/dynamics/fast_trig.hpp"
#include "exoleg/sim/rk4.hpp"

#if defined(__GNUC__)
/// Inline everything a function calls (GCC/Clang): the RK4 step becomes one straight-line
/// function, without the calls into Eigen's assignment loops that -O2 leaves out of line.
#define EXOLEG_FLATTEN __attribute__((flatten))
#else
#define EXOLEG_FLATTEN
#endif

namespace exoleg {

/// Largest |d1| + |d2| [rad] for which an RK4 stage reuses the step's trigonometry.
inline constexpr double kAnchorMaxShift = 1.0 / 32.0;

/// Invariant: `coef` and `friction` come from one valid LegModel (see `make`).
template <class Scalar, class Trig = StdTrig>
struct DynamicsKernel {
  DynamicsCoefficients<Scalar> coef{};  ///< k1..k5, h, g1, g2 of the model [kg m^2], [N m]
  Vector2<Scalar> friction{Vector2<Scalar>::Zero()};  ///< [b1, b2] [N m s/rad]

  /// The kernel of a model (computes its coefficients once).
  static DynamicsKernel make(const LegModel<Scalar>& m) noexcept {
    DynamicsKernel d;
    d.coef = coefficients(m);
    d.friction = m.friction;
    return d;
  }

  /// sin and cos of both joint angles.
  struct AngleTrig {
    Scalar s1, c1;  ///< sin, cos of theta1
    Scalar s2, c2;  ///< sin, cos of theta2
  };

  /// The trigonometry of angles q [rad] through the policy (one sincos per angle).
  static AngleTrig trig_of(const Scalar& theta1, const Scalar& theta2) noexcept {
    AngleTrig a;
    Trig::sincos(theta1, a.s1, a.c1);
    Trig::sincos(theta2, a.s2, a.c2);
    return a;
  }

  /// qdd = M^-1 (tau - c - G - B qd) [rad/s^2] given the trigonometry of q, qd [rad/s] and
  /// tau [N m].
  Vector2<Scalar> forward_dynamics(const AngleTrig& a, const Vector2<Scalar>& qd,
                                   const Vector2<Scalar>& tau) const noexcept {
    const DynamicsCoefficients<Scalar>& k = coef;
    const Scalar g12 = k.g2 * (a.c1 * a.c2 - a.s1 * a.s2);  // g2 cos(t1 + t2)
    const Scalar hs = k.h * a.s2;
    const Scalar m11 = k.k1 + k.k2 * a.c2;
    const Scalar m12 = k.k3 + k.k4 * a.c2;
    const Scalar m22 = k.k5;
    const Scalar r1 = tau(0) + hs * (Scalar(2) * qd(0) * qd(1) + qd(1) * qd(1)) -
                      (k.g1 * a.c1 + g12) - friction(0) * qd(0);
    const Scalar r2 = tau(1) - hs * qd(0) * qd(0) - g12 - friction(1) * qd(1);
    const Scalar inv_det = Scalar(1) / (m11 * m22 - m12 * m12);
    return Vector2<Scalar>((m22 * r1 - m12 * r2) * inv_det, (m11 * r2 - m12 * r1) * inv_det);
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
  /// sets kAnchoredSteps (FastTrig), the trigonometry of the three later stages is not
  /// evaluated afresh: their angles differ from the step's start by d = theta_stage - theta,
  /// and sin/cos(theta + d) follow from the angle-sum identity with sin d, cos d from their
  /// Taylor series (|d1| + |d2| <= kAnchorMaxShift = 1/32 rad, i.e. joint speeds up to ~30
  /// rad/s at 1 kHz; beyond, and for non-finite angles, the policy's full sincos). One sincos
  /// per angle per step instead of four: a float-accurate path, used with FastTrig only.
  EXOLEG_FLATTEN State<Scalar> rk4_step(const State<Scalar>& x, const Vector2<Scalar>& u,
                                        const Scalar& h) const noexcept {
    if constexpr (Trig::kAnchoredSteps) {
      const AngleTrig base = trig_of(x(0), x(2));
      auto f = [this, &base, &x](const Scalar& /*t*/, const State<Scalar>& xs,
                                 const Vector2<Scalar>& us) noexcept {
        if (&xs == &x) return derivative(base, xs, us);  // the first stage: the step's start
        const Scalar d1 = xs(0) - x(0);
        const Scalar d2 = xs(2) - x(2);
        using std::abs;
        if (abs(d1) + abs(d2) <= Scalar(kAnchorMaxShift)) {  // false for NaN
          AngleTrig a;
          rotate(base.s1, base.c1, d1, a.s1, a.c1);
          rotate(base.s2, base.c2, d2, a.s2, a.c2);
          return derivative(a, xs, us);
        }
        return derivative(trig_of(xs(0), xs(2)), xs, us);
      };
      return exoleg::rk4_step(f, Scalar(0), x, u, h);
    } else {
      auto f = [this](const Scalar& /*t*/, const State<Scalar>& xs,
                      const Vector2<Scalar>& us) noexcept { return state_derivative(xs, us); };
      return exoleg::rk4_step(f, Scalar(0), x, u, h);
    }
  }

 private:
  State<Scalar> derivative(const AngleTrig& a, const State<Scalar>& x,
                           const Vector2<Scalar>& u) const noexcept {
    const Vector2<Scalar> qdd = forward_dynamics(a, Vector2<Scalar>(x(1), x(3)), u);
    State<Scalar> xd;
    xd << x(1), qdd(0), x(3), qdd(1);
    return xd;
  }

  /// sin, cos of (theta + d) from s = sin theta, c = cos theta and a small d [rad], with
  /// sin d = d (1 - d^2/6) and cos d = 1 - d^2/2 (1 - d^2/12) (Taylor; for |d| <=
  /// kAnchorMaxShift the truncation is below d^5/120 = 2.5e-10 and d^6/720 = 1.3e-12).
  static void rotate(const Scalar& s, const Scalar& c, const Scalar& d, Scalar& s_out,
                     Scalar& c_out) noexcept {
    const Scalar z = d * d;
    const Scalar sd = d - d * z * Scalar(1.0 / 6.0);
    const Scalar cd = Scalar(1) - z * Scalar(0.5) + z * z * Scalar(1.0 / 24.0);
    s_out = s * cd + c * sd;
    c_out = c * cd - s * sd;
  }
};

}  // namespace exoleg
