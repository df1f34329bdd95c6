// The Taylor-series integrator (sim/taylor.hpp) against independent computations: its first
// coefficients against the model's right-hand side and its time derivative by central
// differences; the unrolled orders against the generic loop (bit for bit); the release against
// DOP853 at 1e-13 at several tolerances (the error falls with the tolerance); the order of the
// truncation error with a fixed step; energy without friction; dense output; float; the
// batch; every rejection and failure path.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstring>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "exoleg/core/constants.hpp"
#include "exoleg/sim/batch.hpp"
#include "exoleg/sim/dormand_prince.hpp"
#include "exoleg/sim/taylor.hpp"
#include "support/release.hpp"
#include "support/test_support.hpp"

using namespace exoleg;
using exoleg::test::release;
using exoleg::test::max_error;

namespace {

TaylorOptions<double> taylor(double tol, int order = 0) {
  TaylorOptions<double> o;
  o.rtol = tol;
  o.atol = tol;
  o.order = order;
  return o;
}

template <class S>
State<S> series_coefficient(const TaylorSeries<S>& ts, int n) {
  const auto i = static_cast<std::size_t>(n);
  return State<S>(ts.t1[i], ts.w1[i], ts.t2[i], ts.w2[i]);
}

}  // namespace

TEMPLATE_TEST_CASE("The series' first coefficients are f and f' f / 2 of the model", "[taylor]",
                   float, double) {
  // x[1] = xdot = f(x); x[2] = xddot / 2 = (df/dx f) / 2, the directional derivative by a
  // central difference of state_derivative (dynamics.hpp) along f.
  using S = TestType;
  test::for_random_models<S>(300, [&](const LegModel<S>& m, test::Sampler<S>& rnd) {
    const DynamicsCoefficients<S> k = coefficients(m);
    const State<S> x = make_state(rnd.angles(), rnd.speeds());
    const Vector2<S> tau = rnd.torques();
    TaylorSeries<S> ts;
    ts.expand(k, x, tau, 12);
    const State<S> f = state_derivative(k, x, tau);
    CHECK((series_coefficient(ts, 0) - x).norm() == S(0));
    CHECK((series_coefficient(ts, 1) - f).norm() <= S(50) * test::tol<S>() * (f.norm() + S(1)));
    const S e = std::is_same_v<S, float> ? S(1e-3) : S(1e-6);
    const S scale = e / (f.norm() + S(1));
    const State<S> fd = (state_derivative(k, State<S>(x + scale * f), tau) -
                         state_derivative(k, State<S>(x - scale * f), tau)) /
                        (S(4) * scale);
    const State<S> c2 = series_coefficient(ts, 2);
    INFO("coefficient 2 " << c2.transpose() << " vs finite difference " << fd.transpose());
    CHECK((c2 - fd).norm() <= test::fd_tol<S>() * (fd.norm() + f.norm() + S(1)) * S(10));
  });
}

TEMPLATE_TEST_CASE("Unrolled orders give the same bits as the generic loop", "[taylor]", float,
                   double) {
  using S = TestType;
  test::Sampler<S> rnd;
  for (int p : {8, 12, 16, 20}) {
    for (int i = 0; i < 50; ++i) {
      const DynamicsCoefficients<S> k = coefficients(rnd.model());
      const State<S> x = make_state(rnd.angles(), rnd.speeds());
      const Vector2<S> tau = rnd.torques();
      TaylorSeries<S> a;
      TaylorSeries<S> b;
      a.expand(k, x, tau, p);
      b.expand_generic(k, x, tau, p);
      INFO("order " << p);
      CHECK(std::memcmp(a.t1, b.t1, sizeof a.t1) == 0);
      CHECK(std::memcmp(a.w1, b.w1, sizeof a.w1) == 0);
      CHECK(std::memcmp(a.t2, b.t2, sizeof a.t2) == 0);
      CHECK(std::memcmp(a.w2, b.w2, sizeof a.w2) == 0);
    }
  }
}

TEST_CASE("A fixed step h: the truncation error falls as h^(p+1)", "[taylor]") {
  // One step of the series from a moving state, against DOP853 at 1e-13 over the same h.
  const LegModeld m = test::paper_model<double>();
  const DynamicsCoefficients<double> k = coefficients(m);
  const State<double> x0(0.4, -1.5, -0.3, 2.0);
  for (int p : {4, 6}) {
    double previous = 0.0;
    for (double h : {0.04, 0.02, 0.01}) {
      TaylorSeries<double> ts;
      ts.expand(k, x0, Vector2<double>::Zero(), p);
      SimulationProblem<double> prob;
      prob.initial_state = x0;
      prob.t_end = h;
      prob.dt_out = h;
      Dop853Options<double> o;
      o.rtol = 1e-13;
      o.atol = 1e-13;
      const Simulation<double> ref = simulate(m, prob, o);
      REQUIRE(ref.ok());
      const double err = (ts.at(h) - ref.trajectory.state.back()).cwiseAbs().maxCoeff();
      INFO("order " << p << " h " << h << " error " << err);
      if (previous > 0.0) {
        // Halving h divides the error by 2^(p+1) (within a factor 2 of the asymptote).
        const double ratio = previous / err;
        CHECK(ratio > std::pow(2.0, p + 1) / 2.0);
        CHECK(ratio < std::pow(2.0, p + 1) * 2.0);
      }
      previous = err;
    }
  }
}

TEST_CASE("On the release the error falls with the tolerance", "[taylor]") {
  // DOP853 at 1e-13 is the reference (test_dormand_prince.cpp checks it against CVODE).
  const LegModeld m = test::paper_model<double>();
  const SimulationProblem<double> p = release(10.0, 0.1);
  Dop853Options<double> o8;
  o8.rtol = 1e-13;
  o8.atol = 1e-13;
  const Simulation<double> ref = simulate(m, p, o8);
  REQUIRE(ref.ok());
  double previous = 1.0;
  long previous_steps = 0;
  for (double tol : {1e-4, 1e-6, 1e-8, 1e-10}) {
    // The default order changes with the tolerance (12, then 16 at 1e-10): one order here, so
    // that the steps grow as the tolerance falls.
    const Simulation<double> s = simulate(m, p, taylor(tol, 16));
    REQUIRE(s.ok());
    const double err = max_error(s.trajectory, ref.trajectory);
    INFO("tol " << tol << ": error " << err << ", " << s.stats.steps << " steps");
    CHECK(err <= 10.0 * tol);
    CHECK(err < previous);
    CHECK(s.stats.steps > previous_steps);
    CHECK(s.stats.rhs_evals == s.stats.steps);
    CHECK(std::string(s.stats.method) == "taylor");
    previous = err;
    previous_steps = s.stats.steps;
    // The default order is as accurate.
    const Simulation<double> d = simulate(m, p, taylor(tol));
    REQUIRE(d.ok());
    CHECK(max_error(d.trajectory, ref.trajectory) <= 10.0 * tol);
  }
}

TEST_CASE("Without friction the total energy is kept", "[taylor][energy]") {
  LegModeld m = test::paper_model<double>();
  m.friction.setZero();
  const DynamicsCoefficients<double> k = coefficients(m);
  for (const State<double>& x0 :
       {State<double>::Zero().eval(), State<double>(kHalfPi, 0.0, 0.0, 0.0)}) {
    SimulationProblem<double> p = release(10.0, 0.01);
    p.initial_state = x0;
    // Measured: 4.8e-12 J from the horizontal at rtol = atol = 1e-12 (order 20), 1.9e-13 J at
    // 1e-13; DOP853 drifts by 1.7e-10 J at 1e-12 (test_dormand_prince.cpp).
    const Simulation<double> s = simulate(m, p, taylor(1e-12));
    REQUIRE(s.ok());
    double worst = 0.0;
    for (double e : s.trajectory.energy) {
      worst = std::max(worst, std::abs(e - s.trajectory.energy[0]));
    }
    INFO("start " << x0.transpose() << ": drift " << worst << " J, E(0) "
                  << s.trajectory.energy[0]);
    CHECK(worst <= 1e-10);
    CHECK(s.stats.steps > 100);  // a real run, not one step over a vanishing series
    if (x0(0) != 0.0) CHECK(s.trajectory.energy[0] == Approx(k.g1 + k.g2).epsilon(1e-15));
  }
}

TEST_CASE("Dense output: the grid does not change the steps, outputs lie on the series",
          "[taylor]") {
  const LegModeld m = test::paper_model<double>();
  const Simulation<double> coarse = simulate(m, release(10.0, 10.0), taylor(1e-8));
  const Simulation<double> fine = simulate(m, release(10.0, 0.001), taylor(1e-8));
  REQUIRE(coarse.ok());
  REQUIRE(fine.ok());
  CHECK(coarse.stats.steps == fine.stats.steps);
  CHECK(coarse.trajectory.size() == 2);
  CHECK(fine.trajectory.size() == 10001);
  // The final state is the same evaluation of the same last series.
  CHECK((coarse.trajectory.state.back() - fine.trajectory.state.back()).norm() == 0.0);
  // Intermediate outputs agree with runs that end there (other steps: within the tolerance).
  for (double t : {0.5, 3.0, 7.25}) {
    const Simulation<double> end = simulate(m, release(t, t), taylor(1e-10));
    REQUIRE(end.ok());
    const auto i = static_cast<std::size_t>(std::lround(t / 0.001));
    REQUIRE(fine.trajectory.time[i] == Approx(t).margin(1e-12));
    CHECK((fine.trajectory.state[i] - end.trajectory.state.back()).cwiseAbs().maxCoeff() <= 1e-7);
  }
}

TEMPLATE_TEST_CASE("Float follows the double run", "[taylor][float]", float, double) {
  using S = TestType;
  SimulationProblem<S> p;
  p.t_end = S(10);
  p.dt_out = S(0.5);
  const Simulation<double> ref = simulate(test::paper_model<double>(), release(10.0, 0.5),
                                          taylor(1e-12));
  const double tol = std::is_same_v<S, float> ? 1e-5 : 1e-9;
  TaylorOptions<S> o;
  o.rtol = static_cast<S>(tol);
  o.atol = static_cast<S>(tol);
  const Simulation<S> s = simulate(test::paper_model<S>(), p, o);
  REQUIRE(s.ok());
  REQUIRE(s.trajectory.size() == ref.trajectory.size());
  double worst = 0.0;
  for (std::size_t i = 0; i < s.trajectory.size(); ++i) {
    worst = std::max(worst, (s.trajectory.state[i].template cast<double>() -
                             ref.trajectory.state[i])
                                .cwiseAbs()
                                .maxCoeff());
  }
  INFO("worst " << worst);
  CHECK(worst <= 200.0 * tol);
}

TEST_CASE("Batch with Taylor: the same bits for 1 and 2 threads and as simulate()",
          "[taylor][batch]") {
  std::vector<BatchCase<double>> cases;
  for (int i = 0; i < 9; ++i) {
    BatchCase<double> c;
    c.subject = {1.5 + 0.06 * i, 50.0 + 7.0 * i};
    c.problem.initial_state = State<double>(0.1 * i, 0.0, -0.05 * i, 0.3);
    c.problem.torque.constant = Vector2<double>(0.2 * (i % 3), -0.1);
    c.problem.t_end = 2.0;
    c.problem.dt_out = 0.1;
    cases.push_back(c);
  }
  const TaylorOptions<double> o = taylor(1e-9);
  const std::vector<BatchSummary<double>> one = simulate_batch(cases, o, 1);
  const std::vector<BatchSummary<double>> two = simulate_batch(cases, o, 2);
  for (std::size_t i = 0; i < cases.size(); ++i) {
    INFO("case " << i);
    REQUIRE(one[i].ok());
    const BatchSummary<double> alone =
        summarize(simulate(make_leg_model(cases[i].subject), cases[i].problem, o));
    CHECK(std::memcmp(one[i].final_state.data(), two[i].final_state.data(),
                      4 * sizeof(double)) == 0);
    CHECK(std::memcmp(one[i].final_state.data(), alone.final_state.data(),
                      4 * sizeof(double)) == 0);
    CHECK(one[i].peak_speed == alone.peak_speed);
  }
}

TEST_CASE("Rejections and failures: what was wrong and the time reached", "[taylor][failure]") {
  const LegModeld m = test::paper_model<double>();
  SECTION("a torque law is rejected as unsupported, naming the problem's law") {
    SimulationProblem<double> p = release(1.0, 0.1);
    p.torque.law = [](double, const State<double>&) { return Vector2<double>(0.1, 0.0); };
    const Simulation<double> s = simulate(m, p, taylor(1e-8));
    CHECK(s.status == SimulationStatus::invalid_input);
    CHECK(s.input_error.code == Errc::unsupported);
    CHECK(std::string(s.input_error.field) == "torque.law");
    CHECK(s.error().code == Errc::unsupported);
    CHECK(s.trajectory.size() == 0);
  }
  SECTION("orders outside [4, 30] and bad tolerances are rejected") {
    CHECK(simulate(m, release(1.0, 0.1), taylor(1e-8, 3)).status ==
          SimulationStatus::invalid_input);
    CHECK(simulate(m, release(1.0, 0.1), taylor(1e-8, 31)).status ==
          SimulationStatus::invalid_input);
    const Simulation<double> bad = simulate(m, release(1.0, 0.1), taylor(0.5));
    CHECK(bad.status == SimulationStatus::invalid_input);
    CHECK(std::string(bad.input_error.field) == "rtol");
    TaylorOptions<double> o = taylor(1e-8);
    o.safety = 2.0;
    CHECK(std::string(simulate(m, release(1.0, 0.1), o).input_error.field) == "safety");
    o = taylor(1e-8);
    o.max_step = 5.0;
    CHECK(std::string(simulate(m, release(1.0, 0.1), o).input_error.field) == "max_step");
  }
  SECTION("max_steps = 10: TAYLOR_TOO_MUCH_WORK") {
    TaylorOptions<double> o = taylor(1e-10);
    o.max_steps = 10;
    const Simulation<double> s = simulate(m, release(10.0, 0.001), o);
    CHECK(s.status == SimulationStatus::integrator_failure);
    CHECK(s.failure.flag == -2);
    CHECK(s.failure.flag_name == "TAYLOR_TOO_MUCH_WORK");
    CHECK(s.failure.t_reached > 0.0);
    CHECK(s.failure.t_reached < 10.0);
    CHECK(s.stats.steps == 10);
    CHECK(s.trajectory.time.back() <= s.failure.t_reached);
    CHECK(s.failure.message.find("max_steps = 10") != std::string::npos);
  }
  SECTION("max_step caps every step") {
    TaylorOptions<double> o = taylor(1e-6);
    o.max_step = 0.01;
    const Simulation<double> s = simulate(m, release(1.0, 1.0), o);
    REQUIRE(s.ok());
    CHECK(s.stats.steps >= 100);
    CHECK(s.stats.steps <= 101);  // the sum of 100 steps of 0.01 s may round below 1 s
  }
  SECTION("a non-finite series gives a NaN step (the driver's TAYLOR_NONFINITE)") {
    TaylorSeries<double> ts;
    const double nan = std::numeric_limits<double>::quiet_NaN();
    ts.expand(coefficients(m), State<double>(0.1, nan, 0.0, 0.0), Vector2<double>::Zero(), 12);
    CHECK(std::isnan(ts.step(1e-8, 1e-8, 0.9)));
  }
  SECTION("near the hanging rest the series is tiny: long steps, within the tolerance") {
    // cos(-pi/2) rounds to 6.1e-17, so the leg starts 1e-16 rad from its equilibrium.
    SimulationProblem<double> p = release(10.0, 10.0);
    p.initial_state = State<double>(-kHalfPi, 0.0, 0.0, 0.0);
    const Simulation<double> s = simulate(m, p, taylor(1e-8));
    REQUIRE(s.ok());
    const Simulation<double> release_run = simulate(m, release(10.0, 10.0), taylor(1e-8));
    INFO(s.stats.steps << " steps at rest, " << release_run.stats.steps << " for the release");
    CHECK(s.stats.steps * 4 < release_run.stats.steps);
    CHECK(std::abs(s.trajectory.state.back()(0) + kHalfPi) <= 1e-8);
    CHECK(std::abs(s.trajectory.state.back()(2)) <= 1e-8);
  }
}
