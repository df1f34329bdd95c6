// Harness: the simulation harness's contract (fuzz_simulation.cpp) for the 3-link leg
// (LegChain<double, 3>): states of 6 numbers, torques of 3, the same validation and RK4 run.
#include "simulation_check.hpp"

EXOLEG_FUZZ_TARGET(simulation3) {
  using namespace exoleg;
  fuzz::Input in(data, size);
  static const LegChain<double, 3> leg =
      try_make_leg_chain3(Subject<double>{1.75, 70.0}, ThreeLinkOptions<double>{}).value();
  return fuzz::check_simulation<3>(in, leg);
}
