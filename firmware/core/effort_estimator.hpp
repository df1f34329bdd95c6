// exoleg firmware: one-step RK4 prediction of the leg and the patient's own torque (effort).
//
// Each tick the model predicts where last tick's state goes under last tick's commanded
// torque (one RK4 step of the float LegModel). The patient's torque tau_p is what the model
// misses: M(q) qdd = tau_cmd + tau_p - c - G - B qd, so over one tick
//   tau_p ~= M(q_{k-1}) (qd_meas,k - qd_pred,k) / dt,
// low-pass filtered because the difference of two velocities over 1 ms amplifies the angle
// quantization (float: ulp(pi) / dt^2 ~ 0.2 N m per kg m^2 at 1 kHz; a 14-bit encoder is worse).
// The measured velocity is the raw backward difference, which lags by dt/2; the prediction
// starts from it, so both sides carry the same lag and it cancels to first order.
// For N joints: the 2-link DynamicsKernel or the 3-link ThreeLinkKernel (KernelOf), the same
// equations with M(q) a 3 x 3 matrix.
#pragma once

#include "exoleg/dynamics/kernel.hpp"
#include "exoleg/sim/kernel_rk4.hpp"

namespace exoleg::fw {

template <class Scalar, class Trig, int N = 2>
class EffortEstimator {
 public:
  using Kernel = KernelOf<Scalar, N, Trig>;
  using StateN = JointState<Scalar, N>;
  using VectorN = JointVector<Scalar, N>;

  /// \param[in] dt tick period [s]; alpha low-pass coefficient in (0, 1]
  EffortEstimator(const Kernel& dynamics, const Scalar& dt,
                  const Scalar& alpha) noexcept
      : dyn_(dynamics), dt_(dt), inv_dt_(Scalar(1) / dt), alpha_(alpha) {}

  void reset() noexcept {
    have_prediction_ = false;
    effort_.setZero();
  }

  /// Predicts the state one tick after x [rad, rad/s] under torque u [N m] (one RK4 step).
  /// The step's trigonometry of x also gives cos theta2 for M(q) in the next update().
  void predict(const StateN& x, const VectorN& u) noexcept {
    predict(x, Kernel::trig_of(angles(x)), u);
  }
  /// predict() given base = Kernel::trig_of(angles(x)), for a tick that has it already (the
  /// loop evaluates it once for the controller and the prediction). The same bits.
  void predict(const StateN& x, const typename Kernel::AngleTrig& base,
               const VectorN& u) noexcept {
    if constexpr (N == 2) {
      cos_theta2_from_ = base.c2;
    } else {
      // M(q) of the 3-link leg needs cos theta2, cos theta3, cos(theta2 + theta3) only.
      mass_trig_.c2 = base.c2;
      mass_trig_.c3 = base.c3;
      mass_trig_.c23 = base.c2 * base.c3 - base.s2 * base.s3;
    }
    x_pred_ = exoleg::rk4_step(dyn_, base, x, u, dt_);
    have_prediction_ = true;
  }

  /// Compares the measured velocity qd [rad/s] with the last prediction; returns the filtered
  /// effort per joint ([knee, ankle]; [hip, knee, ankle]) [N m].
  const VectorN& update(const VectorN& qd) noexcept {
    if (!have_prediction_) return effort_;
    if constexpr (N == 2) {
      const Vector2<Scalar> dv(qd(0) - x_pred_(1), qd(1) - x_pred_(3));
      const Matrix2<Scalar> M = mass_matrix_cos(dyn_.coef, cos_theta2_from_);
      const Vector2<Scalar> raw((M(0, 0) * dv(0) + M(0, 1) * dv(1)) * inv_dt_,
                                (M(1, 0) * dv(0) + M(1, 1) * dv(1)) * inv_dt_);
      effort_ += alpha_ * (raw - effort_);
    } else {
      const VectorN dv = qd - velocities(x_pred_);
      const VectorN raw =
          (detail::three_link_mass_matrix(dyn_.coef, mass_trig_) * dv) * inv_dt_;
      effort_ += alpha_ * (raw - effort_);
    }
    return effort_;
  }

  [[nodiscard]] const StateN& prediction() const noexcept { return x_pred_; }
  [[nodiscard]] bool has_prediction() const noexcept { return have_prediction_; }
  [[nodiscard]] const VectorN& effort() const noexcept { return effort_; }

 private:

  Kernel dyn_;
  Scalar dt_;
  Scalar inv_dt_;
  Scalar alpha_;
  bool have_prediction_ = false;
  Scalar cos_theta2_from_ = Scalar(1);  ///< cos theta2 of the state the prediction started from
  /// (N = 3) the cosines of that state's M (c2, c3, c23; the other fields unused)
  detail::ThreeLinkTrig<Scalar> mass_trig_{};
  StateN x_pred_ = StateN::Zero();
  VectorN effort_ = VectorN::Zero();
};

}  // namespace exoleg::fw
