// exoleg control: the types every controller, reference and the supervisor share, and the
// torque saturation.
//
// Fixed size, allocation-free, noexcept and free of double arithmetic: the firmware runs this
// in float on the motor controller every tick.
#pragma once

#include <cstdint>

#include "exoleg/dynamics/dynamics.hpp"

namespace exoleg::control {

/// A joint-space reference at one instant, in model angles (docs/model.md).
template <class Scalar>
struct Reference {
  Vector2<Scalar> q = Vector2<Scalar>::Zero();    ///< angles [theta1, theta2] [rad]
  Vector2<Scalar> qd = Vector2<Scalar>::Zero();   ///< velocities [rad/s]
  Vector2<Scalar> qdd = Vector2<Scalar>::Zero();  ///< accelerations [rad/s^2]

  /// The reference as a state [theta1, omega1, theta2, omega2].
  [[nodiscard]] State<Scalar> state() const noexcept { return make_state(q, qd); }

  template <class Other>
  [[nodiscard]] Reference<Other> cast() const noexcept {
    return Reference<Other>{q.template cast<Other>(), qd.template cast<Other>(),
                            qdd.template cast<Other>()};
  }
};

/// A reference held still at q (zero velocity and acceleration): a set point.
template <class Scalar>
Reference<Scalar> set_point(const Vector2<Scalar>& q) noexcept {
  Reference<Scalar> r;
  r.q = q;
  return r;
}

/// Bits of Command::saturated.
enum SaturationBit : std::uint8_t {
  kKneeSaturated = 1U,   ///< the knee torque was clipped to its limit
  kAnkleSaturated = 2U,  ///< the ankle torque was clipped to its limit
};

/// What a controller asks the motors for, after saturation.
/// Invariant: |torque(i)| <= limit(i) for the limit it was saturated with; torque is finite
/// whenever `requested` is (a non-finite request gives zero torque and both saturation bits).
template <class Scalar>
struct Command {
  Vector2<Scalar> torque = Vector2<Scalar>::Zero();     ///< saturated [knee, ankle] [N m]
  Vector2<Scalar> requested = Vector2<Scalar>::Zero();  ///< before saturation [N m]
  std::uint8_t saturated = 0;                           ///< SaturationBit flags

  [[nodiscard]] bool is_saturated() const noexcept { return saturated != 0; }
};

/// Clips each joint torque to [-limit, limit] [N m]. A NaN request becomes 0 and is flagged
/// as saturated, so nothing non-finite ever reaches a motor.
template <class Scalar>
Command<Scalar> saturate(const Vector2<Scalar>& requested, const Vector2<Scalar>& limit) noexcept {
  Command<Scalar> c;
  c.requested = requested;
  for (int i = 0; i < 2; ++i) {
    const Scalar t = requested(i);
    const std::uint8_t bit = i == 0 ? kKneeSaturated : kAnkleSaturated;
    if (!is_finite(t)) {  // NaN or infinite: no torque (the supervisor faults on it)
      c.torque(i) = Scalar(0);
      c.saturated = static_cast<std::uint8_t>(c.saturated | bit);
    } else if (t > limit(i)) {
      c.torque(i) = limit(i);
      c.saturated = static_cast<std::uint8_t>(c.saturated | bit);
    } else if (t < -limit(i)) {
      c.torque(i) = -limit(i);
      c.saturated = static_cast<std::uint8_t>(c.saturated | bit);
    } else {
      c.torque(i) = t;
    }
  }
  return c;
}

/// Diagonal joint-space gains, one value per joint.
template <class Scalar>
struct JointGains {
  Vector2<Scalar> kp;  ///< stiffness [N m/rad] (PD) or [1/s^2] (computed torque)
  Vector2<Scalar> kd;  ///< damping [N m s/rad] (PD) or [1/s] (computed torque)
};

}  // namespace exoleg::control
