// exoleg firmware: the portable motor-controller loop core.
//
// A template over its hardware context (the moteus pattern, STYLE.md): the exact code that the
// board's loop-timer interrupt runs also compiles on the host, where tests instantiate it with
// a mock context. Only board files touch registers. The context provides
//   Vector2<Scalar> read_joint_angles() noexcept;          // encoders [theta1, theta2] [rad]
//   void command_torque(const Vector2<Scalar>&) noexcept;  // to the current loop [N m]
// the controller `Vector2<Scalar> compute(q, qd, const JointReference<Scalar>&)` (requested
// torque before saturation) and the therapy `JointReference<Scalar> at(tick, dt)`.
//
// Per tick (ISR_tick): read angles -> safety supervisor -> velocity estimate -> effort
// estimate (last tick's RK4 prediction against this reading) -> therapy reference ->
// controller -> saturate -> torque command -> RK4 prediction of the next tick. A fault latches
// (moteus: `status_.mode = kFault; status_.fault = code;`) and commands zero torque in the
// same tick and every tick after, until `reset`.
//
// All memory is inside the object (static in the firmware), nothing allocates, nothing throws.
#pragma once

#include "core/effort_estimator.hpp"
#include "core/loop_types.hpp"
#include "core/supervisor.hpp"
#include "core/velocity_estimator.hpp"

namespace exoleg::fw {

template <class Scalar>
struct LoopConfig {
  Scalar dt = Scalar(1e-3);              ///< tick period [s]: 1 kHz default, 0.1 ms (10 kHz) ok
  Scalar velocity_alpha = Scalar(1);     ///< velocity low-pass coefficient (1 = raw difference)
  Scalar effort_alpha = Scalar(0.0125);  ///< effort low-pass coefficient (~2 Hz at 1 kHz)
  SafetyLimits<Scalar> safety{};
};

template <class Context, class Controller, class Therapy, class Scalar, class Trig>
class MotorLoop {
 public:
  /// \param[in] model the patient's LegModel in the loop's scalar (cast from the double model
  ///            built at start-up); its torque limits saturate every command
  MotorLoop(Context& context, const LegModel<Scalar>& model, const Controller& controller,
            const Therapy& therapy, const LoopConfig<Scalar>& config) noexcept
      : ctx_(context),
        controller_(controller),
        therapy_(therapy),
        supervisor_(config.safety),
        velocity_(config.dt, config.velocity_alpha),
        effort_(DynamicsKernel<Scalar, Trig>::make(model), config.dt, config.effort_alpha),
        limit_(model.torque_limit),
        dt_(config.dt) {}

  /// One loop period; called from the loop-timer interrupt.
  void ISR_tick() noexcept {
    const Vector2<Scalar> q = ctx_.read_joint_angles();
    status_.q = q;
    status_.tick = tick_;
    if (status_.mode == Mode::fault) {
      command_zero();
      ++tick_;
      return;
    }
    const Fault fault = supervisor_.check(q, have_prev_, q_prev_, velocity_.velocity(), dt_);
    if (fault != Fault::none) {
      latch(fault);
      return;
    }
    if (!have_prev_) velocity_.reset(q);
    const Vector2<Scalar> qd = velocity_.update(q);
    status_.qd = qd;
    status_.effort = effort_.update(qd);

    const JointReference<Scalar> ref = therapy_.at(tick_, dt_);
    status_.reference = ref;
    const Vector2<Scalar> request = controller_.compute(q, qd, ref);
    Vector2<Scalar> torque;
    for (int i = 0; i < 2; ++i) {
      const Scalar t = request(i);
      if (!(t - t == Scalar(0))) {  // NaN or infinity: never reaches a motor
        latch(Fault::torque_not_finite);
        return;
      }
      torque(i) = t > limit_(i) ? limit_(i) : (t < -limit_(i) ? -limit_(i) : t);
    }
    ctx_.command_torque(torque);
    status_.torque = torque;
    status_.mode = Mode::running;

    effort_.predict(make_state(q, qd), torque);
    q_prev_ = q;
    have_prev_ = true;
    ++tick_;
  }

  /// Clears a latched fault and restarts from rest (an operator action, never automatic).
  void reset() noexcept {
    status_ = TickStatus<Scalar>{};
    tick_ = 0;
    have_prev_ = false;
    effort_.reset();
  }

  [[nodiscard]] const TickStatus<Scalar>& status() const noexcept { return status_; }
  [[nodiscard]] const Controller& controller() const noexcept { return controller_; }
  [[nodiscard]] const EffortEstimator<Scalar, Trig>& effort_estimator() const noexcept {
    return effort_;
  }

 private:
  void command_zero() noexcept {
    const Vector2<Scalar> zero = Vector2<Scalar>::Zero();
    ctx_.command_torque(zero);
    status_.torque = zero;
  }
  void latch(Fault fault) noexcept {
    command_zero();  // the motors first
    status_.mode = Mode::fault;
    status_.fault = fault;
    status_.fault_tick = tick_;
    ++tick_;
  }

  Context& ctx_;
  Controller controller_;
  Therapy therapy_;
  Supervisor<Scalar> supervisor_;
  VelocityEstimator<Scalar> velocity_;
  EffortEstimator<Scalar, Trig> effort_;
  Vector2<Scalar> limit_;
  Scalar dt_;
  std::uint32_t tick_ = 0;
  bool have_prev_ = false;
  Vector2<Scalar> q_prev_ = Vector2<Scalar>::Zero();
  TickStatus<Scalar> status_{};
};

}  // namespace exoleg::fw
