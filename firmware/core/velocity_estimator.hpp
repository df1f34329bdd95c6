// exoleg firmware: joint velocity from successive angle readings.
#pragma once

#include "exoleg/dynamics/dynamics.hpp"

namespace exoleg::fw {

/// Backward difference (q_k - q_{k-1}) / dt [rad/s], optionally smoothed by a first-order
/// low-pass v <- v + alpha (d - v) (alpha = 1: raw difference). The raw difference estimates
/// the velocity half a tick ago; the effort estimator relies on that (see effort_estimator.hpp).
template <class Scalar, int N = 2>
class VelocityEstimator {
 public:
  using VectorN = JointVector<Scalar, N>;

  /// \param[in] dt tick period [s]; alpha in (0, 1]
  VelocityEstimator(const Scalar& dt, const Scalar& alpha) noexcept
      : inv_dt_(Scalar(1) / dt), alpha_(alpha) {}

  /// Starts from rest at q [rad].
  void reset(const VectorN& q) noexcept {
    q_prev_ = q;
    v_.setZero();
  }
  /// The velocity estimate after reading q [rad]; returns [rad/s].
  const VectorN& update(const VectorN& q) noexcept {
    const VectorN d = (q - q_prev_) * inv_dt_;
    v_ += alpha_ * (d - v_);
    q_prev_ = q;
    return v_;
  }
  [[nodiscard]] const VectorN& velocity() const noexcept { return v_; }

 private:
  Scalar inv_dt_;
  Scalar alpha_;
  VectorN q_prev_ = VectorN::Zero();
  VectorN v_ = VectorN::Zero();
};

}  // namespace exoleg::fw
