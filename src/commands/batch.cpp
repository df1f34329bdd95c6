// exoleg batch: one simulation per subject of a CSV file, on every core (exoleg::simulate_batch,
// sim/batch.hpp), one summary row per subject.
#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "commands/batch_subjects.hpp"
#include "commands/integrator.hpp"
#include "common/cli.hpp"
#include "exoleg/sim/batch.hpp"
#include "exoleg/sim/integrator.hpp"
#include "io/atomic_file.hpp"
#include "io/bounded_read.hpp"

namespace exoleg::cli {
namespace {

/// The summary CSV's header for a leg of N joints: row,height,mass,t_reached, thetaI_min and
/// thetaI_max per joint, peak_speed, thetaI_end and omegaI_end per joint, energy_start,
/// energy_end, steps,rejected_steps,rhs_evals.
std::string summary_header(int n) {
  std::string h = "row,height,mass,t_reached";
  for (int i = 1; i <= n; ++i) {
    h += ",theta" + std::to_string(i) + "_min,theta" + std::to_string(i) + "_max";
  }
  h += ",peak_speed";
  for (int i = 1; i <= n; ++i) {
    h += ",theta" + std::to_string(i) + "_end,omega" + std::to_string(i) + "_end";
  }
  return h + ",energy_start,energy_end,steps,rejected_steps,rhs_evals";
}

struct BatchArgs {
  ModelArgs model;
  std::string subjects;
  std::string state;   // empty: all zeros
  std::string torque;  // empty: all zeros
  double t_end = 10;
  double dt_out = 0.01;
  unsigned threads = 0;
  IntegratorChoice integrator;
  std::string output;
};

template <int N>
std::vector<BatchSummary<double, N>> run_cases(const std::vector<BatchCase<double, N>>& cases,
                                               const IntegratorChoice& c, unsigned threads,
                                               const SimulationProblem<double, N>& probe) {
  const IntegratorKind kind = integrator_kind(c.name);
  // The settings are checked once, against the shared end time, before any thread starts
  // (taylor, for 3 links, is refused here: its series are of the 2-link leg only).
  if (const Error e = c.validate(kind, probe)) reject_run_input(e);
  return visit_integrator(kind, c, [&cases, threads](const auto& options) {
    return simulate_batch(cases, options, threads);
  });
}

/// The shortest of %.15g, %.16g, %.17g that reads back as v (1.9, not 1.8999999999999999).
std::string num(double v) {
  char buf[32];
  for (int digits = 15; digits <= 17; ++digits) {
    std::snprintf(buf, sizeof buf, "%.*g", digits, v);
    if (std::strtod(buf, nullptr) == v) break;
  }
  return buf;
}

/// The batch of a leg of N joints: `model_options` are the 2-link ModelOptions or the 3-link
/// ThreeLinkOptions of the overrides; the meanings name --state's and --torque's entries.
template <int N>
void run_links(const BatchArgs& a, const typename BatchLeg<double, N>::Options& model_options,
               const char* state_meaning, const char* torque_meaning, std::ostream& out) {
  SimulationProblem<double, N> base;
  if (!a.state.empty()) {
    base.initial_state = parse_fixed_vector<2 * N>(a.state, "--state", state_meaning);
  }
  if (!a.torque.empty()) {
    base.torque.constant = parse_fixed_vector<N>(a.torque, "--torque", torque_meaning);
  }
  base.t_end = a.t_end;
  base.dt_out = a.dt_out;
  if (const Error e = validate(base)) throw UsageError(describe(e));
  if (a.threads > 1024) throw UsageError("--threads: at most 1024 (0: every core)");
  const std::vector<BatchCase<double, N>> cases = parse_subjects<N>(
      read_text_file(a.subjects, "--subjects"), a.subjects, base, model_options);
  const std::vector<BatchSummary<double, N>> r = run_cases(cases, a.integrator, a.threads, base);

  std::ostringstream csv;
  csv << summary_header(N) << '\n';
  std::size_t failed = 0;
  std::string first_failure;
  for (std::size_t i = 0; i < r.size(); ++i) {
    if (!r[i].ok() && failed++ == 0) {
      first_failure = "subject " + std::to_string(i + 1) + ": " + r[i].message;
    }
  }
  // As for `simulate`: a failed run writes nothing (no half-useful file), exit status 3.
  if (failed > 0) {
    throw RunFailure(std::to_string(failed) + " of " + std::to_string(r.size()) +
                     " simulations failed; first: " + first_failure);
  }
  for (std::size_t i = 0; i < r.size(); ++i) {
    const BatchSummary<double, N>& s = r[i];
    csv << i + 1 << ',' << num(cases[i].subject.height) << ',' << num(cases[i].subject.mass) << ','
        << num(s.stats.t_reached);
    for (int j = 0; j < N; ++j) csv << ',' << num(s.theta_min(j)) << ',' << num(s.theta_max(j));
    csv << ',' << num(s.peak_speed);
    for (int k = 0; k < 2 * N; ++k) csv << ',' << num(s.final_state(k));
    csv << ',' << num(s.initial_energy) << ',' << num(s.final_energy) << ',' << s.stats.steps
        << ',' << s.stats.error_test_failures << ',' << s.stats.rhs_evals << '\n';
  }
  write_output(a.output, csv.str(), out);
}

void run(const BatchArgs& a, std::ostream& out) {
  if (a.model.has_coefficients()) {
    throw UsageError("--coefficients: batch simulates a population (each row of --subjects its "
                     "own anthropometric leg), an identified file is one leg: use exoleg "
                     "simulate --coefficients FILE");
  }
  if (a.model.three_links()) {
    run_links<3>(a, a.model.options3(), "theta1,omega1,theta2,omega2,theta3,omega3 with --links 3",
                 "tau1,tau2,tau3 in N m with --links 3", out);
  } else {
    run_links<2>(a, a.model.options(), "theta1,omega1,theta2,omega2", "tau1,tau2 in N m", out);
  }
}

}  // namespace

void add_batch_command(CLI::App& app, Action& action) {
  const auto [sub, a] = add_command<BatchArgs>(
      app, action, "batch",
      "Simulate every subject of a CSV file on every core; one summary row per subject (CSV "
      "row,height,mass,t_reached,theta1_min,theta1_max,theta2_min,theta2_max,peak_speed,"
      "theta1_end,omega1_end,theta2_end,omega2_end,energy_start,energy_end,steps,"
      "rejected_steps,rhs_evals; extremes over the output grid; with --links 3 also "
      "theta3_min,theta3_max after theta2_max and theta3_end,omega3_end after omega2_end)",
      run);
  a->integrator.name = "dop853";
  IntegratorChoice& c = a->integrator;
  sub->add_option("--subjects", a->subjects,
                  "CSV file: a header with height,mass [m, kg] and optionally theta1,omega1,"
                  "theta2,omega2 [rad, rad/s], tau1,tau2 [N m] (with --links 3 also theta3,"
                  "omega3, tau3; defaults: --state, --torque); one subject a row; '#' lines "
                  "are comments")
      ->required();
  a->model.add_overrides_to(*sub);
  a->model.add_links_to(*sub);
  sub->add_option("--coefficients", a->model.coefficients_file,
                  "Not accepted here (exit 2): one identified leg is not a population; use "
                  "exoleg simulate --coefficients FILE");
  sub->add_option("--state", a->state,
                  "Initial theta1,omega1,theta2,omega2 of every subject (default 0,0,0,0; with "
                  "--links 3: theta1,omega1,theta2,omega2,theta3,omega3, default zeros)");
  sub->add_option("--torque", a->torque,
                  "Constant tau1,tau2 [N m] of every subject (default 0,0; with --links 3: "
                  "tau1,tau2,tau3)");
  sub->add_option("--t-end", a->t_end, "End time [s]")
      ->check(finite_number())
      ->capture_default_str();
  sub->add_option("--dt-out", a->dt_out, "Output step [s] of the grid the extremes are taken on")
      ->check(finite_number())
      ->capture_default_str();
  sub->add_option("--threads", a->threads, "Threads (0: every core); results do not depend on it")
      ->capture_default_str();
  sub->add_option("--integrator", c.name, std::string(kIntegratorNames) + " (default dop853)");
  sub->add_option("--rk4-step", c.rk4_step, "Largest RK4 step [s]")
      ->check(finite_number())
      ->capture_default_str();
  sub->add_option("--rtol", c.rtol, "Relative tolerance")
      ->check(finite_number())
      ->capture_default_str();
  sub->add_option("--atol", c.atol, "Absolute tolerance")
      ->check(finite_number())
      ->capture_default_str();
  sub->add_option("--max-steps", c.max_steps, "Step budget of each simulation")
      ->capture_default_str();
  sub->add_option("--taylor-order", c.taylor_order,
                  "Order of the taylor series, 4..30 (0: from the tolerance)")
      ->capture_default_str();
  sub->add_option("--output", a->output,
                  "Write the summary CSV to this file (atomically) instead of stdout");
}

}  // namespace exoleg::cli
