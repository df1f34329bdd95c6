// exoleg simulate: one trajectory of the full nonlinear model as CSV.
#include <iostream>
#include <memory>
#include <ostream>

#include "commands/integrator.hpp"
#include "common/cli.hpp"
#include "io/atomic_file.hpp"
#include "io/csv.hpp"
#include "io/json.hpp"

namespace exoleg::cli {
namespace {

/// What `simulate` does when no option says otherwise (the integrator's: IntegratorChoice).
constexpr const char* kDefaultTEnd = "10";      // [s]: the paper's figures
constexpr const char* kDefaultDtOut = "0.001";  // [s]

struct SimulateArgs {
  ModelArgs model;
  std::string state = "0,0,0,0";
  std::string torque = "0,0";
  double t_end = 0;
  double dt_out = 0;
  IntegratorChoice integrator;
  std::string output;
  bool stats = false;
};

void run(const SimulateArgs& a, std::ostream& out) {
  const LegModeld m = a.model.model();
  SimulationProblem<double> p;
  p.initial_state = parse_vector4(a.state, "--state", "theta1,omega1,theta2,omega2");
  p.torque.constant = parse_vector2(a.torque, "--torque", "tau1,tau2 in N m");
  p.t_end = a.t_end;
  p.dt_out = a.dt_out;
  const Simulation<double> sim = run_simulation(m, p, a.integrator);
  write_output(a.output, trajectory_csv(sim.trajectory), out);
  if (a.stats) std::cerr << stats_json(sim.stats).dump() << "\n";
}

}  // namespace

void add_simulate_command(CLI::App& app, Action& action) {
  const auto [sub, a] = add_command<SimulateArgs>(
      app, action, "simulate",
      "Simulate the full nonlinear model; CSV t,theta1,omega1,theta2,omega2,tau1,tau2,energy "
      "(SI units, radians) on stdout or --output",
      run);
  IntegratorChoice& c = a->integrator;
  a->model.add_to(*sub);
  sub->add_option("--state", a->state,
                  "Initial theta1,omega1,theta2,omega2 [rad, rad/s, rad, rad/s] (default 0,0,0,0: "
                  "the paper's release from the horizontal)");
  sub->add_option("--torque", a->torque, "Constant tau1,tau2 [N m] (default 0,0)");
  sub->add_option("--t-end", a->t_end, "End time [s]")
      ->check(finite_number())
      ->default_val(kDefaultTEnd);
  sub->add_option("--dt-out", a->dt_out, "Output step [s]")
      ->check(finite_number())
      ->default_val(kDefaultDtOut);
  sub->add_option("--integrator", c.name,
                  std::string(kIntegratorNames) + " (default " + kDefaultIntegrator + ")");
  sub->add_option("--rk4-step", c.rk4_step, "Largest RK4 step [s]")
      ->check(finite_number())
      ->capture_default_str();
  sub->add_option("--rtol", c.rtol,
                  "Relative tolerance (cvode-bdf, cvode-adams, dopri5, dop853, taylor)")
      ->check(finite_number())
      ->capture_default_str();
  sub->add_option("--atol", c.atol,
                  "Absolute tolerance (cvode-bdf, cvode-adams, dopri5, dop853, taylor)")
      ->check(finite_number())
      ->capture_default_str();
  sub->add_option("--max-steps", c.max_steps,
                  "Budget of internal steps for the whole run (CVODE, taylor; dopri5/dop853: "
                  "attempted steps)")
      ->capture_default_str();
  sub->add_option("--initial-step", c.initial_step,
                  "First step [s] of CVODE, dopri5, dop853 (0: the integrator estimates it)")
      ->check(finite_number())
      ->capture_default_str();
  sub->add_option("--min-step", c.min_step,
                  "dopri5/dop853: smallest step [s] the error control may ask for (0: only the "
                  "round-off limit); below it the run fails (exit 3)")
      ->check(finite_number())
      ->capture_default_str();
  sub->add_option("--taylor-order", c.taylor_order,
                  "Order of the taylor series, 4..30 (0: from the tolerance: 12, 16 or 20)")
      ->capture_default_str();
  sub->add_option("--output", a->output,
                  "Write the CSV to this file (atomically: a failed run leaves no file)");
  sub->add_flag("--stats", a->stats, "Print the integrator statistics as JSON on stderr");
}

}  // namespace exoleg::cli
