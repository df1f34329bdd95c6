// exoleg simulate: one trajectory of the full nonlinear model as CSV.
#include <cmath>
#include <iostream>
#include <memory>
#include <ostream>

#include "sim_output.hpp"

namespace exoleg::cli {
namespace {

struct SimulateArgs {
  ModelArgs model;
  std::string state = "0,0,0,0";
  std::string torque = "0,0";
  std::string t_end = "10";
  std::string dt_out = "0.001";
#ifdef EXOLEG_CLI_WITH_CVODE
  std::string integrator = "cvode-bdf";
#else
  std::string integrator = "rk4";
#endif
  std::string rk4_step = "0.001";
  std::string rtol = "1e-8";
  std::string atol = "1e-10";
  std::string max_steps = "1000000";
  std::string initial_step = "0";
  std::string output;
  bool stats = false;
};

long parse_count(const std::string& text, const std::string& option) {
  const double v = parse_number(text, option);
  if (v != std::floor(v) || v < 1 || v > 1e9) {
    throw UsageError(option + ": '" + text + "' is not a whole number in [1, 1e9]");
  }
  return static_cast<long>(v);
}

void run(const SimulateArgs& a, std::ostream& out) {
  const LegModeld m = a.model.model();
  SimulationProblem<double> p;
  p.initial_state = parse_vector4(a.state, "--state", "theta1,omega1,theta2,omega2");
  p.torque.constant = parse_vector2(a.torque, "--torque", "tau1,tau2 in N m");
  p.t_end = parse_number(a.t_end, "--t-end");
  p.dt_out = parse_number(a.dt_out, "--dt-out");
  IntegratorChoice c;
  c.name = a.integrator;
  c.rk4_step = parse_number(a.rk4_step, "--rk4-step");
  c.rtol = parse_number(a.rtol, "--rtol");
  c.atol = parse_number(a.atol, "--atol");
  c.max_steps = parse_count(a.max_steps, "--max-steps");
  c.initial_step = parse_number(a.initial_step, "--initial-step");

  const Simulation<double> sim = run_simulation(m, p, c);

  std::ostringstream csv;
  csv << kTrajectoryHeader << "\n";
  write_trajectory_csv(csv, sim.trajectory);
  if (a.output.empty()) {
    out << csv.str();
  } else {
    write_file_atomically(a.output, csv.str());
  }
  if (a.stats) std::cerr << stats_json(sim.stats).dump() << "\n";
}

}  // namespace

void add_simulate_command(CLI::App& app, Action& action) {
  auto* sub = app.add_subcommand(
      "simulate",
      "Simulate the full nonlinear model; CSV t,theta1,omega1,theta2,omega2,tau1,tau2,energy "
      "(SI units, radians) on stdout or --output");
  auto a = std::make_shared<SimulateArgs>();
  a->model.add_to(*sub);
  sub->add_option("--state", a->state,
                  "Initial theta1,omega1,theta2,omega2 [rad, rad/s, rad, rad/s] (default 0,0,0,0: "
                  "the paper's release from the horizontal)");
  sub->add_option("--torque", a->torque, "Constant tau1,tau2 [N m] (default 0,0)");
  sub->add_option("--t-end", a->t_end, "End time [s] (default 10)");
  sub->add_option("--dt-out", a->dt_out, "Output step [s] (default 0.001)");
  sub->add_option("--integrator", a->integrator,
                  "cvode-bdf (default when built with SUNDIALS), cvode-adams or rk4");
  sub->add_option("--rk4-step", a->rk4_step, "Largest RK4 step [s] (default 0.001)");
  sub->add_option("--rtol", a->rtol, "CVODE relative tolerance (default 1e-8)");
  sub->add_option("--atol", a->atol, "CVODE absolute tolerance (default 1e-10)");
  sub->add_option("--max-steps", a->max_steps,
                  "CVODE budget of internal steps for the whole run (default 1000000)");
  sub->add_option("--initial-step", a->initial_step,
                  "CVODE first step [s] (default 0: CVODE estimates it)");
  sub->add_option("--output", a->output,
                  "Write the CSV to this file (atomically: a failed run leaves no file)");
  sub->add_flag("--stats", a->stats, "Print the integrator statistics as JSON on stderr");
  sub->callback([&action, a] { action = [a](std::ostream& out) { run(*a, out); }; });
}

}  // namespace exoleg::cli
