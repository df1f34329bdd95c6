// exoleg: analytic Jacobians of the state derivative f(x, u) (paper eq. 22, exact form).
//
// With qdd = M(q)^-1 r(x, u), r = tau - c(q, qd) - G(q) - B qd, differentiating M qdd = r gives
//   d qdd / dz = M^-1 (dr/dz - (dM/dz) qdd)
// for every state component z, and d qdd / du = M^-1. Unlike the paper's eq. 24 this keeps the
// inertial coupling M12 and the dependence of M on theta2 (MODEL.md item 5).
#pragma once

#include "exoleg/dynamics.hpp"

namespace exoleg {

/// Jacobians of xdot = f(x, u) at one state and input.
template <class Scalar>
struct StateJacobians {
  Matrix4<Scalar> A;   ///< df/dx [1/s, 1/s^2 ...] in the state order [t1, w1, t2, w2]
  Matrix42<Scalar> B;  ///< df/du [rad/(s^2 N m)] for u = [tau1, tau2]
};

/// Analytic A = df/dx and B = df/du of the full nonlinear model at (x, u).
/// \param[in] x state [rad, rad/s, rad, rad/s]; u torques [N m]
template <class Scalar>
StateJacobians<Scalar> state_jacobians(const LegModel<Scalar>& m, const State<Scalar>& x,
                                       const Vector2<Scalar>& u) noexcept {
  using std::cos;
  using std::sin;
  const DynamicsCoefficients<Scalar> k = coefficients(m);
  const Scalar w1 = x(1);
  const Scalar w2 = x(3);
  const Scalar c2 = cos(x(2));
  const Scalar s2 = sin(x(2));
  const Scalar s1 = sin(x(0));
  const Scalar g12s = k.g2 * sin(x(0) + x(2));
  const Scalar hs = k.h * s2;
  const Scalar hc = k.h * c2;

  Matrix2<Scalar> M;
  M(0, 0) = k.k1 + k.k2 * c2;
  M(0, 1) = k.k3 + k.k4 * c2;
  M(1, 0) = M(0, 1);
  M(1, 1) = k.k5;
  const Vector2<Scalar> qdd = forward_dynamics(m, angles(x), velocities(x), u);

  // Columns of dr/dz for z = t1, w1, t2, w2 (r = tau - c - G - B qd).
  const Vector2<Scalar> dr_dt1(k.g1 * s1 + g12s, g12s);
  const Vector2<Scalar> dr_dw1(hs * Scalar(2) * w2 - m.friction(0), -hs * Scalar(2) * w1);
  const Vector2<Scalar> dr_dt2(hc * (Scalar(2) * w1 * w2 + w2 * w2) + g12s, -hc * w1 * w1 + g12s);
  const Vector2<Scalar> dr_dw2(hs * (Scalar(2) * w1 + Scalar(2) * w2), -m.friction(1));
  // (dM/dt2) qdd, the only configuration dependence of M.
  const Vector2<Scalar> dM_dt2_qdd(-k.k2 * s2 * qdd(0) - k.k4 * s2 * qdd(1), -k.k4 * s2 * qdd(0));

  const Vector2<Scalar> a_t1 = solve_mass_matrix(M, dr_dt1);
  const Vector2<Scalar> a_w1 = solve_mass_matrix(M, dr_dw1);
  const Vector2<Scalar> a_t2 = solve_mass_matrix(M, Vector2<Scalar>(dr_dt2 - dM_dt2_qdd));
  const Vector2<Scalar> a_w2 = solve_mass_matrix(M, dr_dw2);
  const Vector2<Scalar> b_1 = solve_mass_matrix(M, Vector2<Scalar>(Scalar(1), Scalar(0)));
  const Vector2<Scalar> b_2 = solve_mass_matrix(M, Vector2<Scalar>(Scalar(0), Scalar(1)));

  StateJacobians<Scalar> J;
  J.A.setZero();
  J.A(0, 1) = Scalar(1);
  J.A(2, 3) = Scalar(1);
  for (int i = 0; i < 2; ++i) {
    const int row = 2 * i + 1;  // rows of omega1dot, omega2dot
    J.A(row, 0) = a_t1(i);
    J.A(row, 1) = a_w1(i);
    J.A(row, 2) = a_t2(i);
    J.A(row, 3) = a_w2(i);
  }
  J.B.setZero();
  J.B(1, 0) = b_1(0);
  J.B(3, 0) = b_1(1);
  J.B(1, 1) = b_2(0);
  J.B(3, 1) = b_2(1);
  return J;
}

}  // namespace exoleg
