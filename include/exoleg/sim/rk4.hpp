// exoleg: classical fixed-step Runge-Kutta 4 (Hairer, Norsett, Wanner, "Solving Ordinary
// Differential Equations I", 2nd ed., sec. II.1, Table 1.2).
//
// The path that runs inside the motor-controller loop in float: fixed size, allocation-free,
// noexcept, and free of double literals (every constant is Scalar(...)).
#pragma once

namespace exoleg {

/// One RK4 step given its first stage k1 = f(t, x, u), already evaluated (a caller that gets
/// it cheaper than f, e.g. DynamicsKernel's anchored trigonometry). The three later stages are
/// g(t_s, x_s, u, d_s) with x_s = x + d_s and their increments d_s = c_s h k_{s-1} as computed
/// (c_s = 1/2, 1/2, 1): the stage's displacement from x without the cancellation of x_s - x,
/// for a g that needs it (the kernel rotates the step's trigonometry by the angles' d_s).
/// Otherwise the same arguments as rk4_step.
template <class Scalar, class StateT, class InputT, class G>
StateT rk4_step_from(G&& g, const Scalar& t, const StateT& x, const StateT& k1, const InputT& u,
                     const Scalar& h) noexcept(noexcept(g(t, x, u, x))) {
  // The weighted sum k1 + 2 k2 + 2 k3 + k4 is accumulated as the stages come, in that order
  // (the same operations as the one expression; fewer values live across the stages).
  const Scalar half = h * Scalar(0.5);
  const StateT d2 = half * k1;
  const StateT k2 = g(t + half, StateT(x + d2), u, d2);
  StateT sum = k1 + Scalar(2) * k2;
  const StateT d3 = half * k2;
  const StateT k3 = g(t + half, StateT(x + d3), u, d3);
  sum = sum + Scalar(2) * k3;
  const StateT d4 = h * k3;
  const StateT k4 = g(t + h, StateT(x + d4), u, d4);
  sum = sum + k4;
  return StateT(x + (h / Scalar(6)) * sum);
}

/// One RK4 step of xdot = f(t, x, u) with the input u held constant over the step (zero-order
/// hold, as a motor controller applies it).
/// \param[in] f  callable f(t, x, u) returning dx/dt (same type as x); must be noexcept in
///               a control loop
/// \param[in] t  time at the start of the step [s];  \param[in] h step [s]
/// \param[in] x  state at t;  \param[in] u input held over [t, t + h]
/// \return the state at t + h
template <class Scalar, class StateT, class InputT, class F>
StateT rk4_step(F&& f, const Scalar& t, const StateT& x, const InputT& u,
                const Scalar& h) noexcept(noexcept(f(t, x, u))) {
  auto stage = [&f](const Scalar& ts, const StateT& xs, const InputT& us,
                   const StateT& /*d*/) noexcept(noexcept(f(t, x, u))) {
    return StateT(f(ts, xs, us));
  };
  return rk4_step_from(stage, t, x, StateT(f(t, x, u)), u, h);
}

/// `steps` RK4 steps of size h from (t, x) with u held; returns the final state.
template <class Scalar, class StateT, class InputT, class F>
StateT rk4_integrate(F&& f, Scalar t, StateT x, const InputT& u, const Scalar& h,
                     int steps) noexcept(noexcept(f(t, x, u))) {
  for (int i = 0; i < steps; ++i) {
    x = rk4_step(f, t, x, u, h);
    t += h;
  }
  return x;
}

}  // namespace exoleg
