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
  std::string state;   // empty: all zeros (the paper's release from the horizontal)
  std::string torque;  // empty: all zeros
  double t_end = 0;
  double dt_out = 0;
  IntegratorChoice integrator;
  std::string output;
  bool stats = false;
};

/// The run of a leg of N joints: `leg` is the 2-link LegModeld or the 3-link LegChain.
template <int N, class Leg>
void run_leg(const SimulateArgs& a, const Leg& leg, const char* state_meaning,
             const char* torque_meaning, std::ostream& out) {
  SimulationProblem<double, N> p;
  if (!a.state.empty()) {
    p.initial_state = parse_fixed_vector<2 * N>(a.state, "--state", state_meaning);
  }
  if (!a.torque.empty()) {
    p.torque.constant = parse_fixed_vector<N>(a.torque, "--torque", torque_meaning);
  }
  p.t_end = a.t_end;
  p.dt_out = a.dt_out;
  const Simulation<double, N> sim = run_simulation(leg, p, a.integrator);
  write_output(a.output, trajectory_csv(sim.trajectory), out);
  if (a.stats) std::cerr << stats_json(sim.stats).dump() << "\n";
}

void run(const SimulateArgs& a, std::ostream& out) {
  if (a.model.three_links()) {
    run_leg<3>(a, a.model.chain3(), "theta1,omega1,theta2,omega2,theta3,omega3 with --links 3",
               "tau1,tau2,tau3 in N m with --links 3", out);
  } else {
    run_leg<2>(a, a.model.model(), "theta1,omega1,theta2,omega2", "tau1,tau2 in N m", out);
  }
}

}  // namespace

void add_simulate_command(CLI::App& app, Action& action) {
  const auto [sub, a] = add_command<SimulateArgs>(
      app, action, "simulate",
      "Simulate the full nonlinear model; CSV t,theta1,omega1,theta2,omega2,tau1,tau2,energy "
      "(with --links 3: t,theta1,omega1,theta2,omega2,theta3,omega3,tau1,tau2,tau3,energy; SI "
      "units, radians) on stdout or --output",
      run);
  IntegratorChoice& c = a->integrator;
  a->model.add_to(*sub);
  a->model.add_links_to(*sub);
  sub->add_option("--state", a->state,
                  "Initial theta1,omega1,theta2,omega2 [rad, rad/s, rad, rad/s] (default 0,0,0,0: "
                  "the paper's release from the horizontal; with --links 3: "
                  "theta1,omega1,theta2,omega2,theta3,omega3, default all 0)");
  sub->add_option("--torque", a->torque,
                  "Constant tau1,tau2 [N m] (default 0,0; with --links 3: tau1,tau2,tau3 hip, "
                  "knee and ankle, default 0,0,0)");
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
                  "Order of the taylor series, 4..30 (0: from the tolerance: 12, 16 or 20); taylor "
                  "takes the 2-link leg only")
      ->capture_default_str();
  sub->add_option("--output", a->output,
                  "Write the CSV to this file (atomically: a failed run leaves no file)");
  sub->add_flag("--stats", a->stats, "Print the integrator statistics as JSON on stderr");
}

}  // namespace exoleg::cli
