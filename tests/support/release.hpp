// The paper's release experiment as a simulation problem, and the distance between two runs on
// the same output grid: what the integrator tests (tests/sim) compare with each other.
#pragma once

#include <catch2/catch.hpp>

#include <algorithm>
#include <cstddef>

#include "exoleg/sim/simulate.hpp"

namespace exoleg::test {

/// From the horizontal at rest, no torque (paper section 3.2), to t_end [s] with outputs every
/// dt_out [s].
inline SimulationProblem<double> release(double t_end, double dt_out) {
  SimulationProblem<double> p;
  p.t_end = t_end;
  p.dt_out = dt_out;
  return p;
}

/// The largest |a - b| of the states [rad, rad/s] over two trajectories of the same times.
inline double max_error(const Trajectory<double>& a, const Trajectory<double>& b) {
  REQUIRE(a.size() == b.size());
  double worst = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    REQUIRE(a.time[i] == b.time[i]);
    worst = std::max(worst, (a.state[i] - b.state[i]).cwiseAbs().maxCoeff());
  }
  return worst;
}

}  // namespace exoleg::test
