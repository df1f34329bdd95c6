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
  // The hip's, of the 3-link leg (in its check order: the hip is joint 0 there).
  hip_out_of_range = 12,  ///< the hip angle outside the range of motion plus margin
  hip_overspeed = 13,     ///< |hip speed| above its limit
  hip_tracking = 14,      ///< |hip error| above threshold for longer than the time
  hip_saturation = 15,    ///< hip torque in saturation for longer than the time
};

/// The four per-joint checks, for joint_fault().
enum class JointCheck : std::uint8_t { range, speed, tracking, saturation };

/// The fault of a per-joint check on joint i of a leg of N joints: [knee, ankle] for 2,
/// [hip, knee, ankle] for 3.
template <int N>
constexpr Fault joint_fault(int joint, JointCheck check) noexcept {
  const int named = N == 3 ? joint : joint + 1;  // 0 hip, 1 knee, 2 ankle
  constexpr Fault table[3][4] = {
      {Fault::hip_out_of_range, Fault::hip_overspeed, Fault::hip_tracking, Fault::hip_saturation},
      {Fault::knee_out_of_range, Fault::knee_overspeed, Fault::knee_tracking,
       Fault::knee_saturation},
      {Fault::ankle_out_of_range, Fault::ankle_overspeed, Fault::ankle_tracking,
       Fault::ankle_saturation}};
  return table[named][static_cast<int>(check)];
}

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
    case Fault::hip_out_of_range:
      return "hip_out_of_range";
    case Fault::hip_overspeed:
      return "hip_overspeed";
    case Fault::hip_tracking:
      return "hip_tracking";
    case Fault::hip_saturation:
      return "hip_saturation";
  }
  return "unknown";
}

/// The default speed limits [rad/s]: 2-link 360 deg/s knee, 600 deg/s ankle; 3-link 360 deg/s
/// hip, 600 deg/s knee and ankle (above the peaks of the normal-gait reference at a 1 s
/// stride, docs/control.md, "Three links").
template <class Scalar, int N>
JointVector<Scalar, N> default_max_velocity() noexcept {
  if constexpr (N == 2) {
    return JointVector<Scalar, N>(deg_to_rad(Scalar(360)), deg_to_rad(Scalar(600)));
  } else {
    return JointVector<Scalar, N>(deg_to_rad(Scalar(360)), deg_to_rad(Scalar(600)),
                                  deg_to_rad(Scalar(600)));
  }
}

/// Thresholds of the supervisor. Defaults: AAOS range of motion in the seated posture with a
/// 5 deg margin; 360 deg/s knee and 600 deg/s ankle speed (well above therapy speeds, below
/// the ~700-1000 deg/s of fast voluntary kicks); 15 deg tracking error for 0.25 s; saturation
/// for 0.5 s; zero safe torque. For the 3-link leg (N = 3) the hip joins with its AAOS range
/// and 360 deg/s (default_joint_limits, default_max_velocity).
template <class Scalar, int N = 2>
struct SafetyLimits {
  JointLimits<Scalar, N> range = default_joint_limits<Scalar, N>();  ///< [rad]
  Scalar range_margin = deg_to_rad(Scalar(5));                        ///< [rad]
  JointVector<Scalar, N> max_velocity = default_max_velocity<Scalar, N>();  ///< [rad/s]
  JointVector<Scalar, N> max_tracking_error =
      JointVector<Scalar, N>::Constant(deg_to_rad(Scalar(15)));  ///< [rad]
  Scalar tracking_time = Scalar(0.25);   ///< [s]; 0 = fault on the first tick over
  bool check_tracking = true;            ///< off for controllers that do not track
  Scalar saturation_time = Scalar(0.5);  ///< [s]
  bool check_saturation = true;
  /// Safe damping D [N m s/rad] per joint: after a fault the output is sat(-D qd) (0 = zero
  /// torque, the default; the leg then hangs passively).
  JointVector<Scalar, N> safe_damping = JointVector<Scalar, N>::Zero();
  JointVector<Scalar, N> torque_limit = JointVector<Scalar, N>::Constant(Scalar(15));  ///< [N m]
};

/// What goes to the motors this tick.
template <class Scalar, int N = 2>
struct SafetyOutput {
  JointVector<Scalar, N> torque = JointVector<Scalar, N>::Zero();  ///< [N m]
  Fault fault = Fault::none;                         ///< the latched fault (none if running)
  bool faulted = false;
};

/// The supervisor. Invariant: once `fault() != Fault::none`, every output is the safe torque
/// until reset().
template <class Scalar, int N = 2>
class SafetySupervisor {
 public:
  using StateN = JointState<Scalar, N>;
  using VectorN = JointVector<Scalar, N>;

  explicit SafetySupervisor(
      const SafetyLimits<Scalar, N>& limits = SafetyLimits<Scalar, N>{}) noexcept
      : limits_(limits) {}

  /// One tick: checks and returns the torque to apply.
  /// \param[in] x measured state; ref the (limited) reference the controller tracked;
  /// \param[in] cmd the controller's saturated command; dt sample period [s]
  SafetyOutput<Scalar, N> evaluate(const StateN& x, const Reference<Scalar, N>& ref,
                                   const Command<Scalar, N>& cmd, const Scalar& dt) noexcept {
    if (fault_ == Fault::none) latch(check(x, ref, cmd, dt));
    SafetyOutput<Scalar, N> out;
    out.fault = fault_;
    out.faulted = fault_ != Fault::none;
    out.torque = out.faulted ? safe_torque(x) : cmd.torque;
    return out;
  }

  /// The safe output at state x: sat(-D qd), or zero if qd is not finite.
  [[nodiscard]] VectorN safe_torque(const StateN& x) const noexcept {
    const VectorN qd = velocities(x);
    if (!all_finite(qd)) return VectorN::Zero();
    return saturate(VectorN(-limits_.safe_damping.cwiseProduct(qd)), limits_.torque_limit).torque;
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
  [[nodiscard]] const SafetyLimits<Scalar, N>& limits() const noexcept { return limits_; }

 private:
  Fault check(const StateN& x, const Reference<Scalar, N>& ref, const Command<Scalar, N>& cmd,
              const Scalar& dt) noexcept {
    if (!all_finite(x)) return Fault::sensor_not_finite;
    if (!all_finite(ref.q) || !all_finite(ref.qd) || !all_finite(ref.qdd))
      return Fault::reference_not_finite;
    const VectorN q = angles(x);
    const VectorN qd = velocities(x);
    const Scalar m = limits_.range_margin;
    const int outside = first_joint<N>([&](auto i) {
      return q(i) < limits_.range.lower(i) - m || q(i) > limits_.range.upper(i) + m;
    });
    if (outside >= 0) return joint_fault<N>(outside, JointCheck::range);
    const int fast = first_joint<N>([&](auto i) {
      return qd(i) > limits_.max_velocity(i) || qd(i) < -limits_.max_velocity(i);
    });
    if (fast >= 0) return joint_fault<N>(fast, JointCheck::speed);
    if (!all_finite(cmd.requested) || !all_finite(cmd.torque)) return Fault::command_not_finite;
    // Durations: a condition that has held for `time` (to a hundredth of a tick, so that the
    // float sum of dt does not delay the fault by a tick) latches.
    const Scalar slack = Scalar(0.01) * dt;
    Fault timed = Fault::none;
    for_each_joint<N>([&](auto i) {
      const Scalar e = ref.q(i) - q(i);
      const bool over = e > limits_.max_tracking_error(i) || e < -limits_.max_tracking_error(i);
      tracking_timer_(i) = (limits_.check_tracking && over) ? tracking_timer_(i) + dt : Scalar(0);
      if (limits_.check_tracking && over && tracking_timer_(i) + slack >= limits_.tracking_time &&
          timed == Fault::none)
        timed = joint_fault<N>(i, JointCheck::tracking);
    });
    if (timed != Fault::none) return timed;
    for_each_joint<N>([&](auto i) {
      const bool sat = (cmd.saturated & saturation_bit(i)) != 0;
      saturation_timer_(i) =
          (limits_.check_saturation && sat) ? saturation_timer_(i) + dt : Scalar(0);
      if (limits_.check_saturation && sat &&
          saturation_timer_(i) + slack >= limits_.saturation_time && timed == Fault::none)
        timed = joint_fault<N>(i, JointCheck::saturation);
    });
    return timed;
  }

  SafetyLimits<Scalar, N> limits_;
  Fault fault_ = Fault::none;
  VectorN tracking_timer_ = VectorN::Zero();    ///< [s]
  VectorN saturation_timer_ = VectorN::Zero();  ///< [s]
};

}  // namespace exoleg::control
