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
#pragma once

#include "exoleg/control/care.hpp"
#include "exoleg/control/types.hpp"
#include "exoleg/linear/linearize.hpp"

namespace exoleg::control {

/// LQR weights. Defaults by Bryson's rule (Bryson & Ho 1975, sec. 5.4): 1/(acceptable
/// deviation)^2 with 0.05 rad on the angles, 0.5 rad/s on the speeds, 15 N m knee and
/// 3 N m ankle torque.
template <class Scalar>
struct LqrWeights {
  Matrix4<Scalar> Q = Vector4<Scalar>(Scalar(400), Scalar(4), Scalar(400), Scalar(4)).asDiagonal();
  Matrix2<Scalar> R = Vector2<Scalar>(Scalar(1) / Scalar(225), Scalar(1) / Scalar(9)).asDiagonal();
};

/// An LQR design: the gain and everything it was computed from.
template <class Scalar>
struct LqrDesign {
  Matrix24<Scalar> K = Matrix24<Scalar>::Zero();  ///< [N m/rad, N m s/rad]
  Matrix4<Scalar> P = Matrix4<Scalar>::Zero();    ///< CARE solution
  Matrix4<Scalar> A = Matrix4<Scalar>::Zero();    ///< exact df/dx at (x0, u0)
  Matrix42<Scalar> B = Matrix42<Scalar>::Zero();  ///< exact df/du at (x0, u0)
  State<Scalar> x0 = State<Scalar>::Zero();       ///< operating point (at rest)
  Vector2<Scalar> u0 = Vector2<Scalar>::Zero();   ///< equilibrium torque G(q0) [N m]
};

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
  const Result<CareSolution<Scalar, 4>> s = solve_care<Scalar, 4, 2>(d.A, d.B, w.Q, w.R);
  if (!s.ok()) return s.error();
  d.P = s.value().P;
  d.K = w.R.partialPivLu().solve(d.B.transpose() * d.P);
  if (!all_finite(d.K)) return detail::computation_error("lqr", Errc::singular);
  return d;
}

/// LQR design at q0 [rad] for a model (computes its coefficients once).
template <class Scalar>
Result<LqrDesign<Scalar>> design_lqr(const LegModel<Scalar>& model, const Vector2<Scalar>& q0,
                                     const LqrWeights<Scalar>& w = LqrWeights<Scalar>{}) noexcept {
  return design_lqr(coefficients(model), q0, w);
}

/// The LQR tick (same interface as the controllers of controllers.hpp).
template <class Scalar>
class Lqr {
 public:
  /// \param[in] model believed model (gravity feedforward, torque limit)
  /// \param[in] K gain [2 x 4] from design_lqr (possibly computed in double and cast)
  Lqr(const LegModel<Scalar>& model, const Matrix24<Scalar>& K) noexcept
      : model_(model), coef_(coefficients(model)), K_(K) {}

  Command<Scalar> update(const State<Scalar>& x, const Reference<Scalar>& ref,
                         const Scalar& /*dt*/) noexcept {
    const State<Scalar> dx = x - ref.state();
    return saturate(Vector2<Scalar>(gravity(coef_, ref.q) - K_ * dx), model_.torque_limit);
  }
  void reset() noexcept {}
  [[nodiscard]] const Matrix24<Scalar>& gain() const noexcept { return K_; }
  [[nodiscard]] const LegModel<Scalar>& model() const noexcept { return model_; }

 private:
  LegModel<Scalar> model_;
  DynamicsCoefficients<Scalar> coef_;  ///< of model_, computed once
  Matrix24<Scalar> K_;
};

}  // namespace exoleg::control
