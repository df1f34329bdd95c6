// exoleg control: closed-loop simulation of a sampled controller on the nonlinear leg, with or
// without a simulated patient in it.
//
// The controller runs at a fixed sample period dt; its torque is held constant (zero-order
// hold, as on the motor board) while the plant integrates the leg over the period. The plant
// is a template parameter, so the integrator is swappable: Rk4Plant (sim/plant.hpp: fixed RK4
// sub-steps, allocation-free, the firmware's) or CvodePlant (sim/cvode.hpp, desktop), or any
// type with
//   State<Scalar> advance(const State<Scalar>& x, const Vector2<Scalar>& tau,
//                         const Scalar& t, const Scalar& dt) const
// The patient is a template parameter too: NoPatient (none: the loop is the exoskeleton's
// alone, at no cost) or any type with
//   Vector2<Scalar> torque(const Scalar& t, const Reference<Scalar>& intended,
//                          const State<Scalar>& x)
// (SimulatedPatient of control/patient.hpp): its torque [N m] adds to the motors' on the leg.
#pragma once

#include <type_traits>

#include "exoleg/control/session.hpp"
#include "exoleg/sim/plant.hpp"

namespace exoleg::control {

using exoleg::Rk4Plant;  // its home is sim/plant.hpp; control::Rk4Plant keeps working

/// How a closed-loop run ended.
template <class Scalar, int N = 2>
struct ClosedLoopRun {
  JointState<Scalar, N> x = JointState<Scalar, N>::Zero();  ///< the last state [rad, rad/s]
  long ticks = 0;      ///< controller samples run (each: tick, observer, plant advance)
  bool finite = true;  ///< false: the plant returned a non-finite state (a failed plant
                       ///< step, e.g. CvodePlant); `x` is that state and the run stopped
};

/// The patient of a loop without one: no torque, and the loop compiles it away.
struct NoPatient {};

/// Runs up to `ticks` controller samples from state x0 at t = 0. Each tick k (t = k dt):
///   1. the raw reference r = reference(t, x) for the measured state x;
///   2. the patient's torque tau_p = patient.torque(t, r, x) (none with NoPatient);
///   3. the session's tick (limiter, controller, supervisor) gives the motors' torque;
///   4. the observer sees the tick, before the plant moves;
///   5. the plant advances the leg over dt under tau + tau_p, both held (zero-order hold).
/// Stops early when the plant's state is not finite (ClosedLoopRun::finite = false).
/// Allocation-free and noexcept when the plant, reference, patient and observer are.
/// \param[in,out] session the ControlSession (controller, limiter, supervisor)
/// \param[in] plant the real leg (Rk4Plant or another integrator)
/// \param[in] x0 the state at t = 0 [rad, rad/s, rad, rad/s]
/// \param[in] reference callable (t [s], x measured) -> Reference<Scalar> (raw, unlimited)
/// \param[in] dt controller sample period [s] \param[in] ticks samples to run
/// \param[in] observer callable (t, x, const TickResult&) or, with a patient, also
///            (t, x, const TickResult&, patient torque [N m]); called with the state the
///            controller measured
/// \param[in,out] patient NoPatient, or the patient in the leg (its state, e.g. a delay line,
///            advances once per tick)
template <class Scalar, int S, class Session, class Plant, class ReferenceFn, class Observer,
          class Patient = NoPatient>
ClosedLoopRun<Scalar, S / 2> run_closed_loop(Session& session, const Plant& plant,
                                             const Eigen::Matrix<Scalar, S, 1>& x0,
                                             ReferenceFn&& reference, const Scalar& dt,
                                             long ticks, Observer&& observer,
                                             Patient&& patient = NoPatient{}) noexcept {
  constexpr int N = S / 2;  // joints: the state has 2N entries
  constexpr bool kHasPatient = !std::is_same_v<std::decay_t<Patient>, NoPatient>;
  ClosedLoopRun<Scalar, N> run;
  run.x = x0;
  for (long k = 0; k < ticks; ++k) {
    const Scalar t = Scalar(k) * dt;
    const Reference<Scalar, N> raw = reference(t, run.x);
    if constexpr (kHasPatient) {
      const JointVector<Scalar, N> tp = patient.torque(t, raw, run.x);
      const TickResult<Scalar, N> r = session.tick(run.x, raw, dt);
      if constexpr (std::is_invocable_v<Observer&, const Scalar&, const JointState<Scalar, N>&,
                                        const TickResult<Scalar, N>&,
                                        const JointVector<Scalar, N>&>) {
        observer(t, run.x, r, tp);
      } else {
        observer(t, run.x, r);
      }
      run.x = plant.advance(run.x, JointVector<Scalar, N>(r.torque + tp), t, dt);
    } else {
      const TickResult<Scalar, N> r = session.tick(run.x, raw, dt);
      observer(t, run.x, r);
      run.x = plant.advance(run.x, r.torque, t, dt);
    }
    run.ticks = k + 1;
    if (!all_finite(run.x)) {
      run.finite = false;
      break;
    }
  }
  return run;
}

}  // namespace exoleg::control
