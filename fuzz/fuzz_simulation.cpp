// Harness: simulation problem validation (exoleg/sim/simulate.hpp: validate(problem),
// validate(Rk4Options, problem), simulate()) with arbitrary doubles, for the 2-link leg
// (the 3-link leg's: fuzz_simulation3.cpp, the same check, simulation_check.hpp). Contract: rejected -> an
// Error whose field the CLI maps to an option (--state, --torque, --t-end, --dt-out,
// --rk4-step), status invalid_input and no output; accepted (and cheap enough to run here:
// at most 1000 RK4 steps) -> either complete, with every state and energy finite at exactly
// the output times (the given ones, or 0, dt_out, ..., t_end), or stopped by the integrator with a
// named flag and only finite outputs before it.
#include "simulation_check.hpp"

EXOLEG_FUZZ_TARGET(simulation) {
  using namespace exoleg;
  fuzz::Input in(data, size);
  static const LegModeld leg = make_leg_model(Subject<double>{1.75, 70.0});
  return fuzz::check_simulation<2>(in, leg);
}
