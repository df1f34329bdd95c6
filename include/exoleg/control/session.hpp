// exoleg control: one tick of a therapy session — reference limiting, the controller, and the
// safety supervisor, in the order the firmware must run them:
//
//   1. limit the raw reference (range of motion, velocity; clipping is reported);
//   2. if no fault is latched, run the controller on the measured state (saturated command);
//   3. the supervisor checks sensors, reference and command and gives the torque to apply
//      (the command, or the safe torque from the tick a fault latches on).
//
// `Controller` is any type with `Command<Scalar> update(const State<Scalar>&,
// const Reference<Scalar>&, const Scalar&) noexcept` and `void reset() noexcept`
// (GravityCompensation, PdGravity, ComputedTorque, Lqr). Fixed size, allocation-free, noexcept.
#pragma once

#include <cstdint>

#include "exoleg/control/reference.hpp"
#include "exoleg/control/types.hpp"
#include "exoleg/control/safety.hpp"

namespace exoleg::control {

/// What one tick produced.
template <class Scalar>
struct TickResult {
  Vector2<Scalar> torque = Vector2<Scalar>::Zero();  ///< to the motors [N m]
  Reference<Scalar> ref;                             ///< the limited reference
  Command<Scalar> command;    ///< the controller's command (zero once faulted)
  std::uint8_t clipped = 0;   ///< ClipBit flags of the reference (soft limits)
  Fault fault = Fault::none;  ///< the latched fault
};

template <class Scalar, class Controller>
class ControlSession {
 public:
  ControlSession(const Controller& controller, const ReferenceLimits<Scalar>& reference_limits,
                 const SafetyLimits<Scalar>& safety_limits) noexcept
      : controller_(controller), limiter_(reference_limits), supervisor_(safety_limits) {}

  /// \param[in] x measured state [rad, rad/s, rad, rad/s]
  /// \param[in] raw_ref the therapy reference for this tick (model angles)
  /// \param[in] dt controller sample period [s]
  TickResult<Scalar> tick(const State<Scalar>& x, const Reference<Scalar>& raw_ref,
                          const Scalar& dt) noexcept {
    TickResult<Scalar> r;
    const LimitedReference<Scalar> lim = limiter_.limit(raw_ref, dt);
    r.ref = lim.ref;
    r.clipped = lim.clipped;
    if (!supervisor_.faulted()) r.command = controller_.update(x, lim.ref, dt);
    const SafetyOutput<Scalar> out = supervisor_.evaluate(x, lim.ref, r.command, dt);
    r.torque = out.torque;
    r.fault = out.fault;
    return r;
  }

  /// Explicit reset after a fault: clears the fault, the controller and the limiter.
  void reset() noexcept {
    supervisor_.reset();
    controller_.reset();
    limiter_.reset();
  }

  [[nodiscard]] Fault fault() const noexcept { return supervisor_.fault(); }
  [[nodiscard]] Controller& controller() noexcept { return controller_; }
  [[nodiscard]] SafetySupervisor<Scalar>& supervisor() noexcept { return supervisor_; }

 private:
  Controller controller_;
  ReferenceLimiter<Scalar> limiter_;
  SafetySupervisor<Scalar> supervisor_;
};

}  // namespace exoleg::control
