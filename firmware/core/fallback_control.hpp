// exoleg firmware: PD + gravity compensation and a sine therapy reference.
//
// PROVISIONAL: minimal stand-ins for the control layer's controllers and therapy references
// (include/exoleg/control, issue "control"); the loop uses them through `compute` and `at`.
//
//   tau = G(q) + Kp (q_ref - q) + Kd (qd_ref - qd)       (Spong et al., 2nd ed., sec. 8.4)
//
// with G the gravity torque of paper eq. 20 (cos(t1 + t2) by the angle-sum identity, so one
// sincos per angle).
#pragma once

#include <cstdint>

#include "core/loop_types.hpp"
#include "exoleg/dynamics_kernel.hpp"

namespace exoleg::fw {

template <class Scalar, class Trig>
class PdGravityController {
 public:
  PdGravityController() noexcept = default;
  /// \param[in] kp stiffness [N m/rad]; kd damping [N m s/rad] (per joint)
  PdGravityController(const DynamicsCoefficients<Scalar>& coef, const Vector2<Scalar>& kp,
                      const Vector2<Scalar>& kd) noexcept
      : g1_(coef.g1), g2_(coef.g2), kp_(kp), kd_(kd) {}

  /// Requested torque [knee, ankle] [N m] (before saturation) for measured q [rad], qd [rad/s].
  [[nodiscard]] Vector2<Scalar> compute(const Vector2<Scalar>& q, const Vector2<Scalar>& qd,
                                        const JointReference<Scalar>& ref) const noexcept {
    Scalar s1;
    Scalar c1;
    Scalar s2;
    Scalar c2;
    Trig::sincos(q(0), s1, c1);
    Trig::sincos(q(1), s2, c2);
    const Scalar g12 = g2_ * (c1 * c2 - s1 * s2);
    const Vector2<Scalar> gravity(g1_ * c1 + g12, g12);
    return gravity + kp_.cwiseProduct(ref.q - q) + kd_.cwiseProduct(ref.qd - qd);
  }

 private:
  Scalar g1_ = Scalar(0);
  Scalar g2_ = Scalar(0);
  Vector2<Scalar> kp_ = Vector2<Scalar>::Zero();
  Vector2<Scalar> kd_ = Vector2<Scalar>::Zero();
};

/// Knee flexion-extension: theta1 swings from `start` by `amplitude` and back,
///   theta1(t) = start + amplitude (1 - cos(w t)) / 2,   w = 2 pi frequency,
/// starting at rest; theta2 held at `ankle`. Angles [rad], frequency [Hz].
/// The phase comes from the tick count modulo the period in ticks, so it stays exact in float
/// however long the session (a float time in seconds would lose 0.2 ms per tick after an hour).
template <class Scalar, class Trig>
struct KneeSineTherapy {
  Scalar start;
  Scalar amplitude;
  Scalar frequency;
  Scalar ankle;

  /// The reference at tick `tick` of period dt [s].
  [[nodiscard]] JointReference<Scalar> at(std::uint32_t tick, const Scalar& dt) const noexcept {
    const Scalar w = Scalar(6.283185307179586) * frequency;
    const auto period = static_cast<std::uint32_t>(Scalar(1) / (frequency * dt) + Scalar(0.5));
    const Scalar t = static_cast<Scalar>(period > 0u ? tick % period : tick) * dt;
    Scalar s;
    Scalar c;
    Trig::sincos(w * t, s, c);
    const Scalar a = Scalar(0.5) * amplitude;
    JointReference<Scalar> r;
    r.q = Vector2<Scalar>(start + a * (Scalar(1) - c), ankle);
    r.qd = Vector2<Scalar>(a * w * s, Scalar(0));
    r.qdd = Vector2<Scalar>(a * w * w * c, Scalar(0));
    return r;
  }
};

}  // namespace exoleg::fw
