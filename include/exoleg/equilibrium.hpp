// exoleg: static equilibria of the leg under constant joint torques, G(q) = tau.
//
// At rest (qd = qdd = 0) the equations of motion M qdd + c + G + B qd = tau reduce to
//   G1 = g1 cos t1 + g2 cos(t1 + t2) = tau1,    G2 = g2 cos(t1 + t2) = tau2
// (paper eq. 20, G(1,1) and G(2,1)), so
//   cos t1 = (tau1 - tau2) / g1,    cos(t1 + t2) = tau2 / g2,
// with g1 = (m1 lc1 + m2 L1) g and g2 = m2 lc2 g. Each cosine has two solutions; the one with
// both links below the knee's horizontal (sin t1 < 0, sin(t1 + t2) < 0) is the minimum of the
// effective potential V(q) - tau.q, whose Hessian
//   [[-g1 sin t1 - g2 sin(t1+t2), -g2 sin(t1+t2)], [-g2 sin(t1+t2), -g2 sin(t1+t2)]]
// is then positive definite: it is the stable equilibrium. A constant ankle torque larger than
// g2 (about 2.84 N m for the paper's test-1 subject) has no equilibrium at all: the foot turns
// over (MODEL.md item 7).
#pragma once

#include <cmath>

#include "exoleg/config.hpp"
#include "exoleg/dynamics.hpp"

namespace exoleg {

/// Largest constant torques [knee, ankle] [N m] that still have a static equilibrium:
/// |tau1 - tau2| <= g1 and |tau2| <= g2 (g1 = (m1 lc1 + m2 L1) g, g2 = m2 lc2 g).
template <class Scalar>
Vector2<Scalar> equilibrium_torque_bounds(const LegModel<Scalar>& m) noexcept {
  const DynamicsCoefficients<Scalar> k = coefficients(m);
  return Vector2<Scalar>(k.g1, k.g2);
}

/// The stable static equilibrium q* = [theta1, theta2] [rad] under constant torques tau [N m]:
/// theta1 = -acos((tau1 - tau2) / g1) in [-pi, 0], theta1 + theta2 = -acos(tau2 / g2) in
/// [-pi, 0]. With tau = 0 it is the hanging rest (-pi/2, 0). Errors (out_of_range) when no
/// equilibrium exists: field "ankle_torque" if |tau2| > g2, "knee_minus_ankle_torque" if
/// |tau1 - tau2| > g1; not_finite for a NaN or infinite torque.
/// On the boundary (|tau2| = g2 or |tau1 - tau2| = g1) the equilibrium is degenerate (the
/// Hessian is singular), neither strictly stable nor unstable.
template <class Scalar>
Result<Vector2<Scalar>> static_equilibrium(const LegModel<Scalar>& m,
                                           const Vector2<Scalar>& tau) noexcept {
  using std::acos;
  const DynamicsCoefficients<Scalar> k = coefficients(m);
  const double g1 = static_cast<double>(k.g1);
  const double g2 = static_cast<double>(k.g2);
  if (Error e = detail::check_range("ankle_torque", tau(1), -g2, g2, "N m")) return e;
  const Scalar diff = tau(0) - tau(1);
  if (Error e = detail::check_range("knee_minus_ankle_torque", diff, -g1, g1, "N m")) return e;
  const Scalar theta1 = -acos(diff / k.g1);
  const Scalar foot_absolute = -acos(tau(1) / k.g2);
  return Vector2<Scalar>(theta1, foot_absolute - theta1);
}

}  // namespace exoleg
