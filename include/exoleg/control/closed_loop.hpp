// exoleg control: closed-loop simulation of a sampled controller on the nonlinear leg.
//
// The controller runs at a fixed sample period dt; its torque is held constant (zero-order
// hold, as on the motor board) while the plant integrates the leg over the period. The plant
// is a template parameter, so the integrator is swappable: Rk4Plant (sim/plant.hpp: fixed RK4
// sub-steps, allocation-free, the firmware's) or CvodePlant (sim/cvode.hpp, desktop), or any
// type with
//   State<Scalar> advance(const State<Scalar>& x, const Vector2<Scalar>& tau,
//                         const Scalar& t, const Scalar& dt) const
#pragma once

#include "exoleg/control/session.hpp"
#include "exoleg/sim/plant.hpp"

namespace exoleg::control {

using exoleg::Rk4Plant;  // its home is sim/plant.hpp; control::Rk4Plant keeps working

/// How a closed-loop run ended.
template <class Scalar>
struct ClosedLoopRun {
  State<Scalar> x = State<Scalar>::Zero();  ///< the last state [rad, rad/s]
  long ticks = 0;      ///< controller samples run (each: tick, observer, plant advance)
  bool finite = true;  ///< false: the plant returned a non-finite state (a failed plant
                       ///< step, e.g. CvodePlant); `x` is that state and the run stopped
};

/// Runs up to `ticks` controller samples from state x0 at t = 0: each tick the session
/// computes the torque from the measured state, the observer sees it, and the plant advances
/// the leg over dt with the torque held. Stops early when the plant's state is not finite.
/// Allocation-free and noexcept when the plant, reference and observer are.
/// \param[in,out] session the ControlSession (controller, limiter, supervisor)
/// \param[in] plant the real leg (Rk4Plant or another integrator)
/// \param[in] reference callable (t [s], x measured) -> Reference<Scalar> (raw, unlimited)
/// \param[in] observer callable (t, x, const TickResult&) called every tick before the plant
///            advances, with the state the controller measured
template <class Scalar, class Session, class Plant, class ReferenceFn, class Observer>
ClosedLoopRun<Scalar> run_closed_loop_checked(Session& session, const Plant& plant,
                                              const State<Scalar>& x0, ReferenceFn&& reference,
                                              const Scalar& dt, long ticks,
                                              Observer&& observer) noexcept {
  ClosedLoopRun<Scalar> run;
  run.x = x0;
  for (long k = 0; k < ticks; ++k) {
    const Scalar t = Scalar(k) * dt;
    const TickResult<Scalar> r = session.tick(run.x, reference(t, run.x), dt);
    observer(t, run.x, r);
    run.x = plant.advance(run.x, r.torque, t, dt);
    run.ticks = k + 1;
    if (!all_finite(run.x)) {
      run.finite = false;
      break;
    }
  }
  return run;
}

/// Runs `ticks` controller samples from state x0 at t = 0 and returns the final state (as
/// run_closed_loop_checked(), but it never stops early: a non-finite state reaches the
/// supervisor, which latches sensor_not_finite).
template <class Scalar, class Session, class Plant, class ReferenceFn, class Observer>
State<Scalar> run_closed_loop(Session& session, const Plant& plant, const State<Scalar>& x0,
                              ReferenceFn&& reference, const Scalar& dt, long ticks,
                              Observer&& observer) noexcept {
  State<Scalar> x = x0;
  for (long k = 0; k < ticks; ++k) {
    const Scalar t = Scalar(k) * dt;
    const TickResult<Scalar> r = session.tick(x, reference(t, x), dt);
    observer(t, x, r);
    x = plant.advance(x, r.torque, t, dt);
  }
  return x;
}

}  // namespace exoleg::control
