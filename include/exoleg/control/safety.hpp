// exoleg: the safety supervisor, evaluated every tick before any torque goes out.
//
// It checks the measured state, the reference and the controller's command, and on the first
// violation *latches* a fault (moteus's pattern: `status_.mode = kFault; status_.fault =
// code`): from that tick on the output is the safe torque (zero, or a documented damping
// torque -D qd, saturated) until `reset()` is called explicitly. The first fault is kept;
// later ones do not overwrite it. Reference clipping (control/reference.hpp) is a soft limit,
// reported separately, never a fault.
//
// Fixed size, allocation-free, noexcept, free of double arithmetic.
#pragma once

#include <cstdint>

#include "exoleg/control/types.hpp"
#include "exoleg/model/clinical.hpp"

namespace exoleg::control {

/// Latched fault codes. Stable numeric values: the CSV of `exoleg control` and the firmware
/// report them as numbers. Listed in the order they are checked within one tick.
enum class Fault : std::uint8_t {
  none = 0,
  sensor_not_finite = 1,     ///< a measured angle or speed is NaN or infinite
  reference_not_finite = 2,  ///< the reference (e.g. the mirrored master) is NaN or infinite
  knee_out_of_range = 3,     ///< theta1 outside the range of motion plus margin
  ankle_out_of_range = 4,    ///< theta2 outside the range of motion plus margin
  knee_overspeed = 5,        ///< |omega1| above its limit
  ankle_overspeed = 6,       ///< |omega2| above its limit
  command_not_finite = 7,    ///< the controller asked for a NaN or infinite torque
  knee_tracking = 8,         ///< |theta1 error| above threshold for longer than the time
  ankle_tracking = 9,        ///< |theta2 error| above threshold for longer than the time
  knee_saturation = 10,      ///< knee torque in saturation for longer than the time
  ankle_saturation = 11,     ///< ankle torque in saturation for longer than the time
};

/// Name of a fault code (static string; "unknown" for a value outside the enum).
inline const char* fault_name(Fault f) noexcept {
  switch (f) {
    case Fault::none:
      return "none";
    case Fault::sensor_not_finite:
      return "sensor_not_finite";
    case Fault::reference_not_finite:
      return "reference_not_finite";
    case Fault::knee_out_of_range:
      return "knee_out_of_range";
    case Fault::ankle_out_of_range:
      return "ankle_out_of_range";
    case Fault::knee_overspeed:
      return "knee_overspeed";
    case Fault::ankle_overspeed:
      return "ankle_overspeed";
    case Fault::command_not_finite:
      return "command_not_finite";
    case Fault::knee_tracking:
      return "knee_tracking";
    case Fault::ankle_tracking:
      return "ankle_tracking";
    case Fault::knee_saturation:
      return "knee_saturation";
    case Fault::ankle_saturation:
      return "ankle_saturation";
  }
  return "unknown";
}

/// Thresholds of the supervisor. Defaults: AAOS range of motion in the seated posture with a
/// 5 deg margin; 360 deg/s knee and 600 deg/s ankle speed (well above therapy speeds, below
/// the ~700-1000 deg/s of fast voluntary kicks); 15 deg tracking error for 0.25 s; saturation
/// for 0.5 s; zero safe torque.
template <class Scalar>
struct SafetyLimits {
  JointLimits<Scalar> range = joint_limits(RangeOfMotion<Scalar>{});  ///< [rad]
  Scalar range_margin = deg_to_rad(Scalar(5));                        ///< [rad]
  Vector2<Scalar> max_velocity =
      Vector2<Scalar>(deg_to_rad(Scalar(360)), deg_to_rad(Scalar(600)));  ///< [rad/s]
  Vector2<Scalar> max_tracking_error =
      Vector2<Scalar>(deg_to_rad(Scalar(15)), deg_to_rad(Scalar(15)));  ///< [rad]
  Scalar tracking_time = Scalar(0.25);   ///< [s]; 0 = fault on the first tick over
  bool check_tracking = true;            ///< off for controllers that do not track
  Scalar saturation_time = Scalar(0.5);  ///< [s]
  bool check_saturation = true;
  /// Safe damping D [N m s/rad] per joint: after a fault the output is sat(-D qd) (0 = zero
  /// torque, the default; the leg then hangs passively).
  Vector2<Scalar> safe_damping = Vector2<Scalar>::Zero();
  Vector2<Scalar> torque_limit = Vector2<Scalar>(Scalar(15), Scalar(15));  ///< [N m]
};

/// What goes to the motors this tick.
template <class Scalar>
struct SafetyOutput {
  Vector2<Scalar> torque = Vector2<Scalar>::Zero();  ///< [N m]
  Fault fault = Fault::none;                         ///< the latched fault (none if running)
  bool faulted = false;
};

/// The supervisor. Invariant: once `fault() != Fault::none`, every output is the safe torque
/// until reset().
template <class Scalar>
class SafetySupervisor {
 public:
  explicit SafetySupervisor(const SafetyLimits<Scalar>& limits = SafetyLimits<Scalar>{}) noexcept
      : limits_(limits) {}

  /// One tick: checks and returns the torque to apply.
  /// \param[in] x measured state; ref the (limited) reference the controller tracked;
  /// \param[in] cmd the controller's saturated command; dt sample period [s]
  SafetyOutput<Scalar> evaluate(const State<Scalar>& x, const Reference<Scalar>& ref,
                                const Command<Scalar>& cmd, const Scalar& dt) noexcept {
    if (fault_ == Fault::none) latch(check(x, ref, cmd, dt));
    SafetyOutput<Scalar> out;
    out.fault = fault_;
    out.faulted = fault_ != Fault::none;
    out.torque = out.faulted ? safe_torque(x) : cmd.torque;
    return out;
  }

  /// The safe output at state x: sat(-D qd), or zero if qd is not finite.
  [[nodiscard]] Vector2<Scalar> safe_torque(const State<Scalar>& x) const noexcept {
    const Vector2<Scalar> qd = velocities(x);
    if (!all_finite(qd)) return Vector2<Scalar>::Zero();
    return saturate(Vector2<Scalar>(-limits_.safe_damping.cwiseProduct(qd)), limits_.torque_limit)
        .torque;
  }

  /// Latches f if nothing is latched yet (also for faults found outside evaluate()).
  void latch(Fault f) noexcept {
    if (fault_ == Fault::none) fault_ = f;
  }
  /// Clears the fault and the timers (an explicit operator action).
  void reset() noexcept {
    fault_ = Fault::none;
    tracking_timer_.setZero();
    saturation_timer_.setZero();
  }
  [[nodiscard]] Fault fault() const noexcept { return fault_; }
  [[nodiscard]] bool faulted() const noexcept { return fault_ != Fault::none; }
  [[nodiscard]] const SafetyLimits<Scalar>& limits() const noexcept { return limits_; }

 private:
  Fault check(const State<Scalar>& x, const Reference<Scalar>& ref, const Command<Scalar>& cmd,
              const Scalar& dt) noexcept {
    if (!all_finite(x)) return Fault::sensor_not_finite;
    if (!all_finite(ref.q) || !all_finite(ref.qd) || !all_finite(ref.qdd))
      return Fault::reference_not_finite;
    const Vector2<Scalar> q = angles(x);
    const Vector2<Scalar> qd = velocities(x);
    const Scalar m = limits_.range_margin;
    if (q(0) < limits_.range.lower(0) - m || q(0) > limits_.range.upper(0) + m)
      return Fault::knee_out_of_range;
    if (q(1) < limits_.range.lower(1) - m || q(1) > limits_.range.upper(1) + m)
      return Fault::ankle_out_of_range;
    if (qd(0) > limits_.max_velocity(0) || qd(0) < -limits_.max_velocity(0))
      return Fault::knee_overspeed;
    if (qd(1) > limits_.max_velocity(1) || qd(1) < -limits_.max_velocity(1))
      return Fault::ankle_overspeed;
    if (!all_finite(cmd.requested) || !all_finite(cmd.torque)) return Fault::command_not_finite;
    // Durations: a condition that has held for `time` (to a hundredth of a tick, so that the
    // float sum of dt does not delay the fault by a tick) latches.
    const Scalar slack = Scalar(0.01) * dt;
    Fault timed = Fault::none;
    for (int i = 0; i < 2; ++i) {
      const Scalar e = ref.q(i) - q(i);
      const bool over = e > limits_.max_tracking_error(i) || e < -limits_.max_tracking_error(i);
      tracking_timer_(i) = (limits_.check_tracking && over) ? tracking_timer_(i) + dt : Scalar(0);
      if (limits_.check_tracking && over && tracking_timer_(i) + slack >= limits_.tracking_time &&
          timed == Fault::none)
        timed = i == 0 ? Fault::knee_tracking : Fault::ankle_tracking;
    }
    if (timed != Fault::none) return timed;
    for (int i = 0; i < 2; ++i) {
      const bool sat = (cmd.saturated & (i == 0 ? kKneeSaturated : kAnkleSaturated)) != 0;
      saturation_timer_(i) =
          (limits_.check_saturation && sat) ? saturation_timer_(i) + dt : Scalar(0);
      if (limits_.check_saturation && sat &&
          saturation_timer_(i) + slack >= limits_.saturation_time && timed == Fault::none)
        timed = i == 0 ? Fault::knee_saturation : Fault::ankle_saturation;
    }
    return timed;
  }

  SafetyLimits<Scalar> limits_;
  Fault fault_ = Fault::none;
  Vector2<Scalar> tracking_timer_ = Vector2<Scalar>::Zero();    ///< [s]
  Vector2<Scalar> saturation_timer_ = Vector2<Scalar>::Zero();  ///< [s]
};

}  // namespace exoleg::control
