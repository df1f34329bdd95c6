// Simulation API with the RK4 backend (no SUNDIALS): convergence order, output times, input
// validation, the static equilibria of G(q) = tau and the settling of the damped motion.
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>

#include "exoleg/linear/equilibria.hpp"
#include "exoleg/sim/simulate.hpp"
#include "support/test_support.hpp"

using namespace exoleg;

namespace {

/// The paper's release from the horizontal (the default problem) up to t_end [s], a sample
/// every dt_out [s].
template <class S>
SimulationProblem<S> release(S t_end, S dt_out) {
  SimulationProblem<S> p;
  p.t_end = t_end;
  p.dt_out = dt_out;
  return p;
}

template <class S>
State<S> rk4_final_state(const LegModel<S>& m, S t_end, S step) {
  const SimulationProblem<S> p = release(t_end, t_end);
  const Simulation<S> sim = simulate(m, p, Rk4Options<S>{step});
  REQUIRE(sim.ok());
  return sim.trajectory.state.back();
}

}  // namespace

TEMPLATE_TEST_CASE("RK4 is 4th order: halving the step divides the error by about 16",
                   "[simulate][rk4]", float, double) {
  using S = TestType;
  const LegModel<S> m = test::paper_model<S>();
  // Self-convergence (Hairer-Norsett-Wanner I, sec. II.4): with x_h = x + C h^4,
  // (x_h - x_{h/2}) / (x_{h/2} - x_{h/4}) = 16. The CVODE test compares against a reference.
  // Float rounding (~1e-7 per step) limits how small h can be.
  const S h = std::is_same_v<S, float> ? S(0.04) : S(0.02);
  const State<S> x1 = rk4_final_state(m, S(1), h);
  const State<S> x2 = rk4_final_state(m, S(1), h / S(2));
  const State<S> x4 = rk4_final_state(m, S(1), h / S(4));
  const S ratio = (x1 - x2).norm() / (x2 - x4).norm();
  INFO("ratio " << ratio);
  CHECK(ratio > S(13));
  CHECK(ratio < S(20));
}

TEST_CASE("Output times: dt_out grid ends at t_end, explicit times are hit exactly", "[simulate]") {
  const LegModeld m = test::paper_model<double>();
  SimulationProblem<double> p = release(1.0, 0.3);
  const Simulation<double> a = simulate(m, p, Rk4Options<double>{1e-3});
  REQUIRE(a.ok());
  REQUIRE(a.trajectory.size() == 5);  // 0, 0.3, 0.6, 0.9, 1.0
  CHECK(a.trajectory.time[3] == Approx(0.9));
  CHECK(a.trajectory.time.back() == 1.0);
  // The same motion sampled at other times agrees where the times coincide.
  p.output_times = {0.25, 0.6, 1.0};
  const Simulation<double> b = simulate(m, p, Rk4Options<double>{1e-3});
  REQUIRE(b.ok());
  REQUIRE(b.trajectory.size() == 3);
  CHECK((b.trajectory.state[1] - a.trajectory.state[2]).norm() < 1e-9);
  CHECK((b.trajectory.state[2] - a.trajectory.state[4]).norm() < 1e-9);
  // Energy and torque columns belong to their state.
  CHECK(b.trajectory.energy[2] ==
        total_energy(m, angles(b.trajectory.state[2]), velocities(b.trajectory.state[2])));
  CHECK(a.stats.steps == 1000);
  CHECK(a.stats.rhs_evals == 4000);
}

TEST_CASE("Rejected problems name the field, the value and the allowed range", "[simulate]") {
  const LegModeld m = test::paper_model<double>();
  long index = -1;  // the rejected entry of a vector input (IndexKind::element), else -1
  auto field_of = [&m, &index](const SimulationProblem<double>& p, double step = 1e-3) {
    const Simulation<double> s = simulate(m, p, Rk4Options<double>{step});
    CHECK(s.status == SimulationStatus::invalid_input);
    CHECK(s.trajectory.size() == 0);
    CHECK((s.input_error.index_kind == IndexKind::element) == (s.input_error.index >= 0));
    index = s.input_error.index;
    return std::string(s.input_error.field);
  };
  SimulationProblem<double> p;
  p.t_end = -1;
  CHECK(field_of(p) == "t_end");
  p = {};
  p.dt_out = 0;
  CHECK(field_of(p) == "dt_out");
  p = {};
  p.initial_state(2) = std::nan("");
  CHECK(field_of(p) == "initial_state");
  CHECK(index == 2);
  p = {};
  p.torque.constant(0) = std::numeric_limits<double>::infinity();
  CHECK(field_of(p) == "torque");
  CHECK(index == 0);
  p = {};
  p.output_times = {0.5, 0.4};
  CHECK(field_of(p) == "output_times");
  CHECK(index == 1);
  p.output_times = {0.2, 0.5, 11};
  CHECK(field_of(p) == "output_times");
  CHECK(index == 2);
  p = {};
  CHECK(field_of(p, 0.0) == "rk4_step");
  CHECK(index == -1);
  CHECK(field_of(p, 2.0) == "rk4_step");
#if EXOLEG_HAS_EXCEPTIONS
  p = {};
  p.t_end = 0;
  CHECK_THROWS_AS(require_complete(simulate(m, p, Rk4Options<double>{})), InvalidInput);
#endif
}

TEST_CASE("RK4 reports a diverging motion whose energy overflows, never an infinite output",
          "[simulate][rk4]") {
  // Found by fuzz/fuzz_simulation.cpp (fuzz/regressions/simulation/): the largest allowed speed
  // (1e6 rad/s) and torque; the speed grows with its square (Coriolis terms) until the state is
  // still finite but the kinetic energy (1/2 qd' M qd) overflows. Before the fix the
  // trajectory held that infinite energy with a finite state.
  const LegModeld m = make_leg_model(Subject<double>{1.75, 70.0});
  SimulationProblem<double> p;
  p.initial_state << 0, 1e6, 0, 0;
  p.torque.constant = Vector2<double>(10.765625, -1e4);
  p.t_end = 1.0;
  p.dt_out = 0.01;
  const Simulation<double> s = simulate(m, p, Rk4Options<double>{0.01});
  CHECK(s.status == SimulationStatus::integrator_failure);
  CHECK(s.failure.flag_name == "RK4_NONFINITE_STATE");
  REQUIRE(s.trajectory.size() >= 1);
  CHECK(s.trajectory.size() < 101);
  for (std::size_t i = 0; i < s.trajectory.size(); ++i) {
    CHECK(s.trajectory.state[i].allFinite());
    CHECK(std::isfinite(s.trajectory.energy[i]));
  }
}

TEST_CASE("RK4 reports a non-finite state instead of returning NaN", "[simulate][rk4]") {
  const LegModeld m = test::paper_model<double>();
  SimulationProblem<double> p = release(1.0, 0.1);
  p.torque.law = [](double t, const State<double>&) {
    return Vector2<double>(t > 0.45 ? std::nan("") : 0.0, 0.0);
  };
  const Simulation<double> s = simulate(m, p, Rk4Options<double>{1e-3});
  CHECK(s.status == SimulationStatus::integrator_failure);
  CHECK(s.failure.flag_name == "RK4_NONFINITE_STATE");
  CHECK(s.failure.t_reached == Approx(0.4));
  CHECK(s.trajectory.size() == 5);  // 0 ... 0.4, all finite
  for (const State<double>& x : s.trajectory.state) CHECK(x.allFinite());
#if EXOLEG_HAS_EXCEPTIONS
  CHECK_THROWS_AS(require_complete(s), IntegrationError);
#endif
}

TEMPLATE_TEST_CASE("The static equilibrium solves G(q) = tau and is a minimum of V - tau.q",
                   "[equilibrium]", float, double) {
  using S = TestType;
  test::for_random_models<S>(300, [&](const LegModel<S>& m, test::Sampler<S>& rnd) {
    const Vector2<S> bound(coefficients(m).g1, coefficients(m).g2);
    const Vector2<S> tau(rnd.uniform(-0.95, 0.95) * bound(0) + rnd.uniform(-0.9, 0.9) * bound(1),
                         rnd.uniform(-0.9, 0.9) * bound(1));
    if (std::abs(tau(0) - tau(1)) > S(0.95) * bound(0)) return;  // the next model
    const Result<Vector2<S>> r = try_stable_equilibrium(m, tau);
    REQUIRE(r.ok());
    const Vector2<S> q = r.value();
    const Vector2<S> G = gravity(m, q);
    CHECK(test::near(G(0), tau(0), S(50) * test::tol<S>()));
    CHECK(test::near(G(1), tau(1), S(50) * test::tol<S>()));
    // A strict local minimum of V - tau.q: higher at every nearby point (in double only;
    // float cannot resolve the second-order rise).
    if constexpr (std::is_same_v<S, double>) {
      const double e0 = potential_energy(m, q) - tau.dot(q);
      for (int k = 0; k < 8; ++k) {
        const double a = k * kPi / 4;
        const Vector2<S> dq(1e-3 * std::cos(a), 1e-3 * std::sin(a));
        CHECK(potential_energy(m, Vector2<S>(q + dq)) - tau.dot(q + dq) > e0);
      }
    }
  });
  // No torque: the hanging rest (docs/model.md, erratum 6).
  const LegModel<S> m = test::paper_model<S>();
  const Vector2<S> rest = try_stable_equilibrium(m, Vector2<S>(Vector2<S>::Zero())).value();
  CHECK(std::abs(rest(0) + S(kHalfPi)) < S(1e-6));
  CHECK(std::abs(rest(1)) < S(1e-6));
  // docs/model.md, erratum 7: the largest ankle torque with an equilibrium is m2 lc2 g, about 2.84
  // N m for test 1 (2.8373 printed after eq. 25).
  CHECK(std::abs(coefficients(m).g2 - S(2.8373)) < S(0.0001));
  const Result<Vector2<S>> over = try_stable_equilibrium(m, Vector2<S>(S(0), S(2.85)));
  CHECK(!over.ok());
  CHECK(std::string(over.error().field) == "ankle_torque");
  CHECK(!try_stable_equilibrium(m, Vector2<S>(S(19.1), S(0))).ok());
  CHECK(!try_stable_equilibrium(m, Vector2<S>(S(NAN), S(0))).ok());
}

TEST_CASE("RK4: the damped release settles at the hanging rest, energy never increasing",
          "[simulate][rk4][energy]") {
  const LegModeld m = test::paper_model<double>();
  SimulationProblem<double> p = release(150.0, 0.05);
  const Simulation<double> s = simulate(m, p, Rk4Options<double>{2e-3});
  REQUIRE(s.ok());
  const State<double> x = s.trajectory.state.back();
  CHECK(std::abs(x(0) + kHalfPi) < 1e-4);
  CHECK(std::abs(x(2)) < 1e-4);
  CHECK(std::abs(x(1)) < 1e-4);
  CHECK(std::abs(x(3)) < 1e-4);
  // dE/dt = -qd.B.qd <= 0: energy never rises by more than RK4's local error.
  const std::vector<double>& E = s.trajectory.energy;
  for (std::size_t i = 1; i < E.size(); ++i) CHECK(E[i] <= E[i - 1] + 1e-9);
}

TEMPLATE_TEST_CASE("rk4_step_from hands each stage its increment d = x_s - x", "[simulate][rk4]",
                   float, double) {
  // The later stages get x_s and d_s = c_s h k_{s-1} (c = 1/2, 1/2, 1): x_s is x + d_s as
  // computed, the step is rk4_step's, and d_s is the stage's displacement from x (the
  // kernel's anchored trigonometry rotates by it).
  using S = TestType;
  const LegModel<S> m = test::paper_model<S>();
  test::Sampler<S> smp;
  for (int i = 0; i < 500; ++i) {
    const State<S> x = make_state(smp.angles(), smp.speeds());
    const Vector2<S> u = smp.torques();
    const S h = S(1e-3);
    auto f = [&m](const S&, const State<S>& xs, const Vector2<S>& us) {
      return state_derivative(m, xs, us);
    };
    int stage = 0;
    State<S> prev_k = f(S(0), x, u);
    bool exact = true;
    auto g = [&](const S& ts, const State<S>& xs, const Vector2<S>& us, const State<S>& d) {
      const S c = stage == 2 ? S(1) : S(0.5);
      const S t_expected = c * h;
      for (int j = 0; j < 4; ++j) {
        exact = exact && xs(j) == static_cast<S>(x(j) + d(j));
        exact = exact && d(j) == static_cast<S>(t_expected * prev_k(j));
      }
      exact = exact && ts == t_expected;
      ++stage;
      prev_k = f(ts, xs, us);
      return prev_k;
    };
    const State<S> a = rk4_step_from(g, S(0), x, f(S(0), x, u), u, h);
    const State<S> b = rk4_step(f, S(0), x, u, h);
    REQUIRE(stage == 3);
    REQUIRE(exact);
    for (int j = 0; j < 4; ++j) REQUIRE(a(j) == b(j));
  }
}
