// exoleg control: LQR about an operating point of the exact linear model.
//
// The plant is linearized at a static equilibrium x0 = [q0(0), 0, q0(1), 0] held by the
// torque u0 = G(q0) with the *exact* Jacobians of linearize.hpp (state_jacobians; not the
// paper's eq. 24, which drops M12, docs/model.md, erratum 5). The gain K = R^-1 B'P comes from the
// stabilizing CARE solution (care.hpp), minimizing integral(dx'Q dx + du'R du) dt
// (Anderson & Moore, "Optimal Control: Linear Quadratic Methods", 1990, ch. 3).
//
// The control law, about a moving reference, with gravity feedforward of the believed model:
//   tau = G(q_ref) - K (x - x_ref),   x_ref = [q_ref(0), qd_ref(0), q_ref(1), qd_ref(1)].
// At the operating point this is exactly u0 + K(x0 - x): the linear design is recovered.
// The same for the 3-link leg (N = 3: K is 3 x 6, A and B by AutoDiff of the chain).
#pragma once

#include "exoleg/control/care.hpp"
#include "exoleg/control/types.hpp"
#include "exoleg/linear/chain_jacobians.hpp"
#include "exoleg/linear/linearize.hpp"

namespace exoleg::control {

/// LQR weights for a leg of N joints. Defaults by Bryson's rule (Bryson & Ho 1975, sec. 5.4):
/// 1/(acceptable deviation)^2 with 0.05 rad on every angle, 0.5 rad/s on every speed, and on
/// the torques 15 N m knee and 3 N m ankle (N = 2), or 30 N m hip, 15 N m knee and 3 N m ankle
/// (N = 3: the hip carries the whole leg; docs/control.md, "LQR").
template <class Scalar, int N = 2>
struct LqrWeights {
  static_assert(N == 2 || N == 3, "the 2-link or the 3-link leg");
  Eigen::Matrix<Scalar, 2 * N, 2 * N> Q = default_q();
  Eigen::Matrix<Scalar, N, N> R = default_r();

  static Eigen::Matrix<Scalar, 2 * N, 2 * N> default_q() noexcept {
    JointState<Scalar, N> d;
    for (int i = 0; i < N; ++i) {
      d(2 * i) = Scalar(400);     // (0.05 rad)^-2
      d(2 * i + 1) = Scalar(4);   // (0.5 rad/s)^-2
    }
    return d.asDiagonal();
  }
  static Eigen::Matrix<Scalar, N, N> default_r() noexcept {
    JointVector<Scalar, N> d;
    if constexpr (N == 2) {
      d << Scalar(1) / Scalar(225), Scalar(1) / Scalar(9);
    } else {
      d << Scalar(1) / Scalar(900), Scalar(1) / Scalar(225), Scalar(1) / Scalar(9);
    }
    return d.asDiagonal();
  }
};

/// An LQR design for a leg of N joints: the gain and everything it was computed from.
template <class Scalar, int N = 2>
struct LqrDesign {
  using GainN = Eigen::Matrix<Scalar, N, 2 * N>;
  using MatrixS = Eigen::Matrix<Scalar, 2 * N, 2 * N>;
  GainN K = GainN::Zero();                                       ///< [N m/rad, N m s/rad]
  MatrixS P = MatrixS::Zero();                                   ///< CARE solution
  MatrixS A = MatrixS::Zero();                                   ///< exact df/dx at (x0, u0)
  Eigen::Matrix<Scalar, 2 * N, N> B = Eigen::Matrix<Scalar, 2 * N, N>::Zero();  ///< df/du
  JointState<Scalar, N> x0 = JointState<Scalar, N>::Zero();     ///< operating point (at rest)
  JointVector<Scalar, N> u0 = JointVector<Scalar, N>::Zero();   ///< equilibrium torque [N m]
};

}  // namespace exoleg::control

namespace exoleg::detail {
/// The CARE and the gain of an LQR design whose A, B are set (control/lqr.hpp).
template <class Scalar, int N>
Result<control::LqrDesign<Scalar, N>> finish_lqr(control::LqrDesign<Scalar, N> d,
                                                 const control::LqrWeights<Scalar, N>& w) noexcept {
  const Result<control::CareSolution<Scalar, 2 * N>> s =
      control::solve_care<Scalar, 2 * N, N>(d.A, d.B, w.Q, w.R);
  if (!s.ok()) return s.error();
  d.P = s.value().P;
  d.K = w.R.partialPivLu().solve(d.B.transpose() * d.P);
  if (!all_finite(d.K)) return computation_error("lqr", Errc::singular);
  return d;
}
}  // namespace exoleg::detail

namespace exoleg::control {

/// LQR design at the static equilibrium q0 [rad] of the believed model, or why there is none:
/// the CARE's Error (field "care": not_stabilizable, not_converged, singular), or
/// {Errc::singular, "lqr"} when R is singular (the gain is not finite).
template <class Scalar>
Result<LqrDesign<Scalar>> design_lqr(const DynamicsCoefficients<Scalar>& k,
                                     const Vector2<Scalar>& q0,
                                     const LqrWeights<Scalar>& w = LqrWeights<Scalar>{}) noexcept {
  LqrDesign<Scalar> d;
  d.x0 = make_state(q0, Vector2<Scalar>(Vector2<Scalar>::Zero()));
  d.u0 = gravity(k, q0);
  const StateJacobians<Scalar> J = state_jacobians(k, d.x0, d.u0);
  d.A = J.A;
  d.B = J.B;
  return exoleg::detail::finish_lqr(d, w);
}

/// LQR design at q0 [rad] for a model (computes its coefficients once).
template <class Scalar>
Result<LqrDesign<Scalar>> design_lqr(const LegModel<Scalar>& model, const Vector2<Scalar>& q0,
                                     const LqrWeights<Scalar>& w = LqrWeights<Scalar>{}) noexcept {
  return design_lqr(coefficients(model), q0, w);
}

/// LQR design at the static equilibrium q0 [rad] of the 3-link leg (hip, knee, ankle): held
/// by u0 = G(q0), A and B the exact Jacobians by AutoDiff (chain_state_jacobians,
/// linear/chain_jacobians.hpp); errors as for the 2-link design.
template <class Scalar>
Result<LqrDesign<Scalar, 3>> design_lqr(
    const LegChain<Scalar, 3>& chain, const JointVector<Scalar, 3>& q0,
    const LqrWeights<Scalar, 3>& w = LqrWeights<Scalar, 3>{}) noexcept {
  LqrDesign<Scalar, 3> d;
  d.x0 = make_state(q0, JointVector<Scalar, 3>::Zero());
  d.u0 = gravity(chain, q0);
  const ChainStateJacobians<Scalar, 3> J = chain_state_jacobians(chain, d.x0, d.u0);
  d.A = J.A;
  d.B = J.B;
  return exoleg::detail::finish_lqr(d, w);
}

/// The LQR tick of a leg of N joints (same interface as the controllers of controllers.hpp).
template <class Scalar, int N = 2>
class Lqr {
 public:
  using Model = LegOf<Scalar, N>;
  using StateN = JointState<Scalar, N>;
  using VectorN = JointVector<Scalar, N>;
  using GainN = Eigen::Matrix<Scalar, N, 2 * N>;
  static constexpr int kJoints = N;

  /// \param[in] model believed model (gravity feedforward, torque limit)
  /// \param[in] K gain [N x 2N] from design_lqr (possibly computed in double and cast)
  Lqr(const Model& model, const GainN& K) noexcept
      : model_(model), coef_(coefficients(model)), K_(K) {}

  Command<Scalar, N> update(const StateN& x, const Reference<Scalar, N>& ref,
                            const Scalar& /*dt*/) noexcept {
    const StateN dx = x - ref.state();
    return saturate(VectorN(gravity(coef_, ref.q) - K_ * dx), model_.torque_limit);
  }
  void reset() noexcept {}
  [[nodiscard]] const GainN& gain() const noexcept { return K_; }
  [[nodiscard]] const Model& model() const noexcept { return model_; }

 private:
  Model model_;
  LegCoefficientsOf<Scalar, N> coef_;  ///< of model_, computed once
  GainN K_;
};

}  // namespace exoleg::control
