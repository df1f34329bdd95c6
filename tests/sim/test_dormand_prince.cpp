// The Dormand-Prince integrators (sim/dormand_prince.hpp) against independent solutions: the
// closed-form (matrix exponential) solution of the linear model, CVODE at a tight tolerance
// and each other on the nonlinear release; their orders with a fixed step (each against the
// other method at a much finer step); tolerance proportionality; energy without friction;
// dense output; statistics; every failure path; float and double.
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <unsupported/Eigen/MatrixFunctions>
#include <utility>
#include <vector>

#include "exoleg/core/constants.hpp"
#include "exoleg/sim/dormand_prince.hpp"
#include "support/release.hpp"
#include "support/test_support.hpp"
#ifdef EXOLEG_TEST_WITH_CVODE
#include "exoleg/sim/cvode.hpp"
#endif

using namespace exoleg;
using exoleg::test::release;
using exoleg::test::max_error;

namespace {

template <class Options>
Options tolerances(double rtol, double atol) {
  Options o;
  o.rtol = rtol;
  o.atol = atol;
  return o;
}

/// `steps` fixed steps of size h with a stepper (the error estimate is not used).
template <class Stepper, class F>
State<double> fixed_steps(F&& f, State<double> x, double h, int steps) {
  Stepper s;
  State<double> k1 = f(0.0, x);
  for (int i = 0; i < steps; ++i) {
    (void)s.step(f, static_cast<double>(i) * h, x, k1, h, 1e-6, 1e-6);
    x = s.x1;
    k1 = s.last_stage();
  }
  return x;
}

}  // namespace

TEST_CASE("Fixed-step orders: halving h divides the error by 2^5 (dopri5) and 2^8 (dop853)",
          "[dopri]") {
  const DynamicsCoefficients<double> k = coefficients(test::paper_model<double>());
  const auto f = [&k](double, const State<double>& x) noexcept {
    return state_derivative(k, x, Vector2<double>::Zero().eval());
  };
  const State<double> x0 = State<double>::Zero();  // the release, over its first second
  // Each method's reference is the *other* method at a much finer step.
  const State<double> ref5 = fixed_steps<Dop853Stepper<double, State<double>>>(f, x0, 1e-3, 1000);
  const State<double> ref8 = fixed_steps<Dopri5Stepper<double, State<double>>>(f, x0, 1e-4, 10000);
  auto err5 = [&](int n) {
    return (fixed_steps<Dopri5Stepper<double, State<double>>>(f, x0, 1.0 / n, n) - ref5)
        .cwiseAbs()
        .maxCoeff();
  };
  auto err8 = [&](int n) {
    return (fixed_steps<Dop853Stepper<double, State<double>>>(f, x0, 1.0 / n, n) - ref8)
        .cwiseAbs()
        .maxCoeff();
  };
  // h = 1/80 .. 1/320 s for dopri5; 1/10 .. 1/40 s for dop853 (at 1/80 its error would reach
  // round-off). At h = 0.1 s dop853 is not yet in its asymptotic range (ratio ~2^6).
  const double e5[] = {err5(80), err5(160), err5(320)};
  const double e8[] = {err8(10), err8(20), err8(40)};
  const double order5a = std::log2(e5[0] / e5[1]);
  const double order5b = std::log2(e5[1] / e5[2]);
  const double order8 = std::log2(e8[1] / e8[2]);
  INFO("dopri5 errors " << e5[0] << " " << e5[1] << " " << e5[2] << " orders " << order5a << " "
                        << order5b);
  INFO("dop853 errors " << e8[0] << " " << e8[1] << " " << e8[2] << " order " << order8);
  CHECK(order5a == Approx(5.0).margin(0.5));
  CHECK(order5b == Approx(5.0).margin(0.5));
  CHECK(std::log2(e8[0] / e8[1]) > 6.0);
  CHECK(order8 == Approx(8.0).margin(0.6));
  CHECK(e8[2] > 1e-13);  // still above round-off: the ratio measures the method
}

TEST_CASE("On a linear model both follow the matrix exponential at every tolerance",
          "[dopri][linear]") {
  const LegModeld m = test::paper_model<double>();
  const StateSpace<double, 2> ss = linearize_at_rest(m);
  const LinearDynamics<double> lin(ss);
  SimulationProblem<double> p;
  p.initial_state = ss.x0 + State<double>(0.4, -0.3, 0.7, 0.2);
  p.torque.constant = ss.u0 + Vector2<double>(1.5, -0.4);
  p.t_end = 4.0;
  p.dt_out = 0.05;
  Eigen::Matrix<double, 5, 5> Z = Eigen::Matrix<double, 5, 5>::Zero();
  Z.topLeftCorner<4, 4>() = lin.A;
  Z.topRightCorner<4, 1>() = lin.xdot0 + lin.B * (p.torque.constant - lin.u0);
  Eigen::Matrix<double, 5, 1> z0;
  z0 << p.initial_state - lin.x0, 1.0;
  auto exact = [&](double t) { return State<double>(lin.x0 + ((Z * t).exp() * z0).head<4>()); };
  for (double tol : {1e-6, 1e-8, 1e-10, 1e-12}) {
    const Simulation<double> s5 =
        simulate_linear(m, lin, p, tolerances<Dopri5Options<double>>(tol, tol));
    const Simulation<double> s8 =
        simulate_linear(m, lin, p, tolerances<Dop853Options<double>>(tol, tol));
    REQUIRE(s5.ok());
    REQUIRE(s8.ok());
    REQUIRE(s5.trajectory.size() == 81);
    double w5 = 0.0;
    double w8 = 0.0;
    for (std::size_t i = 0; i < s5.trajectory.size(); ++i) {
      const State<double> want = exact(s5.trajectory.time[i]);
      w5 = std::max(w5, (s5.trajectory.state[i] - want).cwiseAbs().maxCoeff());
      w8 = std::max(w8, (s8.trajectory.state[i] - want).cwiseAbs().maxCoeff());
    }
    INFO("tol " << tol << ": dopri5 " << w5 << ", dop853 " << w8);
    // The global error stays within a small multiple of the tolerance (state magnitude ~1).
    CHECK(w5 <= 50.0 * tol + 1e-13);
    CHECK(w8 <= 50.0 * tol + 1e-13);
  }
}

#ifdef EXOLEG_TEST_WITH_CVODE
TEST_CASE("On the release the error falls with the tolerance, steps grow as tol^(-1/order)",
          "[dopri][cvode]") {
  const LegModeld m = test::paper_model<double>();
  const SimulationProblem<double> p = release(10.0, 0.1);
  CvodeOptions c;
  c.rtol = 1e-13;
  c.atol = 1e-13;
  c.max_steps = 100000000;
  const Simulation<double> ref = simulate(m, p, c);
  REQUIRE(ref.ok());
  // The two tight references agree first: CVODE at 1e-13 and dop853 at 1e-13.
  const Simulation<double> tight = simulate(m, p, tolerances<Dop853Options<double>>(1e-13, 1e-13));
  REQUIRE(tight.ok());
  CHECK(max_error(tight.trajectory, ref.trajectory) < 1e-9);
  const double tols[] = {1e-5, 1e-6, 1e-7, 1e-8, 1e-9};
  std::vector<double> e5;
  std::vector<double> e8;
  std::vector<double> n5;
  std::vector<double> n8;
  for (double tol : tols) {
    const Simulation<double> s5 = simulate(m, p, tolerances<Dopri5Options<double>>(tol, tol));
    const Simulation<double> s8 = simulate(m, p, tolerances<Dop853Options<double>>(tol, tol));
    REQUIRE(s5.ok());
    REQUIRE(s8.ok());
    e5.push_back(max_error(s5.trajectory, tight.trajectory));
    e8.push_back(max_error(s8.trajectory, tight.trajectory));
    n5.push_back(static_cast<double>(s5.stats.steps));
    n8.push_back(static_cast<double>(s8.stats.steps));
    INFO("tol " << tol << ": dopri5 error " << e5.back() << " steps " << n5.back()
                << "; dop853 error " << e8.back() << " steps " << n8.back());
    CHECK(e5.back() <= 100.0 * tol);
    CHECK(e8.back() <= 100.0 * tol);
    CHECK(e5.back() >= 1e-3 * tol);  // the error is that of the method, not the reference's
  }
  // Over four decades of tolerance: the error falls by about four decades, and the number of
  // steps grows by 10^(4/5) (dopri5) and 10^(4/8) (dop853): the step ~ tol^(1/order).
  const double decades_e5 = std::log10(e5.front() / e5.back());
  const double decades_e8 = std::log10(e8.front() / e8.back());
  const double slope5 = std::log10(n5.back() / n5.front()) / 4.0;
  const double slope8 = std::log10(n8.back() / n8.front()) / 4.0;
  INFO("error decades " << decades_e5 << " " << decades_e8 << "; step slopes " << slope5 << " "
                        << slope8);
  CHECK(decades_e5 == Approx(4.0).margin(0.8));
  CHECK(decades_e8 == Approx(4.0).margin(0.8));
  CHECK(slope5 == Approx(1.0 / 5.0).margin(0.05));
  CHECK(slope8 == Approx(1.0 / 8.0).margin(0.05));
}
#endif

TEST_CASE("Dense output: the output grid does not change the steps, and agrees with the ends",
          "[dopri]") {
  const LegModeld m = test::paper_model<double>();
  for (int method = 0; method < 2; ++method) {
    auto run = [&](const SimulationProblem<double>& p) {
      return method == 0 ? simulate(m, p, tolerances<Dopri5Options<double>>(1e-10, 1e-10))
                         : simulate(m, p, tolerances<Dop853Options<double>>(1e-10, 1e-10));
    };
    SimulationProblem<double> coarse = release(10.0, 10.0);
    const Simulation<double> a = run(coarse);
    const Simulation<double> b = run(release(10.0, 0.001));
    REQUIRE(a.ok());
    REQUIRE(b.ok());
    REQUIRE(b.trajectory.size() == 10001);
    CHECK(a.stats.steps == b.stats.steps);  // never shortened to hit an output time
    CHECK(a.stats.error_test_failures == b.stats.error_test_failures);
    CHECK(b.trajectory.state.back() == a.trajectory.state.back());  // bit for bit
    CHECK(b.trajectory.time.back() == 10.0);
    // Outputs at a few interior times come from the continuous extension; each agrees with a
    // run that ends at that time (to the tolerance, not bit for bit).
    for (double t : {0.0137, 2.5, 7.77}) {
      const Simulation<double> end = run(release(t, t));
      const Simulation<double> at = run([&] {
        SimulationProblem<double> q = release(10.0, 1.0);
        q.output_times = {t, 10.0};
        return q;
      }());
      CHECK((at.trajectory.state[0] - end.trajectory.state.back()).cwiseAbs().maxCoeff() < 1e-8);
    }
    CHECK(b.stats.rhs_evals >= a.stats.rhs_evals);
    if (method == 0) CHECK(b.stats.rhs_evals == a.stats.rhs_evals);  // DOPRI5's is free
    CHECK(std::string(b.stats.method) == (method == 0 ? "dopri5" : "dop853"));
  }
}

TEST_CASE("Statistics: evaluations per step and the FSAL count", "[dopri]") {
  const LegModeld m = test::paper_model<double>();
  const Simulation<double> s5 =
      simulate(m, release(10.0, 10.0), tolerances<Dopri5Options<double>>(1e-8, 1e-8));
  const Simulation<double> s8 =
      simulate(m, release(10.0, 10.0), tolerances<Dop853Options<double>>(1e-8, 1e-8));
  // 1 (first stage) + 1 (starting step estimate) + 6 or 12 per attempted step.
  CHECK(s5.stats.rhs_evals == 2 + 6 * (s5.stats.steps + s5.stats.error_test_failures));
  CHECK(s8.stats.rhs_evals == 2 + 12 * (s8.stats.steps + s8.stats.error_test_failures));
  CHECK(s5.stats.t_reached == 10.0);
  CHECK(s5.stats.last_step > 0.0);
  CHECK(s8.stats.steps < s5.stats.steps);  // the higher order takes longer steps
}

TEST_CASE("Without friction, dop853 keeps the total energy of the release", "[dopri][energy]") {
  LegModeld m = test::paper_model<double>();
  m.friction.setZero();
  const DynamicsCoefficients<double> k = coefficients(m);
  auto drift = [&](const State<double>& x0, double tol) {
    SimulationProblem<double> p = release(10.0, 0.01);
    p.initial_state = x0;
    const Simulation<double> s = simulate(m, p, tolerances<Dop853Options<double>>(tol, tol));
    REQUIRE(s.ok());
    double worst = 0.0;
    for (double e : s.trajectory.energy)
      worst = std::max(worst, std::abs(e - s.trajectory.energy[0]));
    return std::make_pair(s.trajectory.energy[0], worst);
  };
  SECTION("the paper's release from the horizontal (V = 0 there, docs/model.md)") {
    // At rtol = atol = 1e-12 the drift is 1.7e-10 J with exoleg::sincos (7.9e-11 with glibc's
    // sin/cos: the motion is chaotic, see below), so the 1e-10 at 1e-12 is not met;
    // at 1e-13 it is.
    const auto [e0, w] = drift(State<double>::Zero(), 1e-12);
    const double w13 = drift(State<double>::Zero(), 1e-13).second;
    INFO("drift " << w << " at 1e-12, " << w13 << " at 1e-13");
    CHECK(e0 == 0.0);
    CHECK(w <= 3e-10);
    CHECK(w13 <= 1e-10);
  }
  SECTION("from the upright, E(0) = g1 + g2; and from starts 1e-13 rad apart") {
    // The frictionless double pendulum is chaotic: starts this close follow different motions,
    // and the drift at 1e-12 varies between them (measured 0.5 .. 1.7e-10 J); at 1e-13 it
    // stays below 1e-10 J for every one.
    const auto [e_up, w_up] = drift(State<double>(kHalfPi, 0.0, 0.0, 0.0), 1e-13);
    CHECK(e_up == Approx(k.g1 + k.g2).epsilon(1e-15));
    CHECK(w_up <= 1e-10);
    for (int i = 1; i <= 4; ++i) {
      const State<double> x0(0.0, 0.0, 1e-13 * i, 0.0);
      const double w13 = drift(x0, 1e-13).second;
      const double w12 = drift(x0, 1e-12).second;
      INFO("start " << i << ": drift " << w12 << " at 1e-12, " << w13 << " at 1e-13");
      CHECK(w13 <= 1e-10);
      CHECK(w12 <= 3e-10);
    }
  }
}

TEMPLATE_TEST_CASE("Float: both integrators agree with the double run", "[dopri][float]", float,
                   double) {
  using S = TestType;
  const LegModel<S> m = test::paper_model<S>();
  SimulationProblem<S> p;
  p.t_end = S(10);
  p.dt_out = S(0.5);
  const Simulation<double> ref = simulate(test::paper_model<double>(), release(10.0, 0.5),
                                          tolerances<Dop853Options<double>>(1e-12, 1e-12));
  const double tol = std::is_same_v<S, float> ? 1e-5 : 1e-9;
  for (int method = 0; method < 2; ++method) {
    Dopri5Options<S> o5;
    o5.rtol = static_cast<S>(tol);
    o5.atol = static_cast<S>(tol);
    Dop853Options<S> o8;
    o8.rtol = o5.rtol;
    o8.atol = o5.atol;
    const Simulation<S> s = method == 0 ? simulate(m, p, o5) : simulate(m, p, o8);
    REQUIRE(s.ok());
    REQUIRE(s.trajectory.size() == ref.trajectory.size());
    double worst = 0.0;
    for (std::size_t i = 0; i < s.trajectory.size(); ++i) {
      worst =
          std::max(worst, (s.trajectory.state[i].template cast<double>() - ref.trajectory.state[i])
                              .cwiseAbs()
                              .maxCoeff());
    }
    INFO("method " << method << " worst " << worst);
    CHECK(worst <= 200.0 * tol);
  }
}

TEST_CASE("Failures: the flag, the time reached and no complete result", "[dopri][failure]") {
  const LegModeld m = test::paper_model<double>();
  SECTION("max_steps = 10: DOPRI5_TOO_MUCH_WORK") {
    Dopri5Options<double> o;
    o.max_steps = 10;
    const Simulation<double> s = simulate(m, release(10.0, 0.001), o);
    CHECK(s.status == SimulationStatus::integrator_failure);
    CHECK(s.failure.flag == -2);
    CHECK(s.failure.flag_name == "DOPRI5_TOO_MUCH_WORK");
    CHECK(s.failure.t_reached > 0.0);
    CHECK(s.failure.t_reached < 10.0);
    CHECK(s.stats.steps + s.stats.error_test_failures == 10);
    CHECK(s.trajectory.size() < 10001);
    CHECK(s.trajectory.time.back() <= s.failure.t_reached);
    CHECK(s.failure.message.find("max_steps = 10") != std::string::npos);
    CHECK_THROWS_AS(require_complete(s), IntegrationError);
  }
  SECTION("min_step above what the motion needs: DOP853_STEP_TOO_SMALL") {
    Dop853Options<double> o;
    o.rtol = 1e-12;
    o.atol = 1e-12;
    o.min_step = 0.05;
    o.initial_step = 0.06;
    const Simulation<double> s = simulate(m, release(10.0, 0.01), o);
    CHECK(s.status == SimulationStatus::integrator_failure);
    CHECK(s.failure.flag == -3);
    CHECK(s.failure.flag_name == "DOP853_STEP_TOO_SMALL");
    CHECK(s.failure.t_reached < 10.0);
    CHECK(s.failure.message.find("min_step = 0.05") != std::string::npos);
    try {
      require_complete(s);
      FAIL("no exception");
    } catch (const IntegrationError& e) {
      CHECK(std::string(e.what()).find("DOP853_STEP_TOO_SMALL at t = ") != std::string::npos);
    }
  }
  SECTION("a torque law that returns NaN after 0.5 s: the step shrinks to round-off") {
    SimulationProblem<double> p = release(1.0, 0.1);
    p.torque.law = [](double t, const State<double>&) {
      return t > 0.5 ? Vector2<double>(std::numeric_limits<double>::quiet_NaN(), 0.0)
                     : Vector2<double>(0.0, 0.0);
    };
    const Simulation<double> s = simulate(m, p, Dopri5Options<double>{});
    CHECK(s.failure.flag_name == "DOPRI5_STEP_TOO_SMALL");
    CHECK(s.failure.t_reached == Approx(0.5).margin(1e-6));
    CHECK(s.trajectory.size() >= 5);  // 0, 0.1, ..., 0.4 (and 0.5 if a step ends there)
    CHECK(s.trajectory.size() <= 6);
    for (const State<double>& x : s.trajectory.state) CHECK(all_finite(x));
  }
  SECTION("a throwing torque law propagates (the core is noexcept only for noexcept f)") {
    SimulationProblem<double> p = release(1.0, 0.1);
    p.torque.law = [](double t, const State<double>&) {
      if (t > 0.5) throw std::runtime_error("sensor lost");
      return Vector2<double>(0.0, 0.0);
    };
    CHECK_THROWS_WITH(simulate(m, p, Dop853Options<double>{}), "sensor lost");
  }
  SECTION("rejected options name the field") {
    Dopri5Options<double> o;
    o.rtol = 1e-17;
    Simulation<double> s = simulate(m, release(1.0, 0.1), o);
    CHECK(s.status == SimulationStatus::invalid_input);
    CHECK(std::string(s.input_error.field) == "rtol");
    Dop853Options<double> o8;
    o8.min_step = 2.0;
    s = simulate(m, release(1.0, 0.1), o8);
    CHECK(std::string(s.input_error.field) == "min_step");
    o8 = Dop853Options<double>{};
    o8.max_steps = 0;
    s = simulate(m, release(1.0, 0.1), o8);
    CHECK(std::string(s.input_error.field) == "max_steps");
    Dopri5Options<float> of;
    of.rtol = 1e-7F;  // below 10 eps of float
    const Simulation<float> sf =
        simulate(test::paper_model<float>(), SimulationProblem<float>{}, of);
    CHECK(std::string(sf.input_error.field) == "rtol");
  }
}
