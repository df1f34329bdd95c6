// exoleg control: closed-loop simulation of a sampled controller on the nonlinear leg.
//
// The controller runs at a fixed sample period dt; its torque is held constant (zero-order
// hold, as on the motor board) while the plant integrates the leg over the period. The plant
// is a template parameter, so the integrator is swappable: Rk4Plant (fixed RK4 sub-steps,
// this file) or any type with
//   State<Scalar> advance(const State<Scalar>& x, const Vector2<Scalar>& tau,
//                         const Scalar& t, const Scalar& dt)
// (e.g. an adaptive CVODE plant on the desktop).
#pragma once

#include "exoleg/control/session.hpp"
#include "exoleg/sim/rk4.hpp"

namespace exoleg::control {

/// The real leg integrated by fixed-step RK4 (Hairer, Norsett, Wanner, sec. II.1) with
/// `substeps` steps per controller period and the torque held (zero-order hold).
template <class Scalar>
struct Rk4Plant {
  LegModel<Scalar> model;  ///< the *real* leg (may differ from the controller's model)
  int substeps = 10;       ///< RK4 steps per controller sample (>= 1)

  State<Scalar> advance(const State<Scalar>& x, const Vector2<Scalar>& tau, const Scalar& t,
                        const Scalar& dt) const noexcept {
    const LegModel<Scalar>& m = model;
    const int n = substeps < 1 ? 1 : substeps;
    auto f = [&m](const Scalar&, const State<Scalar>& s, const Vector2<Scalar>& u) noexcept {
      return state_derivative(m, s, u);
    };
    return rk4_integrate(f, t, x, tau, Scalar(dt / Scalar(n)), n);
  }
};

/// Runs `ticks` controller samples from state x0 at t = 0 and returns the final state.
/// \param[in,out] session the ControlSession (controller, limiter, supervisor)
/// \param[in] plant the real leg (Rk4Plant or another integrator)
/// \param[in] reference callable (t [s], x measured) -> Reference<Scalar> (raw, unlimited)
/// \param[in] observer callable (t, x, const TickResult&) called every tick before the plant
///            advances, with the state the controller measured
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
