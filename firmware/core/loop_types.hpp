// exoleg firmware: the plain types the portable loop core shares with its boards and tests.
#pragma once

#include <cstdint>

#include "exoleg/dynamics.hpp"

namespace exoleg::fw {

/// Why the loop stopped driving the motors. Stable values: they are the SIL exit codes and the
/// code a board reports. Latched (moteus' `status_.fault = code`): only `MotorLoop::reset`
/// clears it.
enum class Fault : std::uint8_t {
  none = 0,
  angle_not_finite = 1,    ///< an encoder returned NaN or infinity
  angle_out_of_range = 2,  ///< a joint angle left the safety box
  encoder_stuck = 3,       ///< a reading did not change although the leg must have moved
  torque_not_finite = 4,   ///< the controller asked for a non-finite torque
  cpu_fault = 5,           ///< HardFault / MemManage / BusFault / UsageFault handler ran
};

enum class Mode : std::uint8_t { starting, running, fault };

/// A joint-space reference at one instant (model angles, MODEL.md).
template <class Scalar>
struct JointReference {
  Vector2<Scalar> q = Vector2<Scalar>::Zero();    ///< [theta1, theta2] [rad]
  Vector2<Scalar> qd = Vector2<Scalar>::Zero();   ///< [rad/s]
  Vector2<Scalar> qdd = Vector2<Scalar>::Zero();  ///< [rad/s^2]
};

/// Everything one tick computed, for telemetry and tests.
template <class Scalar>
struct TickStatus {
  Mode mode = Mode::starting;
  Fault fault = Fault::none;
  std::uint32_t tick = 0;                            ///< ticks since start/reset
  std::uint32_t fault_tick = 0;                      ///< tick at which `fault` latched
  Vector2<Scalar> q = Vector2<Scalar>::Zero();       ///< measured angles [rad]
  Vector2<Scalar> qd = Vector2<Scalar>::Zero();      ///< estimated velocities [rad/s]
  JointReference<Scalar> reference{};                ///< the therapy reference of this tick
  Vector2<Scalar> torque = Vector2<Scalar>::Zero();  ///< commanded, after saturation [N m]
  Vector2<Scalar> effort = Vector2<Scalar>::Zero();  ///< estimated patient torque [N m]
};

}  // namespace exoleg::fw
