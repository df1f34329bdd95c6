// exoleg: the Jacobians A = df/dx and B = df/du of a leg of N joints (LegChain,
// model/chain.hpp) by forward-mode automatic differentiation (Eigen's AutoDiffScalar: Griewank
// and Walther, "Evaluating Derivatives", 2nd ed., ch. 3), exact to rounding like the 2-link
// leg's analytic state_jacobians() (linearize.hpp), which they equal for N = 2
// (tests/linear/test_chain_jacobians.cpp).
//
// Fixed size: the derivative vector has 3N entries (the 2N states and the N torques), so no
// allocation; float or double. Also the exact linearization of a chain (StateSpace, as
// linearize() of the 2-link leg).
#pragma once

#include <Eigen/Core>
// AutoDiff needs Eigen/Core first.
#include <unsupported/Eigen/AutoDiff>

#include "exoleg/dynamics/chain.hpp"
#include "exoleg/linear/linearize.hpp"

namespace exoleg {

/// A and B of xdot = f(x, u) for a leg of N joints.
template <class Scalar, int N>
struct ChainStateJacobians {
  Eigen::Matrix<Scalar, 2 * N, 2 * N> A;  ///< df/dx, state order [t1, w1, ..., tN, wN]
  Eigen::Matrix<Scalar, 2 * N, N> B;      ///< df/du [rad/(s^2 N m)], u = [tau1 .. tauN]
};

/// A = df/dx and B = df/du of the chain's state derivative at the state x [rad, rad/s] and
/// the torques u [N m], by AutoDiff through the generic chain functions (dynamics/chain.hpp).
template <class Scalar, int N>
ChainStateJacobians<Scalar, N> chain_state_jacobians(
    const LegChain<Scalar, N>& chain, const detail::identity_t<JointState<Scalar, N>>& x,
    const detail::identity_t<JointVector<Scalar, N>>& u) noexcept {
  using Derivatives = Eigen::Matrix<Scalar, 3 * N, 1>;
  using AD = Eigen::AutoDiffScalar<Derivatives>;
  const LegChain<AD, N> c = chain.template cast<AD>();
  JointState<AD, N> xa;
  JointVector<AD, N> ua;
  for (int i = 0; i < 2 * N; ++i) xa(i) = AD(x(i), 3 * N, i);
  for (int i = 0; i < N; ++i) ua(i) = AD(u(i), 3 * N, 2 * N + i);
  const JointState<AD, N> f = state_derivative(c, xa, ua);
  ChainStateJacobians<Scalar, N> J;
  for (int r = 0; r < 2 * N; ++r) {
    J.A.row(r) = f(r).derivatives().template head<2 * N>().transpose();
    J.B.row(r) = f(r).derivatives().template tail<N>().transpose();
  }
  return J;
}

/// The hanging rest of a leg of N joints: x = [-pi/2, 0, 0, ...] (the whole leg straight down,
/// at rest; docs/model.md).
template <class Scalar, int N>
JointState<Scalar, N> chain_hanging_rest() noexcept {
  JointState<Scalar, N> x = JointState<Scalar, N>::Zero();
  x(0) = -Scalar(kHalfPi);
  return x;
}

/// The exact linearization of a leg of N joints at (x0, u0): A and B its AutoDiff Jacobians
/// (chain_state_jacobians), C the NY outputs (N: the joint angles; 2N: the state), D = 0, and
/// xdot0 = f(x0, u0).
/// \param[in] x0 operating state [rad, rad/s]; u0 operating torques [N m]
template <int NY, class Scalar, int N>
StateSpace<Scalar, NY, N> linearize(const LegChain<Scalar, N>& chain,
                                    const detail::identity_t<JointState<Scalar, N>>& x0,
                                    const detail::identity_t<JointVector<Scalar, N>>& u0) noexcept {
  const ChainStateJacobians<Scalar, N> J = chain_state_jacobians(chain, x0, u0);
  StateSpace<Scalar, NY, N> ss;
  ss.A = J.A;
  ss.B = J.B;
  ss.C = output_matrix<Scalar, NY, N>();
  ss.D.setZero();
  ss.x0 = x0;
  ss.u0 = u0;
  ss.xdot0 = state_derivative(chain, x0, u0);
  return ss;
}

}  // namespace exoleg
