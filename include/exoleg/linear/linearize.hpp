// exoleg: analytic Jacobians of the state derivative f(x, u) (paper eq. 22, exact form).
//
// With qdd = M(q)^-1 r(x, u), r = tau - c(q, qd) - G(q) - B qd, differentiating M qdd = r gives
//   d qdd / dz = M^-1 (dr/dz - (dM/dz) qdd)
// for every state component z, and d qdd / du = M^-1. Unlike the paper's eq. 24 this keeps the
// inertial coupling M12 and the dependence of M on theta2 (docs/model.md, erratum 5).
//
// Also: the state-space model (A, B, C, D) at any operating point, and, clearly separated, the
// paper-style approximation of eq. 24/31 that exists only to reproduce the paper's numbers.
// Analysis of a StateSpace (modes, controllability, observability, Gramians): analysis.hpp.
#pragma once

#include "exoleg/core/constants.hpp"
#include "exoleg/dynamics/dynamics.hpp"

namespace exoleg {

/// Jacobians of xdot = f(x, u) at one state and input.
template <class Scalar>
struct StateJacobians {
  Matrix4<Scalar> A;   ///< df/dx [1/s, 1/s^2 ...] in the state order [t1, w1, t2, w2]
  Matrix42<Scalar> B;  ///< df/du [rad/(s^2 N m)] for u = [tau1, tau2]
};

/// Analytic A = df/dx and B = df/du of the full nonlinear model at (x, u).
/// \param[in] k the model's coefficients; x state [rad, rad/s, rad, rad/s]; u torques [N m]
template <class Scalar>
StateJacobians<Scalar> state_jacobians(const DynamicsCoefficients<Scalar>& k,
                                       const State<Scalar>& x, const Vector2<Scalar>& u) noexcept {
  using std::sin;
  const JointTrig<Scalar> a = joint_trig(angles(x));
  const Scalar w1 = x(1);
  const Scalar w2 = x(3);
  const Scalar s2 = a.s2;
  const Scalar s1 = sin(x(0));
  const Scalar g12s = k.g2 * sin(x(0) + x(2));
  const Scalar hs = k.h * s2;
  const Scalar hc = k.h * a.c2;

  const Matrix2<Scalar> M = mass_matrix_cos(k, a.c2);
  const Vector2<Scalar> qdd = forward_dynamics(k, a, velocities(x), u);

  // Columns of dr/dz for z = t1, w1, t2, w2 (r = tau - c - G - B qd).
  const Vector2<Scalar> dr_dt1(k.g1 * s1 + g12s, g12s);
  const Vector2<Scalar> dr_dw1(hs * Scalar(2) * w2 - k.b1, -hs * Scalar(2) * w1);
  const Vector2<Scalar> dr_dt2(hc * (Scalar(2) * w1 * w2 + w2 * w2) + g12s, -hc * w1 * w1 + g12s);
  const Vector2<Scalar> dr_dw2(hs * (Scalar(2) * w1 + Scalar(2) * w2), -k.b2);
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

/// A and B of a model at (x, u) (computes its coefficients once).
template <class Scalar>
StateJacobians<Scalar> state_jacobians(const LegModel<Scalar>& m, const State<Scalar>& x,
                                       const Vector2<Scalar>& u) noexcept {
  return state_jacobians(coefficients(m), x, u);
}

/// Gravity stiffness dG/dq [N m/rad] at the joint angles q (the Hessian of the potential energy,
/// paper eq. 14-15, 20): symmetric, and positive definite exactly at the stable static
/// equilibria (both links hanging below their joints).
/// \param[in] q joint angles [theta1, theta2] [rad]
template <class Scalar>
Matrix2<Scalar> gravity_jacobian(const DynamicsCoefficients<Scalar>& k,
                                 const Vector2<Scalar>& q) noexcept {
  using std::sin;
  const Scalar g12s = k.g2 * sin(q(0) + q(1));
  Matrix2<Scalar> K;
  K(0, 0) = -k.g1 * sin(q(0)) - g12s;
  K(0, 1) = -g12s;
  K(1, 0) = -g12s;
  K(1, 1) = -g12s;
  return K;
}

/// dG/dq [N m/rad] of a model at q [rad].
template <class Scalar>
Matrix2<Scalar> gravity_jacobian(const LegModel<Scalar>& m, const Vector2<Scalar>& q) noexcept {
  return gravity_jacobian(coefficients(m), q);
}

/// The hanging rest x = [-pi/2, 0, 0, 0] (shank straight down, foot aligned, at rest): the
/// paper's linearization point (eq. 23 read with Figure 5; docs/model.md, erratum 6).
template <class Scalar>
State<Scalar> hanging_rest() noexcept {
  State<Scalar> x;
  x << -Scalar(kHalfPi), Scalar(0), Scalar(0), Scalar(0);
  return x;
}

/// Output matrix y = C x of a leg of N joints with NY = N (the joint angles [theta1, theta2],
/// the paper's C of eq. 24, and theta3 for three links) or NY = 2N (the full state, y = x, in
/// the state order [t1, w1, t2, w2, ...]).
template <class Scalar, int NY, int N = 2>
Eigen::Matrix<Scalar, NY, 2 * N> output_matrix() noexcept {
  static_assert(NY == N || NY == 2 * N, "outputs are the N joint angles or the 2N states");
  Eigen::Matrix<Scalar, NY, 2 * N> C;
  if constexpr (NY == N) {
    C.setZero();
    for (int i = 0; i < N; ++i) C(i, 2 * i) = Scalar(1);
  } else {
    C.setIdentity();
  }
  return C;
}

/// A linear(ized) model at an operating point (x0, u0), in deviation coordinates
/// dx = x - x0, du = u - u0:
///   d(dx)/dt = xdot0 + A dx + B du,     dy = C dx + D du,
/// where xdot0 = f(x0, u0) is zero exactly when (x0, u0) is an equilibrium. Rows and columns
/// are in the paper's order: states [t1, w1, t2, w2], inputs [tau1, tau2]; for a leg of N
/// joints (N = 3: the hip, knee and ankle leg of model/chain.hpp), states [t1, w1, ..., tN, wN]
/// and inputs [tau1 .. tauN].
template <class Scalar, int NY = 2, int N = 2>
struct StateSpace {
  static constexpr int outputs = NY;
  static constexpr int joints = N;
  Eigen::Matrix<Scalar, 2 * N, 2 * N> A;  ///< df/dx [1/s^2 per rad, 1/s per rad/s ...]
  Eigen::Matrix<Scalar, 2 * N, N> B;      ///< df/du [rad/(s^2 N m)]
  Eigen::Matrix<Scalar, NY, 2 * N> C;     ///< output matrix (angles, or the full state)
  Eigen::Matrix<Scalar, NY, N> D;         ///< feedthrough (zero for this plant)
  JointState<Scalar, N> x0;               ///< operating state [rad, rad/s, ...]
  JointVector<Scalar, N> u0;              ///< operating torque [N m]
  JointState<Scalar, N> xdot0;            ///< f(x0, u0): zero at an equilibrium
};

template <int NY = 2>
using StateSpaced = StateSpace<double, NY>;
template <int NY = 2>
using StateSpacef = StateSpace<float, NY>;

/// The exact linearization of the full nonlinear model at any state and torque: A and B are
/// the analytic Jacobians (state_jacobians), C the chosen outputs, D = 0. Keeps the inertial
/// coupling M12 that the paper's eq. 24 drops (docs/model.md, erratum 5).
/// \param[in] x0 operating state [rad, rad/s, rad, rad/s]; u0 operating torque [N m]
template <int NY = 2, class Scalar>
StateSpace<Scalar, NY> linearize(const DynamicsCoefficients<Scalar>& k, const State<Scalar>& x0,
                                 const Vector2<Scalar>& u0) noexcept {
  const StateJacobians<Scalar> J = state_jacobians(k, x0, u0);
  StateSpace<Scalar, NY> ss;
  ss.A = J.A;
  ss.B = J.B;
  ss.C = output_matrix<Scalar, NY>();
  ss.D.setZero();
  ss.x0 = x0;
  ss.u0 = u0;
  ss.xdot0 = state_derivative(k, x0, u0);
  return ss;
}

/// The exact linearization of a model at (x0, u0) (computes its coefficients once).
template <int NY = 2, class Scalar>
StateSpace<Scalar, NY> linearize(const LegModel<Scalar>& m, const State<Scalar>& x0,
                                 const Vector2<Scalar>& u0) noexcept {
  return linearize<NY>(coefficients(m), x0, u0);
}

/// The exact linearization at the hanging rest with zero torque (the paper's operating point).
template <int NY = 2, class Scalar>
StateSpace<Scalar, NY> linearize_at_rest(const DynamicsCoefficients<Scalar>& k) noexcept {
  return linearize<NY>(k, hanging_rest<Scalar>(), Vector2<Scalar>::Zero().eval());
}

/// The exact linearization of a model at the hanging rest with zero torque.
template <int NY = 2, class Scalar>
StateSpace<Scalar, NY> linearize_at_rest(const LegModel<Scalar>& m) noexcept {
  return linearize_at_rest<NY>(coefficients(m));
}

/// The two inertias the paper-style model divides by.
template <class Scalar>
struct PaperStyleInertia {
  Scalar m11_at_zero;  ///< M11 at theta2 = 0, k1 + k2 [kg m^2] (the paper prints 0.8133 + 0.2706)
  Scalar m22;          ///< M22 = I2 + m2 lc2^2 [kg m^2] (eq. 5 gives 0.0566 for test 1)
};

/// The model's own M11(0) and M22 (what exoleg's paper-style model uses by default).
template <class Scalar>
PaperStyleInertia<Scalar> paper_style_inertia(const DynamicsCoefficients<Scalar>& k) noexcept {
  const Matrix2<Scalar> M0 = mass_matrix_cos(k, Scalar(1));  // M at theta2 = 0
  return PaperStyleInertia<Scalar>{M0(0, 0), M0(1, 1)};
}

/// M11(0) and M22 [kg m^2] of a model.
template <class Scalar>
PaperStyleInertia<Scalar> paper_style_inertia(const LegModel<Scalar>& m) noexcept {
  return paper_style_inertia(coefficients(m));
}

/// The PAPER-STYLE approximation of eq. 24 / eq. 31 at the hanging rest, offered only to
/// reproduce the paper: it drops the inertial coupling M12 and freezes M11 at theta2 = 0
/// (docs/model.md, erratum 5):
///   row 2 = -[dG1/dt1, b1, dG1/dt2, 0] / M11(0),   row 4 = -[dG2/dt1, 0, dG2/dt2, b2] / M22,
///   B = [0, 0; 1/M11(0), 0; 0, 0; 0, 1/M22].
/// Its eigenvalues differ from the exact ones (linearize_at_rest): use that for control design.
/// \param[in] inertia the M11(0) and M22 to divide by (pass the paper's 1.0839 to reproduce
///            eq. 31's row 2; the default is the model's own, paper_style_inertia(m))
template <int NY = 2, class Scalar>
StateSpace<Scalar, NY> paper_style_state_space(const DynamicsCoefficients<Scalar>& k,
                                               const PaperStyleInertia<Scalar>& inertia) noexcept {
  const State<Scalar> x0 = hanging_rest<Scalar>();
  const Matrix2<Scalar> K = gravity_jacobian(k, angles(x0));
  StateSpace<Scalar, NY> ss;
  ss.A.setZero();
  ss.A(0, 1) = Scalar(1);
  ss.A(2, 3) = Scalar(1);
  ss.A(1, 0) = -K(0, 0) / inertia.m11_at_zero;
  ss.A(1, 1) = -k.b1 / inertia.m11_at_zero;
  ss.A(1, 2) = -K(0, 1) / inertia.m11_at_zero;
  ss.A(3, 0) = -K(1, 0) / inertia.m22;
  ss.A(3, 2) = -K(1, 1) / inertia.m22;
  ss.A(3, 3) = -k.b2 / inertia.m22;
  ss.B.setZero();
  ss.B(1, 0) = Scalar(1) / inertia.m11_at_zero;
  ss.B(3, 1) = Scalar(1) / inertia.m22;
  ss.C = output_matrix<Scalar, NY>();
  ss.D.setZero();
  ss.x0 = x0;
  ss.u0.setZero();
  ss.xdot0.setZero();  // the paper's model is exactly at rest there (G(q0) = 0)
  return ss;
}

/// The paper-style model of a LegModel with the given inertias.
template <int NY = 2, class Scalar>
StateSpace<Scalar, NY> paper_style_state_space(const LegModel<Scalar>& m,
                                               const PaperStyleInertia<Scalar>& inertia) noexcept {
  return paper_style_state_space<NY>(coefficients(m), inertia);
}

/// The paper-style model with the coefficients' own M11(0) and M22.
template <int NY = 2, class Scalar>
StateSpace<Scalar, NY> paper_style_state_space(const DynamicsCoefficients<Scalar>& k) noexcept {
  return paper_style_state_space<NY>(k, paper_style_inertia(k));
}

/// The paper-style model with the model's own M11(0) and M22.
template <int NY = 2, class Scalar>
StateSpace<Scalar, NY> paper_style_state_space(const LegModel<Scalar>& m) noexcept {
  return paper_style_state_space<NY>(coefficients(m));
}

/// Right-hand side of the linear model in deviation coordinates, d(dx)/dt = xdot0 + A dx + B du,
/// in the form sim/rk4.hpp takes: f(t, dx, du); and the same model in absolute
/// coordinates, derivative(x, u) = xdot0 + A (x - x0) + B (u - u0), which simulate_linear()
/// (simulate.hpp, sim/cvode.hpp) integrates. Holds a copy of the matrices, so it
/// outlives the StateSpace it came from. Allocation-free, noexcept.
template <class Scalar>
struct LinearDynamics {
  Matrix4<Scalar> A;
  Matrix42<Scalar> B;
  State<Scalar> xdot0;
  State<Scalar> x0;    ///< operating state [rad, rad/s, rad, rad/s]
  Vector2<Scalar> u0;  ///< operating torque [N m]

  template <int NY>
  explicit LinearDynamics(const StateSpace<Scalar, NY>& ss) noexcept
      : A(ss.A), B(ss.B), xdot0(ss.xdot0), x0(ss.x0), u0(ss.u0) {}

  /// \param[in] dx deviation from x0 [rad, rad/s, rad, rad/s]; du deviation from u0 [N m]
  State<Scalar> operator()(const Scalar& /*t*/, const State<Scalar>& dx,
                           const Vector2<Scalar>& du) const noexcept {
    return State<Scalar>(xdot0 + A * dx + B * du);
  }

  /// \param[in] x state [rad, rad/s, rad, rad/s]; u torque [N m]
  /// \return the linear model's xdot [rad/s, rad/s^2, rad/s, rad/s^2]
  State<Scalar> derivative(const State<Scalar>& x, const Vector2<Scalar>& u) const noexcept {
    return State<Scalar>(xdot0 + A * (x - x0) + B * (u - u0));
  }
};

}  // namespace exoleg
