// exoleg benchmarks: the adaptive Dormand-Prince integrators (sim/dormand_prince.hpp) and the
// Taylor series (sim/taylor.hpp) on the paper's 10 s release, rtol = atol = tol
// (work-precision), and the multi-core batch (sim/batch.hpp) over a population of subjects with
// DOP853 and with Taylor. Each work-precision run is one
// call of exoleg::simulate with a single output at the end time, as a user of the API pays it.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdint>
#include <string>
#include <thread>
#include <type_traits>
#include <vector>

#include "bench_common.hpp"
#include "bench_register.hpp"
#include "exoleg/sim/batch.hpp"
#include "exoleg/sim/dormand_prince.hpp"
#include "exoleg/sim/taylor.hpp"

namespace exoleg::bench {
namespace {

template <class Options>
Simulation<double> dp_release(const LegModel<double>& m, double tol, double duration) {
  Options o;
  o.rtol = tol;
  o.atol = tol;
  o.max_steps = 100000000;
  return simulate(m, release_problem(duration), o);
}

template <class Options>
void bm_dp_release(benchmark::State& st, double tol, double duration) {
  time_release(st, duration, "the adaptive run failed: ", [&](const LegModel<double>& m) {
    return dp_release<Options>(m, tol, duration);
  });
}

template <class Options>
void profile_dp(long n) {
  profile_releases(n, [](const LegModel<double>& m) {
    return dp_release<Options>(m, 1e-10, kReleaseEnd);
  });
}

// The batch: heights 1.50..2.00 m x masses 50..110 kg, each the 10 s release (outputs at 0
// and 10 s only) with DOP853 at rtol = atol = kBatchTol, which keeps every run within 1e-6
// of the same run at 1e-13 (check_dopri below proves it before any timing).
constexpr double kBatchTol = 3e-7;
// The same batch with the Taylor series (order 12 by default at this tolerance): every run
// within 1e-6 of the 1e-13 DOP853 run too (check_dopri).
constexpr double kTaylorBatchTol = 3e-6;

// The same batch with fixed-step RK4 in SIMD lanes (simulate_batch's RK4 path, a subject a
// lane): the step that keeps every run within 1e-6 of the 1e-13 DOP853 run (check_dopri).
constexpr double kRk4BatchStep = 1.0 / 128.0;

std::vector<BatchCase<double>> batch_cases() {
  const int n = options().smoke ? 4 : 16;
  std::vector<BatchCase<double>> out;
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      BatchCase<double> c;
      c.subject = {1.50 + 0.50 * i / (n - 1), 50.0 + 60.0 * j / (n - 1)};
      c.problem.initial_state = release_state();
      c.problem.t_end = kReleaseEnd;
      c.problem.dt_out = kReleaseEnd;
      out.push_back(c);
    }
  }
  return out;
}

template <class Options = Dop853Options<double>>
Options batch_options(double tol) {
  Options o;
  if constexpr (std::is_same_v<Options, Rk4Options<double>>) {
    o.step = tol;  // RK4's accuracy knob is its step [s]
  } else {
    o.rtol = tol;
    o.atol = tol;
  }
  return o;
}

void check_dopri() {
  const LegModel<double> m = paper_model();
  const Simulation<double> s5 = dp_release<Dopri5Options<double>>(m, 1e-11, kReleaseEnd);
  const Simulation<double> s8 = dp_release<Dop853Options<double>>(m, 1e-12, kReleaseEnd);
  if (!s5.ok() || !s8.ok()) check_failed("dopri5 or dop853 failed on the release");
  check_close("exoleg dopri5 (tol 1e-11) vs the RK4 h=1e-5 reference at t=10 s",
              release_reference().data(), s5.trajectory.state.back().data(), 4, 1e-8);
  check_close("exoleg dop853 (tol 1e-12) vs the RK4 h=1e-5 reference at t=10 s",
              release_reference().data(), s8.trajectory.state.back().data(), 4, 1e-9);
  // Every batch run within 1e-6 of the same subject at 1e-13 (max-norm of the final state).
  const std::vector<BatchCase<double>> cases = batch_cases();
  const auto fast = simulate_batch(cases, batch_options(kBatchTol));
  const auto tight = simulate_batch(cases, batch_options(1e-13));
  for (std::size_t i = 0; i < cases.size(); ++i) {
    if (!fast[i].ok() || !tight[i].ok()) check_failed("a batch run failed: " + fast[i].message);
    check_close("batch subject " + std::to_string(i) + " at tol 3e-7 vs 1e-13",
                tight[i].final_state.data(), fast[i].final_state.data(), 4, 1e-6);
  }
  const auto rk4 = simulate_batch(cases, batch_options<Rk4Options<double>>(kRk4BatchStep));
  for (std::size_t i = 0; i < cases.size(); ++i) {
    if (!rk4[i].ok()) check_failed("an RK4 lanes batch run failed: " + rk4[i].message);
    check_close(
        "RK4 lanes batch subject " + std::to_string(i) + " at h = 1/128 s vs DOP853 at 1e-13",
        tight[i].final_state.data(), rk4[i].final_state.data(), 4, 1e-6);
  }
  const auto taylor = simulate_batch(cases, batch_options<TaylorOptions<double>>(kTaylorBatchTol));
  for (std::size_t i = 0; i < cases.size(); ++i) {
    if (!taylor[i].ok()) check_failed("a Taylor batch run failed: " + taylor[i].message);
    check_close("Taylor batch subject " + std::to_string(i) + " at tol 3e-6 vs DOP853 at 1e-13",
                tight[i].final_state.data(), taylor[i].final_state.data(), 4, 1e-6);
  }
}

// Wall time of one sweep over the population; the CPU time is that of the whole process.
template <class Options>
void bm_batch(benchmark::State& st, unsigned threads, double tol) {
  const std::vector<BatchCase<double>> cases = batch_cases();
  const Options o = batch_options<Options>(tol);
  long evals = 0;
  for (auto _ : st) {
    const std::vector<BatchSummary<double>> r = simulate_batch(cases, o, threads);
    benchmark::DoNotOptimize(r.data());
    evals = r[0].stats.rhs_evals;
  }
  st.SetItemsProcessed(static_cast<std::int64_t>(st.iterations()) *
                       static_cast<std::int64_t>(cases.size()));
  st.counters["subjects"] = static_cast<double>(cases.size());
  st.counters["threads"] = threads;
  st.counters["simulated_s"] = static_cast<double>(cases.size()) * kReleaseEnd;
  st.counters["rhs_evals"] = static_cast<double>(evals);
}

// The same sweep on one thread, one case after the other through simulate() (what the batch
// did before it ran its cases two at a time, simulate_pair): the pairing's gain, side by side.
template <class Options>
void bm_batch_one_at_a_time(benchmark::State& st, double tol) {
  const std::vector<BatchCase<double>> cases = batch_cases();
  const Options o = batch_options<Options>(tol);
  for (auto _ : st) {
    double sum = 0.0;
    for (const BatchCase<double>& c : cases) {
      const Simulation<double> s =
          simulate(make_leg_model(c.subject, c.model_options), c.problem, o);
      sum += s.trajectory.state.back()(0);
    }
    benchmark::DoNotOptimize(sum);
  }
  st.SetItemsProcessed(static_cast<std::int64_t>(st.iterations()) *
                       static_cast<std::int64_t>(cases.size()));
  st.counters["subjects"] = static_cast<double>(cases.size());
  st.counters["threads"] = 1;
  st.counters["simulated_s"] = static_cast<double>(cases.size()) * kReleaseEnd;
}

}  // namespace

void register_dopri_benchmarks() {
  register_check("exoleg dopri5, dop853 and the dop853 batch against the references", check_dopri);
  register_profile("exoleg_dopri5_1e-10_release", profile_dp<Dopri5Options<double>>);
  register_profile("exoleg_dop853_1e-10_release", profile_dp<Dop853Options<double>>);
  const std::vector<double> tols = options().smoke
                                       ? std::vector<double>{1e-6}
                                       : std::vector<double>{1e-3, 1e-4,  1e-5,  1e-6,  1e-7, 1e-8,
                                                             1e-9, 1e-10, 1e-11, 1e-12, 1e-13};
  for (double tol : tols) {
    benchmark::RegisterBenchmark(("wp/exoleg_dopri5/rtol=" + format_number(tol)).c_str(),
                                 bm_dp_release<Dopri5Options<double>>, tol, kReleaseEnd)
        ->Unit(benchmark::kMicrosecond);
    benchmark::RegisterBenchmark(("wp/exoleg_dop853/rtol=" + format_number(tol)).c_str(),
                                 bm_dp_release<Dop853Options<double>>, tol, kReleaseEnd)
        ->Unit(benchmark::kMicrosecond);
    benchmark::RegisterBenchmark(("wp/exoleg_taylor/rtol=" + format_number(tol)).c_str(),
                                 bm_dp_release<TaylorOptions<double>>, tol, kReleaseEnd)
        ->Unit(benchmark::kMicrosecond);
  }
  benchmark::RegisterBenchmark("batch/dop853_release_one_at_a_time/threads=1",
                               bm_batch_one_at_a_time<Dop853Options<double>>, kBatchTol)
      ->MeasureProcessCPUTime()
      ->UseRealTime()
      ->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("batch/taylor_release_one_at_a_time/threads=1",
                               bm_batch_one_at_a_time<TaylorOptions<double>>, kTaylorBatchTol)
      ->MeasureProcessCPUTime()
      ->UseRealTime()
      ->Unit(benchmark::kMillisecond);
  const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
  for (unsigned threads = 1; threads <= cores; threads *= 2) {
    benchmark::RegisterBenchmark(
        ("batch/dop853_release/threads=" + std::to_string(threads)).c_str(),
        bm_batch<Dop853Options<double>>, threads, kBatchTol)
        ->MeasureProcessCPUTime()
        ->UseRealTime()
        ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark(
        ("batch/taylor_release/threads=" + std::to_string(threads)).c_str(),
        bm_batch<TaylorOptions<double>>, threads, kTaylorBatchTol)
        ->MeasureProcessCPUTime()
        ->UseRealTime()
        ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark(
        ("batch/rk4_lanes_release/threads=" + std::to_string(threads)).c_str(),
        bm_batch<Rk4Options<double>>, threads, kRk4BatchStep)
        ->MeasureProcessCPUTime()
        ->UseRealTime()
        ->Unit(benchmark::kMillisecond);
  }
}

}  // namespace exoleg::bench
