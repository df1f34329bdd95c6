// exoleg benchmarks: the shared model, sample states and the paper's release experiment.
//
// Every benchmark and every peer uses the same model: the paper's test-1 subject (1.90 m,
// 90 kg, paper section 3) with the paper's exoskeleton hardware, friction b = 0.3 N m s/rad
// and g = 9.8 m/s^2 (docs/model.md).
#pragma once

#include <benchmark/benchmark.h>

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "exoleg/exoleg.hpp"
#include "exoleg/sim/simulate.hpp"

namespace exoleg::bench {

/// The paper's test-1 model in double (built once, then cast for float benchmarks).
LegModel<double> paper_model();

/// The release experiment of paper section 3: from the horizontal at rest, zero torque, 10 s.
inline constexpr double kReleaseEnd = 10.0;  ///< [s]
inline State<double> release_state() { return State<double>::Zero(); }
/// The release as a simulation problem of `duration` [s], output at its end only.
inline SimulationProblem<double> release_problem(double duration) {
  SimulationProblem<double> p;
  p.initial_state = release_state();
  p.t_end = duration;
  p.output_times = {duration};
  return p;
}

/// A fixed set of (q, qd, tau) samples covering the working range, for timing and for the
/// cross-checks against the peers (angles in one turn, speeds up to 10 rad/s, torques up to
/// the 15 N m motor limit).
struct Sample {
  Vector2<double> q, qd, tau;
};
const std::vector<Sample>& samples();

/// The 3-link leg of the same subject (1.90 m, 90 kg) with the 3-link defaults
/// (model/chain.hpp: the knee motor on the thigh), and 64 random states and torques of it
/// (angles in one turn, speeds up to 10 rad/s, torques up to 15 N m, as samples()).
LegChain<double, 3> paper_leg3();
struct Sample3 {
  JointVector<double, 3> q, qd, tau;
};
const std::vector<Sample3>& samples3();

/// The index after i in a cycle of n samples (n > 0). Every timed loop steps through the
/// samples with it: `(i + 1) % n` on the loop-carried index is a 64-bit division (its latency
/// was ~20 ns per iteration on the Xeon that ran the 2026-12-17 benchmarks, more than a third
/// of one forward-dynamics call), which timed the harness rather than the code.
inline std::size_t next_sample(std::size_t i, std::size_t n) noexcept {
  return i + 1 == n ? 0 : i + 1;
}

/// The tight reference of the release at t = 10 s: exoleg RK4 with h = 1e-5 s (10^6 steps;
/// local error O(h^5), checked against Boost.Odeint's dopri5 at 1e-13 when the peers are built).
const State<double>& release_reference();

/// Error of a final state against the reference: max-norm over [rad, rad/s] components.
double release_error(const State<double>& x);

/// exoleg's RK4 release over `duration` [s] with step h [s].
State<double> rk4_release(const LegModel<double>& m, double duration, double h);

/// Run-time options of the benchmark executable (exoleg_bench --smoke ...).
struct Options {
  bool smoke = false;  ///< CI: shorter grids, fewer subjects
};
Options& options();

/// A failed cross-check: prints what differs and exits the run with status 4, so a peer that
/// disagrees with exoleg never produces a timing (and so never a meaningless ratio).
[[noreturn]] void check_failed(const std::string& what);

/// Relative agreement |a - b| <= tol * max(1, |a|, |b|), componentwise; reports the worst.
void check_close(const std::string& what, const double* a, const double* b, int n, double tol);

/// Registers a peer's check, run once before any timing (in registration order).
using CheckFn = void (*)();
int register_check(const char* name, CheckFn fn);
void run_checks();

/// Registers a loop of `n` calls of one operation for an instruction-count profile
/// (`exoleg_bench --profile NAME N` under valgrind --tool=callgrind, see scripts/bench).
using ProfileFn = void (*)(long n);
int register_profile(const char* name, ProfileFn fn);
/// Runs the named profile loop; false when no such name.
bool run_profile(const std::string& name, long n);

/// Times `run(model)`, a release run of `duration` [s] on the paper's model that returns a
/// Simulation<double>, then sets the counters of one more run: its steps, its right-hand-side
/// evaluations and, for the whole release (duration == kReleaseEnd), its error against the
/// reference (release_error). A failed run skips the benchmark with `failed` and the failure's
/// flag. Returns that run, for more counters, or nothing when it failed.
template <class Run>
std::optional<Simulation<double>> time_release(benchmark::State& st, double duration,
                                               const std::string& failed, Run run) {
  const LegModel<double> m = paper_model();
  for (auto _ : st) {
    Simulation<double> s = run(m);
    benchmark::DoNotOptimize(s.trajectory.state.back());
  }
  Simulation<double> s = run(m);
  if (!s.ok()) {
    st.SkipWithError((failed + s.failure.flag_name).c_str());
    return std::nullopt;
  }
  st.counters["steps"] = static_cast<double>(s.stats.steps);
  st.counters["rhs_evals"] = static_cast<double>(s.stats.rhs_evals);
  if (duration == kReleaseEnd) st.counters["error"] = release_error(s.trajectory.state.back());
  return s;
}

/// `n` runs of `run(model)` on the paper's model, for the callgrind profiles.
template <class Run>
void profile_releases(long n, Run run) {
  const LegModel<double> m = paper_model();
  for (long k = 0; k < n; ++k) {
    Simulation<double> s = run(m);
    benchmark::DoNotOptimize(s.trajectory.state.back());
  }
}

}  // namespace exoleg::bench
