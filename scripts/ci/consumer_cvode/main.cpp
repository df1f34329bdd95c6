// Consumer of the installed exoleg::cvode: the paper's release with CVODE BDF and RK4 agree.
#include <cstdio>

#include "exoleg/exoleg.hpp"
#include "exoleg/sim/cvode.hpp"
#include "exoleg/sim/simulate.hpp"

int main() {
  using namespace exoleg;
  const LegModeld m = make_leg_model<double>(Subject<double>{1.90, 90.0});
  SimulationProblem<double> p;
  p.t_end = 2.0;
  p.dt_out = 1.0;
  CvodeOptions o;
  o.rtol = 1e-10;
  o.atol = 1e-12;
  const Simulation<double> a = simulate(m, p, o);
  const Simulation<double> b = simulate(m, p, Rk4Options<double>{1e-3});
  if (!a.ok() || !b.ok()) return 1;
  const double d = (a.trajectory.state.back() - b.trajectory.state.back()).norm();
  std::printf("exoleg::cvode consumer: %ld CVODE steps, |x_cvode - x_rk4| = %.2e\n", a.stats.steps,
              d);
  return d < 1e-6 ? 0 : 1;
}
