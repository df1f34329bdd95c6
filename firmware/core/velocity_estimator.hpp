// exoleg firmware: joint velocity from successive angle readings.
#pragma once

#include "exoleg/dynamics/dynamics.hpp"

namespace exoleg::fw {

/// Backward difference (q_k - q_{k-1}) / dt [rad/s], optionally smoothed by a first-order
/// low-pass v <- v + alpha (d - v) (alpha = 1: raw difference). The raw difference estimates
/// the velocity half a tick ago; the effort estimator relies on that (see effort_estimator.hpp).
template <class Scalar>
class VelocityEstimator {
 public:
  /// \param[in] dt tick period [s]; alpha in (0, 1]
  VelocityEstimator(const Scalar& dt, const Scalar& alpha) noexcept
      : inv_dt_(Scalar(1) / dt), alpha_(alpha) {}

  /// Starts from rest at q [rad].
  void reset(const Vector2<Scalar>& q) noexcept {
    q_prev_ = q;
    v_.setZero();
  }
  /// The velocity estimate after reading q [rad]; returns [rad/s].
  const Vector2<Scalar>& update(const Vector2<Scalar>& q) noexcept {
    const Vector2<Scalar> d = (q - q_prev_) * inv_dt_;
    v_ += alpha_ * (d - v_);
    q_prev_ = q;
    return v_;
  }
  [[nodiscard]] const Vector2<Scalar>& velocity() const noexcept { return v_; }

 private:
  Scalar inv_dt_;
  Scalar alpha_;
  Vector2<Scalar> q_prev_ = Vector2<Scalar>::Zero();
  Vector2<Scalar> v_ = Vector2<Scalar>::Zero();
};

}  // namespace exoleg::fw
