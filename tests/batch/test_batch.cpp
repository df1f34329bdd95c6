// The batch (sim/batch.hpp): every index runs once, results are bit-identical for 1, 2 and 3
// threads and equal to the single simulate() call of each case, bad cases are reported in
// their own slot, exceptions come back to the caller. Built on its own (no precompiled header)
// so that scripts/ci/tsan.sh can build just this program with ThreadSanitizer.
#include "exoleg/sim/batch.hpp"

#include <atomic>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <type_traits>
#include <utility>
#include <vector>

#include "exoleg/sim/dormand_prince.hpp"
#include "exoleg/sim/lockstep.hpp"
#include "exoleg/sim/taylor.hpp"

using namespace exoleg;

namespace {

/// Subjects over the adult range, each with its own initial state and torque.
std::vector<BatchCase<double>> population(int n) {
  std::vector<BatchCase<double>> out;
  for (int i = 0; i < n; ++i) {
    BatchCase<double> c;
    c.subject = {1.50 + 0.5 * (i % 7) / 6.0, 50.0 + 60.0 * (i % 5) / 4.0};
    c.problem.initial_state = State<double>(-0.1 * (i % 3), 0.2 * (i % 4), 0.05 * i, 0.0);
    c.problem.torque.constant = Vector2<double>(0.5 * (i % 2), -0.1 * (i % 3));
    c.problem.t_end = 2.0;
    c.problem.dt_out = 0.05;
    out.push_back(c);
  }
  return out;
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

template <int N>
bool identical(const BatchSummary<double, N>& a, const BatchSummary<double, N>& b) {
  bool same = a.status == b.status && a.message == b.message &&
              same_bits(a.peak_speed, b.peak_speed) &&
              same_bits(a.initial_energy, b.initial_energy) &&
              same_bits(a.final_energy, b.final_energy) && a.stats.steps == b.stats.steps &&
              a.stats.rhs_evals == b.stats.rhs_evals &&
              a.stats.error_test_failures == b.stats.error_test_failures;
  for (int j = 0; j < N; ++j) {
    same = same && same_bits(a.theta_min(j), b.theta_min(j)) &&
           same_bits(a.theta_max(j), b.theta_max(j));
  }
  for (int i = 0; i < 2 * N; ++i) same = same && same_bits(a.final_state(i), b.final_state(i));
  return same;
}


/// The whole trajectory of two simulations, bit for bit.
bool same_run(const Simulation<double>& a, const Simulation<double>& b) {
  if (a.status != b.status || a.stats.steps != b.stats.steps ||
      a.stats.rhs_evals != b.stats.rhs_evals ||
      a.stats.error_test_failures != b.stats.error_test_failures ||
      a.trajectory.size() != b.trajectory.size() || a.failure.message != b.failure.message) {
    return false;
  }
  for (std::size_t i = 0; i < a.trajectory.size(); ++i) {
    if (std::memcmp(a.trajectory.state[i].data(), b.trajectory.state[i].data(),
                    4 * sizeof(double)) != 0 ||
        !same_bits(a.trajectory.time[i], b.trajectory.time[i]) ||
        !same_bits(a.trajectory.energy[i], b.trajectory.energy[i])) {
      return false;
    }
  }
  return true;
}

}  // namespace

TEST_CASE("parallel_for runs every index exactly once, for any number of threads", "[batch]") {
  for (unsigned threads : {1U, 2U, 3U, 7U, 0U}) {
    for (std::size_t n : {std::size_t{0}, std::size_t{1}, std::size_t{5}, std::size_t{100}}) {
      std::vector<int> hits(n, 0);
      parallel_for(n, threads, [&hits](std::size_t i) { ++hits[i]; });
      for (int h : hits) CHECK(h == 1);
    }
  }
}

TEST_CASE("parallel_for rethrows an exception after joining every thread", "[batch]") {
  std::atomic<int> done{0};
  CHECK_THROWS_WITH(parallel_for(10, 3,
                                 [&done](std::size_t i) {
                                   if (i == 7) throw std::runtime_error("case 7");
                                   ++done;
                                 }),
                    "case 7");
  CHECK(done.load() >= 6);  // the other blocks ran to their end
}

TEST_CASE("Batch results are bit-identical for 1, 2 and 3 threads and equal simulate()",
          "[batch]") {
  const std::vector<BatchCase<double>> cases = population(24);
  Dop853Options<double> o;
  o.rtol = 1e-9;
  o.atol = 1e-9;
  const std::vector<BatchSummary<double>> one = simulate_batch(cases, o, 1);
  const std::vector<BatchSummary<double>> two = simulate_batch(cases, o, 2);
  const std::vector<BatchSummary<double>> three = simulate_batch(cases, o, 3);
  REQUIRE(one.size() == cases.size());
  REQUIRE(two.size() == cases.size());
  REQUIRE(three.size() == cases.size());
  for (std::size_t i = 0; i < cases.size(); ++i) {
    INFO("case " << i);
    CHECK(one[i].ok());
    CHECK(identical(one[i], two[i]));
    CHECK(identical(one[i], three[i]));
    const Simulation<double> s = simulate(make_leg_model(cases[i].subject), cases[i].problem, o);
    CHECK(identical(one[i], summarize(s)));
    CHECK(one[i].stats.t_reached == 2.0);
    CHECK(one[i].theta_min(0) <= one[i].final_state(0));
    CHECK(one[i].theta_max(0) >= one[i].final_state(0));
  }
  // Different subjects give different motions (the batch does not repeat one case).
  CHECK(!identical(one[0], one[1]));
}

TEST_CASE("A bad case is reported in its own slot, the others run", "[batch]") {
  std::vector<BatchCase<double>> cases = population(4);
  cases[1].subject.height = 3.5;  // outside [0.5, 2.5] m
  cases[2].problem.t_end = -1.0;
  Dopri5Options<double> o;
  o.max_steps = 100000;
  const std::vector<BatchSummary<double>> r = simulate_batch(cases, o, 2);
  CHECK(r[0].ok());
  CHECK(r[3].ok());
  CHECK(r[1].status == SimulationStatus::invalid_input);
  CHECK(r[1].message.find("height") != std::string::npos);
  CHECK(r[2].status == SimulationStatus::invalid_input);
  CHECK(r[2].message.find("t_end") != std::string::npos);
  Dopri5Options<double> tiny;
  tiny.max_steps = 3;
  const std::vector<BatchSummary<double>> f = simulate_batch(cases, tiny, 3);
  CHECK(f[0].status == SimulationStatus::integrator_failure);
  CHECK(f[0].message.find("DOPRI5_TOO_MUCH_WORK at t = ") == 0);
}

TEST_CASE("Float batches are deterministic too", "[batch][float]") {
  std::vector<BatchCase<float>> cases;
  for (int i = 0; i < 6; ++i) {
    BatchCase<float> c;
    c.subject = {1.6F + 0.05F * static_cast<float>(i), 70.0F};
    c.problem.t_end = 1.0F;
    c.problem.dt_out = 0.1F;
    cases.push_back(c);
  }
  const auto a = simulate_batch(cases, Dopri5Options<float>{}, 1);
  const auto b = simulate_batch(cases, Dopri5Options<float>{}, 3);
  for (std::size_t i = 0; i < cases.size(); ++i) {
    CHECK(a[i].ok());
    CHECK(std::memcmp(a[i].final_state.data(), b[i].final_state.data(), 4 * sizeof(float)) == 0);
  }
}

TEMPLATE_TEST_CASE("simulate_pair gives each of its two runs exactly as simulate() alone",
                   "[batch][dopri]", Dopri5Options<double>, Dop853Options<double>) {
  TestType o;
  o.rtol = 1e-8;
  o.atol = 1e-8;
  std::vector<BatchCase<double>> c = population(6);
  c[1].problem.t_end = 0.7;  // the second lane ends first, the first goes on alone
  c[2].problem.t_end = 3.0;  // here the first lane ends first
  c[4].problem.dt_out = 0.013;  // several outputs inside one step
  c[5].problem.torque.law = [](double t, const State<double>& x) {
    return Vector2<double>(-2.0 * x(1) + std::sin(3.0 * t), -x(3));  // a law of time and state
  };
  const std::pair<std::size_t, std::size_t> pairs[] = {{0, 1}, {1, 2}, {3, 5}, {4, 4}, {5, 0}};
  for (const auto& [i, j] : pairs) {
    INFO("cases " << i << " and " << j);
    const LegModel<double> mi = make_leg_model(c[i].subject);
    const LegModel<double> mj = make_leg_model(c[j].subject);
    Simulation<double> a;
    Simulation<double> b;
    simulate_pair(mi, c[i].problem, mj, c[j].problem, o, a, b);
    CHECK(a.ok());
    CHECK(b.ok());
    CHECK(same_run(a, simulate(mi, c[i].problem, o)));
    CHECK(same_run(b, simulate(mj, c[j].problem, o)));
  }
  // A failing lane (step budget spent) and an invalid one: each reported as simulate() does.
  TestType tight = o;
  tight.max_steps = 40;
  const LegModel<double> m0 = make_leg_model(c[0].subject);
  const LegModel<double> m3 = make_leg_model(c[3].subject);
  SimulationProblem<double> longer = c[3].problem;
  longer.t_end = 30.0;
  SimulationProblem<double> shorter = c[0].problem;
  shorter.t_end = 0.1;
  Simulation<double> a;
  Simulation<double> b;
  simulate_pair(m0, shorter, m3, longer, tight, a, b);
  CHECK(a.ok());
  CHECK(b.status == SimulationStatus::integrator_failure);
  CHECK(same_run(a, simulate(m0, shorter, tight)));
  CHECK(same_run(b, simulate(m3, longer, tight)));
  SimulationProblem<double> bad = c[3].problem;
  bad.t_end = -1.0;
  simulate_pair(m0, bad, m3, c[3].problem, o, a, b);
  CHECK(a.status == SimulationStatus::invalid_input);
  CHECK(same_run(b, simulate(m3, c[3].problem, o)));
}

TEST_CASE("An odd number of cases: the last runs alone, whatever the number of threads",
          "[batch][dopri]") {
  const std::vector<BatchCase<double>> cases = population(7);
  Dopri5Options<double> o;
  const std::vector<BatchSummary<double>> one = simulate_batch(cases, o, 1);
  for (unsigned threads : {2U, 3U, 4U, 8U}) {
    const std::vector<BatchSummary<double>> r = simulate_batch(cases, o, threads);
    for (std::size_t i = 0; i < cases.size(); ++i) {
      INFO("threads " << threads << ", case " << i);
      CHECK(identical(one[i], r[i]));
    }
  }
  for (std::size_t i = 0; i < cases.size(); ++i) {
    INFO("case " << i);
    CHECK(identical(one[i], summarize(simulate(make_leg_model(cases[i].subject),
                                               cases[i].problem, o))));
  }
}

TEST_CASE("A batch of 3-link legs: each case as simulate() alone, any threads, energy kept",
          "[batch][three_link]") {
  std::vector<BatchCase<double, 3>> cases;
  for (int i = 0; i < 5; ++i) {
    BatchCase<double, 3> c;
    c.subject = {1.55 + 0.1 * i, 55.0 + 10.0 * i};
    c.model_options.friction.setZero();  // frictionless: T + V is a constant of the motion
    c.problem.initial_state << -1.2 + 0.1 * i, 0.5, 0.3, -0.2 * i, 0.1, 0.0;
    c.problem.t_end = 1.5;
    c.problem.dt_out = 0.05;
    cases.push_back(c);
  }
  Dop853Options<double> o;
  o.rtol = 1e-10;
  o.atol = 1e-10;
  const std::vector<BatchSummary<double, 3>> one = simulate_batch(cases, o, 1);
  const std::vector<BatchSummary<double, 3>> two = simulate_batch(cases, o, 2);
  for (std::size_t i = 0; i < cases.size(); ++i) {
    INFO("case " << i);
    REQUIRE(one[i].ok());
    CHECK(identical(one[i], two[i]));
    const Simulation<double, 3> alone =
        simulate(make_leg_chain3_unchecked(cases[i].subject, cases[i].model_options),
                 cases[i].problem, o);
    CHECK(identical(one[i], summarize(alone)));
    // The extremes bound every output of every joint; one of them is reached.
    for (const JointState<double, 3>& x : alone.trajectory.state) {
      for (int j = 0; j < 3; ++j) {
        CHECK(one[i].theta_min(j) <= x(2 * j));
        CHECK(one[i].theta_max(j) >= x(2 * j));
        CHECK(one[i].peak_speed >= std::abs(x(2 * j + 1)));
      }
    }
    CHECK(one[i].initial_energy == Approx(one[i].final_energy).epsilon(1e-7));
  }
  CHECK(!identical(one[0], one[1]));
}

TEST_CASE("3-link batches report bad cases in their slot and refuse taylor",
          "[batch][three_link]") {
  std::vector<BatchCase<double, 3>> cases(3);
  for (BatchCase<double, 3>& c : cases) {
    c.subject = {1.75, 75.0};
    c.problem.t_end = 0.5;
    c.problem.dt_out = 0.1;
  }
  cases[1].model_options.friction(2) = -1.0;  // the ankle's friction below 0
  Rk4Options<double> rk4;
  const std::vector<BatchSummary<double, 3>> r = simulate_batch(cases, rk4, 2);
  CHECK(r[0].ok());
  CHECK(r[2].ok());
  CHECK(r[1].status == SimulationStatus::invalid_input);
  CHECK(r[1].message.find("friction") != std::string::npos);
  const std::vector<BatchSummary<double, 3>> t = simulate_batch(cases, TaylorOptions<double>{}, 1);
  CHECK(t[0].status == SimulationStatus::invalid_input);
  CHECK(t[0].message.find("integrator") != std::string::npos);
}

namespace {
/// |a - b| <= tol (1 + |b|) for every entry of two summaries' numbers.
template <int N>
bool close_summary(const BatchSummary<double, N>& a, const BatchSummary<double, N>& b, double tol) {
  auto near = [tol](double x, double y) { return std::fabs(x - y) <= tol * (1.0 + std::fabs(y)); };
  bool ok = a.status == b.status && a.message == b.message && a.stats.steps == b.stats.steps &&
            a.stats.rhs_evals == b.stats.rhs_evals && a.t_reached == b.t_reached &&
            near(a.peak_speed, b.peak_speed) && near(a.initial_energy, b.initial_energy) &&
            near(a.final_energy, b.final_energy) &&
            std::strcmp(a.stats.method, b.stats.method) == 0;
  for (int j = 0; j < N; ++j) {
    ok = ok && near(a.theta_min(j), b.theta_min(j)) && near(a.theta_max(j), b.theta_max(j));
  }
  for (int i = 0; i < 2 * N; ++i) ok = ok && near(a.final_state(i), b.final_state(i));
  return ok;
}
}  // namespace

TEST_CASE("RK4 batches run in SIMD lanes: each case as simulate() alone to rounding, any threads",
          "[batch]") {
  // 150 cases: groups of 64, 64 and 22 lanes.
  const std::vector<BatchCase<double>> cases = population(150);
  Rk4Options<double> o;
  o.step = 2e-3;
  const std::vector<BatchSummary<double>> one = simulate_batch(cases, o, 1);
  const std::vector<BatchSummary<double>> three = simulate_batch(cases, o, 3);
  int far = 0, differ = 0;
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const Simulation<double> s = simulate(make_leg_model(cases[i].subject), cases[i].problem, o);
    far += !close_summary(one[i], summarize(s), 1e-10);
    differ += !identical(one[i], three[i]);
  }
  CHECK(far == 0);
  CHECK(differ == 0);
  CHECK(one[0].stats.steps == 1000);
  CHECK(!identical(one[0], one[1]));
}

TEST_CASE("RK4 lanes keep bad cases, torque laws, other grids and failures in their own slot",
          "[batch]") {
  std::vector<BatchCase<double>> cases = population(12);
  cases[1].subject.height = 3.5;  // rejected: invalid_input
  cases[3].problem.torque.law = [](double t, const State<double>& x) {
    return Vector2<double>(-2.0 * x(0) + 0.1 * t, -x(3));
  };                              // a law: runs alone through simulate()
  cases[5].problem.dt_out = 0.1;  // another grid: a group of its own
  // The largest speeds a problem may start with, and a step of 0.05 s: RK4 diverges (the
  // centrifugal terms grow with the speeds squared) and its state overflows.
  cases[7].problem.initial_state = State<double>(0.0, 1e6, 0.0, -1e6);
  Rk4Options<double> o;
  o.step = 5e-2;
  const std::vector<BatchSummary<double>> r = simulate_batch(cases, o, 2);
  for (std::size_t i = 0; i < cases.size(); ++i) {
    INFO("case " << i);
    const Result<LegModel<double>> m = try_make_leg_model(cases[i].subject);
    if (!m.ok()) {
      CHECK(r[i].status == SimulationStatus::invalid_input);
      CHECK(r[i].message.find("height") != std::string::npos);
      continue;
    }
    const BatchSummary<double> alone = summarize(simulate(m.value(), cases[i].problem, o));
    if (i == 3 || i == 7) {
      CHECK(identical(r[i], alone));  // through simulate() itself
    } else {
      CHECK(close_summary(r[i], alone, 1e-10));
    }
  }
  CHECK(r[7].status == SimulationStatus::integrator_failure);
  CHECK(r[0].ok());
}

TEST_CASE("3-link RK4 batches run in SIMD lanes too: each case as simulate() alone to rounding",
          "[batch][three_link]") {
  // 70 cases (a group of 64 and one of 5, and a case with a torque law alone), 1 and 2 threads.
  std::vector<BatchCase<double, 3>> cases;
  for (int i = 0; i < 70; ++i) {
    BatchCase<double, 3> c;
    c.subject = {1.50 + 0.5 * (i % 7) / 6.0, 50.0 + 60.0 * (i % 5) / 4.0};
    c.problem.initial_state << -0.3 - 0.1 * (i % 3), 0.2 * (i % 4), 0.4 + 0.02 * i, 0.0,
        0.1 * (i % 2), -0.3;
    c.problem.torque.constant = JointVector<double, 3>(2.0 * (i % 2), 0.5, -0.1 * (i % 3));
    c.problem.t_end = 1.0;
    c.problem.dt_out = 0.05;
    cases.push_back(c);
  }
  cases[10].problem.torque.law = [](double, const JointState<double, 3>& x) {
    return JointVector<double, 3>(-20.0 * x(0), -5.0 * x(2), -x(5));
  };
  cases[20].model_options.friction(1) = -1.0;  // rejected in its own slot
  Rk4Options<double> o;
  o.step = 2e-3;
  const std::vector<BatchSummary<double, 3>> one = simulate_batch(cases, o, 1);
  const std::vector<BatchSummary<double, 3>> two = simulate_batch(cases, o, 2);
  int far = 0, differ = 0;
  for (std::size_t i = 0; i < cases.size(); ++i) {
    INFO("case " << i);
    differ += !identical(one[i], two[i]);
    const Result<LegChain<double, 3>> m =
        try_make_leg_chain3(cases[i].subject, cases[i].model_options);
    if (!m.ok()) {
      CHECK(one[i].status == SimulationStatus::invalid_input);
      CHECK(one[i].message.find("friction") != std::string::npos);
      continue;
    }
    const BatchSummary<double, 3> alone = summarize(simulate(m.value(), cases[i].problem, o));
    if (i == 10) {
      CHECK(identical(one[i], alone));  // a law: through simulate() itself
    } else {
      far += !close_summary(one[i], alone, 1e-10);
    }
  }
  CHECK(far == 0);
  CHECK(differ == 0);
  CHECK(one[0].ok());
  CHECK(one[0].stats.steps == 500);
  CHECK(!identical(one[0], one[1]));
}
