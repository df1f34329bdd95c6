// The check of the simulation harnesses (fuzz_simulation.cpp: the 2-link leg,
// fuzz_simulation3.cpp: the 3-link one): see fuzz_simulation.cpp for the contract.
#pragma once

#include <cmath>
#include <string>

#include "common/cli.hpp"
#include "exoleg/exoleg.hpp"
#include "exoleg/sim/simulate.hpp"
#include "harness.hpp"

namespace exoleg::fuzz {

/// Draws a problem of N joints from `in` and checks the contract on the leg `leg` (a
/// LegModeld or a LegChain<double, N>).
template <int N, class Leg>
int check_simulation(Input& in, const Leg& leg) {
  SimulationProblem<double, N> p;
  // Each number near a plausible range or any double (Input::value).
  for (int i = 0; i < 2 * N; ++i) p.initial_state(i) = in.value(-10, 10);  // [rad, rad/s]
  for (int i = 0; i < N; ++i) p.torque.constant(i) = in.value(-50, 50);    // [N m]
  p.t_end = in.value(0, 20);                                                  // [s]
  p.dt_out = in.value(0, 1);                                                  // [s]
  Rk4Options<double> o;
  o.step = in.value(0, 0.1);  // [s]
  const std::uint8_t times = in.byte();
  for (std::uint8_t k = 0; k < times % 8; ++k) p.output_times.push_back(in.value(0, 20));

  Error e = validate(p);
  if (!e) e = validate(o, p);
  if (e) {
    EXOLEG_FUZZ_CHECK(e.field != nullptr, "no field");
    const std::string field = e.field;
    EXOLEG_FUZZ_CHECK(field == "output_times" || cli::option_of_field(field).rfind("--", 0) == 0,
                      field);
    EXOLEG_FUZZ_CHECK(
        cli::describe(e).find(field == "output_times" ? field : cli::option_of_field(field)) == 0,
        field);
  }
  // The cost of a run: RK4 steps and outputs. Run only the cheap ones (and every rejected one:
  // a rejected problem costs nothing).
  const double steps = e ? 0 : p.t_end / o.step;
  const double outputs = e ? 0 : (p.output_times.empty() ? p.t_end / p.dt_out : 0);
  if (steps > 1000 || outputs > 1000) return 0;

  const Simulation<double, N> sim = simulate(leg, p, o);
  if (e) {
    EXOLEG_FUZZ_CHECK(sim.status == SimulationStatus::invalid_input, to_string(e));
    EXOLEG_FUZZ_CHECK(sim.trajectory.size() == 0, to_string(e));
    return 0;
  }
  EXOLEG_FUZZ_CHECK(sim.status != SimulationStatus::invalid_input, to_string(sim.input_error));
  const Trajectory<double, N>& tr = sim.trajectory;
  for (std::size_t i = 0; i < tr.size(); ++i) {
    EXOLEG_FUZZ_CHECK(std::isfinite(tr.time[i]) && tr.state[i].allFinite() &&
                          tr.torque[i].allFinite() && std::isfinite(tr.energy[i]),
                      "output " + std::to_string(i));
    EXOLEG_FUZZ_CHECK(i == 0 || tr.time[i] > tr.time[i - 1], "time " + std::to_string(i));
  }
  if (sim.ok()) {
    // Every output time: the given ones, or 0, dt, ..., t_end.
    if (p.output_times.empty()) {
      EXOLEG_FUZZ_CHECK(tr.size() >= 2 && tr.time.front() == 0 && tr.time.back() == p.t_end,
                        "grid of " + std::to_string(tr.size()));
    } else {
      EXOLEG_FUZZ_CHECK(tr.time == p.output_times, "output times");
    }
  } else {
    EXOLEG_FUZZ_CHECK(!sim.failure.flag_name.empty(), "unnamed failure");
  }
  return 0;
}
}  // namespace exoleg::fuzz
