// exoleg: rigid-body dynamics of the 2-DOF leg, derived from the Lagrangian.
//
//   M(q) qdd + C(q, qd) qd + G(q) + B qd = tau                       (paper eq. 18-19, 11)
//
// with the kinetic energy of eq. 12-13 (translation of each centre of mass plus rotation about
// it) and the potential energy of eq. 14-15. Derivation in docs/model.md; references: Spong,
// Hutchinson, Vidyasagar, "Robot Modeling and Control", 2nd ed., sec. 6.4 (two-link planar
// arm), and Goldstein, "Classical Mechanics", 3rd ed., ch. 1.
//
// Differences from the paper (docs/model.md, errata): friction acts on the velocity
// (eq. 11 writes b theta); the Coriolis vector V(1,1) of eq. 20 is replaced by the Lagrangian
// one; the accelerations solve the 2x2 system instead of eq. 28's element-wise inverse.
//
// Everything here is fixed size, allocation-free and noexcept, templated on the scalar
// (float, double, and Eigen's AutoDiffScalar).
#pragma once

#include <Eigen/Core>

#include "exoleg/core/types.hpp"
#include "exoleg/model/leg_model.hpp"

namespace exoleg {


/// The constant coefficients of the closed-form dynamics (the numbers after paper eq. 25):
///   M11 = k1 + k2 cos t2,   M12 = M21 = k3 + k4 cos t2,   M22 = k5,
///   c   = h sin t2 [-(2 w1 w2 + w2^2), w1^2],
///   G1  = g1 cos t1 + g2 cos(t1 + t2),   G2 = g2 cos(t1 + t2).
template <class Scalar>
struct DynamicsCoefficients {
  Scalar k1;  ///< I1 + I2 + m1 lc1^2 + m2 (L1^2 + lc2^2) [kg m^2]
  Scalar k2;  ///< 2 m2 L1 lc2 [kg m^2]
  Scalar k3;  ///< I2 + m2 lc2^2 [kg m^2]
  Scalar k4;  ///< m2 L1 lc2 [kg m^2]
  Scalar k5;  ///< I2 + m2 lc2^2 [kg m^2]
  Scalar h;   ///< m2 L1 lc2 [kg m^2]
  Scalar g1;  ///< (m1 lc1 + m2 L1) g [N m]
  Scalar g2;  ///< m2 lc2 g [N m]
};

/// Coefficients of M, c and G for a model (the paper's printed numbers after eq. 25 are
/// k2 = 0.2706, k4 = 0.1353, g1 = 19.0664, g2 = 2.8373 for test 1).
template <class Scalar>
DynamicsCoefficients<Scalar> coefficients(const LegModel<Scalar>& m) noexcept {
  const Scalar L1 = m.shank.length;
  const Scalar lc1 = m.shank.com;
  const Scalar lc2 = m.foot.com;
  const Scalar m1 = m.shank.mass;
  const Scalar m2 = m.foot.mass;
  const Scalar I1 = m.shank.inertia;
  const Scalar I2 = m.foot.inertia;
  DynamicsCoefficients<Scalar> k{};
  k.k1 = I1 + I2 + m1 * lc1 * lc1 + m2 * (L1 * L1 + lc2 * lc2);
  k.k2 = Scalar(2) * m2 * L1 * lc2;
  k.k3 = I2 + m2 * lc2 * lc2;
  k.k4 = m2 * L1 * lc2;
  k.k5 = k.k3;
  k.h = k.k4;
  k.g1 = (m1 * lc1 + m2 * L1) * m.gravity;
  k.g2 = m2 * lc2 * m.gravity;
  return k;
}

/// Joint-space inertia matrix M(q) [kg m^2] (paper eq. 20, M(1,1)..M(2,2)); depends on theta2.
/// \param[in] q joint angles [theta1, theta2] [rad]
template <class Scalar>
Matrix2<Scalar> mass_matrix(const LegModel<Scalar>& m, const Vector2<Scalar>& q) noexcept {
  using std::cos;
  const DynamicsCoefficients<Scalar> k = coefficients(m);
  const Scalar c2 = cos(q(1));
  Matrix2<Scalar> M;
  M(0, 0) = k.k1 + k.k2 * c2;
  M(0, 1) = k.k3 + k.k4 * c2;
  M(1, 0) = M(0, 1);
  M(1, 1) = k.k5;
  return M;
}

/// Coriolis/centrifugal matrix C(q, qd) [kg m^2/s] from the Christoffel symbols of M, so that
/// c = C qd and Mdot - 2C is skew-symmetric (Spong et al. eq. 6.62).
/// \param[in] q  joint angles [rad];  \param[in] qd joint velocities [rad/s]
template <class Scalar>
Matrix2<Scalar> coriolis_matrix(const LegModel<Scalar>& m, const Vector2<Scalar>& q,
                                const Vector2<Scalar>& qd) noexcept {
  using std::sin;
  const Scalar hs = coefficients(m).h * sin(q(1));
  Matrix2<Scalar> C;
  C(0, 0) = -hs * qd(1);
  C(0, 1) = -hs * (qd(0) + qd(1));
  C(1, 0) = hs * qd(0);
  C(1, 1) = Scalar(0);
  return C;
}

/// Coriolis/centrifugal torque c(q, qd) = C(q, qd) qd [N m] (replaces the paper's V without the
/// friction term; its V(1,1) of eq. 20 is wrong, docs/model.md, erratum 2):
///   c = h sin t2 [-(2 w1 w2 + w2^2), w1^2].
template <class Scalar>
Vector2<Scalar> coriolis(const LegModel<Scalar>& m, const Vector2<Scalar>& q,
                         const Vector2<Scalar>& qd) noexcept {
  using std::sin;
  const Scalar hs = coefficients(m).h * sin(q(1));
  return Vector2<Scalar>(-hs * (Scalar(2) * qd(0) * qd(1) + qd(1) * qd(1)), hs * qd(0) * qd(0));
}

/// Gravity torque G(q) = dV/dq [N m] (paper eq. 20, G(1,1), G(2,1)).
template <class Scalar>
Vector2<Scalar> gravity(const LegModel<Scalar>& m, const Vector2<Scalar>& q) noexcept {
  using std::cos;
  const DynamicsCoefficients<Scalar> k = coefficients(m);
  const Scalar g12 = k.g2 * cos(q(0) + q(1));
  return Vector2<Scalar>(k.g1 * cos(q(0)) + g12, g12);
}

/// Viscous friction torque B qd [N m] (paper eq. 11 with theta_dot, docs/model.md, erratum 1).
template <class Scalar>
Vector2<Scalar> friction(const LegModel<Scalar>& m, const Vector2<Scalar>& qd) noexcept {
  return m.friction.cwiseProduct(qd);
}

/// Closed-form solve of the symmetric 2x2 system M a = r (Cramer's rule). M is positive
/// definite for a valid model (det M >= k1 k5 - k3^2 - ... > 0; tested), so no pivoting.
template <class Scalar>
Vector2<Scalar> solve_mass_matrix(const Matrix2<Scalar>& M, const Vector2<Scalar>& r) noexcept {
  const Scalar inv_det = Scalar(1) / (M(0, 0) * M(1, 1) - M(0, 1) * M(1, 0));
  return Vector2<Scalar>((M(1, 1) * r(0) - M(0, 1) * r(1)) * inv_det,
                         (M(0, 0) * r(1) - M(1, 0) * r(0)) * inv_det);
}

/// Forward dynamics qdd = M^-1 (tau - c - G - B qd) [rad/s^2] (paper eq. 26-27, solved as a
/// 2x2 system: eq. 28's element-wise inverse is wrong, docs/model.md, erratum 3).
/// \param[in] q joint angles [rad]; qd velocities [rad/s]; tau joint torques [knee, ankle] [N m]
template <class Scalar>
Vector2<Scalar> forward_dynamics(const LegModel<Scalar>& m, const Vector2<Scalar>& q,
                                 const Vector2<Scalar>& qd, const Vector2<Scalar>& tau) noexcept {
  using std::cos;
  using std::sin;
  // One evaluation of the trigonometric terms for M, c and G together.
  const DynamicsCoefficients<Scalar> k = coefficients(m);
  const Scalar c2 = cos(q(1));
  const Scalar s2 = sin(q(1));
  const Scalar g12 = k.g2 * cos(q(0) + q(1));
  const Scalar hs = k.h * s2;
  Matrix2<Scalar> M;
  M(0, 0) = k.k1 + k.k2 * c2;
  M(0, 1) = k.k3 + k.k4 * c2;
  M(1, 0) = M(0, 1);
  M(1, 1) = k.k5;
  const Vector2<Scalar> r(tau(0) + hs * (Scalar(2) * qd(0) * qd(1) + qd(1) * qd(1)) -
                              (k.g1 * cos(q(0)) + g12) - m.friction(0) * qd(0),
                          tau(1) - hs * qd(0) * qd(0) - g12 - m.friction(1) * qd(1));
  return solve_mass_matrix(M, r);
}

/// Inverse dynamics tau = M qdd + c + G + B qd [N m] (paper eq. 18-19 with friction).
template <class Scalar>
Vector2<Scalar> inverse_dynamics(const LegModel<Scalar>& m, const Vector2<Scalar>& q,
                                 const Vector2<Scalar>& qd, const Vector2<Scalar>& qdd) noexcept {
  return mass_matrix(m, q) * qdd + coriolis(m, q, qd) + gravity(m, q) + friction(m, qd);
}

/// Kinetic energy T = 1/2 qd' M(q) qd [J] (paper eq. 12-13).
template <class Scalar>
Scalar kinetic_energy(const LegModel<Scalar>& m, const Vector2<Scalar>& q,
                      const Vector2<Scalar>& qd) noexcept {
  return Scalar(0.5) * qd.dot(mass_matrix(m, q) * qd);
}

/// Potential energy V = g (m1 y1 + m2 y2) [J] (paper eq. 14-15), zero with both links
/// horizontal at the knee's height (y measured up from the knee).
template <class Scalar>
Scalar potential_energy(const LegModel<Scalar>& m, const Vector2<Scalar>& q) noexcept {
  using std::sin;
  const DynamicsCoefficients<Scalar> k = coefficients(m);
  return k.g1 * sin(q(0)) + k.g2 * sin(q(0) + q(1));
}

/// Total mechanical energy T + V [J].
template <class Scalar>
Scalar total_energy(const LegModel<Scalar>& m, const Vector2<Scalar>& q,
                    const Vector2<Scalar>& qd) noexcept {
  return kinetic_energy(m, q, qd) + potential_energy(m, q);
}

/// State derivative xdot = f(x, u) = [w1, qdd1, w2, qdd2] (paper eq. 21/27).
/// \param[in] x state [rad, rad/s, rad, rad/s]; u torques [knee, ankle] [N m]
template <class Scalar>
State<Scalar> state_derivative(const LegModel<Scalar>& m, const State<Scalar>& x,
                               const Vector2<Scalar>& u) noexcept {
  const Vector2<Scalar> qdd = forward_dynamics(m, angles(x), velocities(x), u);
  State<Scalar> xd;
  xd << x(1), qdd(0), x(3), qdd(1);
  return xd;
}

}  // namespace exoleg
