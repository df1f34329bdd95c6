// Static equilibria: every branch solves G(q) = tau, stability from eig(A) agrees with the
// gravity stiffness being positive definite, the limit torque m2 lc2 g (docs/model.md, erratum 7),
// and long damped simulations settle where the equilibria say (and do not when none exists).
#include <catch2/catch.hpp>
#include <cmath>

#include "exoleg/exoleg.hpp"
#include "exoleg/linear/equilibria.hpp"
#include "support/test_support.hpp"

using namespace exoleg;

TEMPLATE_TEST_CASE("Every equilibrium branch solves G(q) = tau, stability as the stiffness says",
                   "[equilibria]", float, double) {
  using S = TestType;
  test::for_random_models<S>(300, [&](const LegModel<S>& m, test::Sampler<S>& rnd) {
    const DynamicsCoefficients<S> k = coefficients(m);
    // A torque strictly inside the existence limits.
    const S tau2 = rnd.uniform(-0.95, 0.95) * k.g2;
    const S tau1 = tau2 + rnd.uniform(-0.95, 0.95) * k.g1;
    const Vector2<S> tau(tau1, tau2);
    const Result<Equilibria<S>> r = try_equilibria(m, tau);
    REQUIRE(r.ok());
    const Equilibria<S>& eq = r.value();
    CHECK(eq.count == 4);  // generic case: two shank branches times two foot branches
    int stable = 0;
    for (int i = 0; i < eq.count; ++i) {
      const Equilibrium<S>& e = eq.branch[static_cast<std::size_t>(i)];
      const Vector2<S> G = gravity(m, e.angles);
      CHECK(std::abs(G(0) - tau(0)) <= S(10) * test::tol<S>() * (k.g1 + k.g2));
      CHECK(std::abs(G(1) - tau(1)) <= S(10) * test::tol<S>() * (k.g1 + k.g2));
      CHECK(e.angles(0) > S(-kPi));
      CHECK(e.angles(0) <= S(kPi));
      CHECK(e.angles(1) > S(-kPi));
      CHECK(e.angles(1) <= S(kPi));
      // Independent criterion: a strict minimum of V(q) - tau.q, i.e. dG/dq positive definite.
      const Matrix2<S> K = gravity_jacobian(m, e.angles);
      const bool minimum = K(0, 0) > S(0) && K.determinant() > S(0);
      if (m.friction.minCoeff() > S(0.2)) CHECK(e.stable == minimum);
      stable += e.stable ? 1 : 0;
      // No two branches alike.
      for (int j = 0; j < i; ++j) {
        CHECK((eq.branch[static_cast<std::size_t>(j)].angles - e.angles).norm() > S(1e-3));
      }
    }
    CHECK(stable <= 1);
    if (m.friction.minCoeff() > S(0.2)) {
      CHECK(stable == 1);
      CHECK(eq.branch[0].stable);  // the hanging branch comes first
      const Result<Vector2<S>> s = try_stable_equilibrium(m, tau);
      REQUIRE(s.ok());
      CHECK((s.value() - eq.branch[0].angles).norm() == S(0));
    }
  });
}

TEST_CASE("Zero torque: the four classical equilibria of the double pendulum", "[equilibria]") {
  const LegModeld m = test::paper_model<double>();
  const Equilibria<double> eq = equilibria(m, Eigen::Vector2d::Zero().eval());
  REQUIRE(eq.count == 4);
  const double pi = kPi;
  // Hanging (stable), foot up, all up, shank up / foot down.
  const Eigen::Vector2d expected[4] = {{-pi / 2, 0}, {-pi / 2, pi}, {pi / 2, pi}, {pi / 2, 0}};
  for (int i = 0; i < 4; ++i) {
    INFO("branch " << i << ": " << eq.branch[static_cast<std::size_t>(i)].angles.transpose());
    CHECK((eq.branch[static_cast<std::size_t>(i)].angles - expected[i]).norm() < 1e-12);
    CHECK(eq.branch[static_cast<std::size_t>(i)].stable == (i == 0));
  }
  // The stable one is the paper's linearization point; its modes are the exact model's.
  const Modes<double> md = modes(linearize_at_rest(m).A);
  CHECK((eq.branch[0].eigenvalues - md.eigenvalues).norm() < 1e-12);
}

TEMPLATE_TEST_CASE("Limit ankle torque m2 lc2 g (docs/model.md, erratum 7)", "[equilibria][paper]",
                   float, double) {
  using S = TestType;
  const LegModel<S> m = test::paper_model<S>();
  // m2 lc2 g: the gravity coefficient 2.8373 printed after eq. 25 (test 1), not the paper's
  // "completely unstable after 1.2 N m".
  CHECK(std::abs(max_ankle_torque(m, S(0)) - S(2.8373)) <= S(5e-5));
  const DynamicsCoefficients<S> k = coefficients(m);
  CHECK(max_ankle_torque(m, S(0)) == k.g2);
  // A knee torque near the shank's own limit lowers it: tau2 <= tau1 + g1.
  CHECK(max_ankle_torque(m, -k.g1) == S(0));
  const AnkleTorqueRange<S> none = ankle_torque_range(m, -(k.g1 + k.g2) * S(1.01));
  CHECK(!none.exists);
  // Just inside: equilibria exist (two foot branches nearly merged); just outside: an error.
  CHECK(try_equilibria(m, Vector2<S>(S(0), k.g2 * S(0.999))).ok());
  const Result<Equilibria<S>> beyond = try_equilibria(m, Vector2<S>(S(0), k.g2 * S(1.001)));
  REQUIRE(!beyond.ok());
  CHECK(beyond.error().code == Errc::out_of_range);
  CHECK(std::string(beyond.error().field) == "ankle_torque");
  CHECK(std::abs(beyond.error().max - static_cast<double>(k.g2)) < 1e-6);
  const Result<Equilibria<S>> knee = try_equilibria(m, Vector2<S>(k.g1 * S(1.01), S(0)));
  REQUIRE(!knee.ok());
  CHECK(std::string(knee.error().field) == "knee_torque");
  // Not finite: refused.
  CHECK(try_equilibria(m, Vector2<S>(std::numeric_limits<S>::quiet_NaN(), S(0))).error().code ==
        Errc::not_finite);
  // Exactly at the limit: one foot branch (cos = 1), so two equilibria, neither asymptotically
  // stable (the foot's stiffness vanishes).
  const Result<Equilibria<S>> edge = try_equilibria(m, Vector2<S>(k.g2, k.g2));
  REQUIRE(edge.ok());
  CHECK(edge.value().count == 2);
  CHECK(!edge.value().branch[0].stable);
}

TEST_CASE("Frictionless leg: no equilibrium is asymptotically stable", "[equilibria]") {
  ModelOptions<double> o;
  o.friction_knee = 0;
  o.friction_ankle = 0;
  const LegModeld m = make_leg_model<double>(Subject<double>{1.9, 90}, o);
  const Equilibria<double> eq = equilibria(m, Eigen::Vector2d(1.0, 0.5));
  REQUIRE(eq.count == 4);
  for (int i = 0; i < 4; ++i) CHECK(!eq.branch[static_cast<std::size_t>(i)].stable);
  // The hanging branch is a centre: purely imaginary eigenvalues.
  CHECK(eq.branch[0].eigenvalues.real().cwiseAbs().maxCoeff() < 1e-9);
}

TEST_CASE("Long damped simulations settle at the stable equilibrium",
          "[equilibria][simulation][slow]") {
  // From the hanging rest with a constant torque, RK4 for 120 s: the leg must end at rest on
  // try_stable_equilibrium, independently computed from G(q) = tau.
  const LegModeld m = test::paper_model<double>();
  auto f = [&m](double, const State<double>& x, const Eigen::Vector2d& u) noexcept {
    return state_derivative(m, x, u);
  };
  const Eigen::Vector2d torques[4] = {{0, 0}, {6, 0}, {0, 1.5}, {-4, 2.5}};
  for (const Eigen::Vector2d& tau : torques) {
    const State<double> x = rk4_integrate(f, 0.0, hanging_rest<double>(), tau, 2e-3, 60000);
    const Eigen::Vector2d q = try_stable_equilibrium(m, tau).value();
    INFO("tau " << tau.transpose() << ": end " << x.transpose() << ", equilibrium "
                << q.transpose());
    CHECK(std::abs(detail::wrap_angle(x(0) - q(0))) < 1e-6);
    CHECK(std::abs(detail::wrap_angle(x(2) - q(1))) < 1e-6);
    CHECK(std::abs(x(1)) < 1e-6);
    CHECK(std::abs(x(3)) < 1e-6);
  }
  // Beyond the limit torque the foot never settles: it keeps turning over.
  const double over = 1.05 * coefficients(m).g2;
  const State<double> x =
      rk4_integrate(f, 0.0, hanging_rest<double>(), Eigen::Vector2d(0, over), 2e-3, 60000);
  CHECK(std::abs(x(3)) > 0.1);
  CHECK(std::abs(x(2)) > 10.0);  // several turns of the ankle
}

TEST_CASE("The 3-link leg's static equilibria solve G(q) = tau, the stable branch first",
          "[linear][equilibria][chain]") {
  const LegChain<double, 3> c =
      try_make_leg_chain3(Subject<double>{1.75, 70.0}, ThreeLinkOptions<double>{}).value();
  const ThreeLinkCoefficients<double> k = coefficients(c);
  test::Sampler<double> rnd;
  for (int n = 0; n < 200; ++n) {
    // Torques inside the limits: tau3 in (-g3, g3), tau2 - tau3 in (-g2, g2), tau1 - tau2 in
    // (-g1, g1).
    const double t3 = rnd.uniform_double(-0.99, 0.99) * k.g3;
    const double t2 = t3 + rnd.uniform_double(-0.99, 0.99) * k.g2;
    const double t1 = t2 + rnd.uniform_double(-0.99, 0.99) * k.g1;
    const Eigen::Vector3d tau(t1, t2, t3);
    const Result<Equilibria<double, 3>> r = try_equilibria(c, tau);
    REQUIRE(r.ok());
    const Equilibria<double, 3>& eq = r.value();
    CHECK(eq.count == 8);
    int stable = 0;
    for (int i = 0; i < eq.count; ++i) {
      const Equilibrium<double, 3>& e = eq.branch[static_cast<std::size_t>(i)];
      // The generic chain's gravity (Newton-Euler's derivation, not the closed form used here).
      CHECK((gravity(c, e.angles) - tau).cwiseAbs().maxCoeff() <= 1e-9 * (1 + tau.norm()));
      stable += e.stable ? 1 : 0;
    }
    CHECK(stable == 1);
    CHECK(eq.branch[0].stable);
  }
  // At zero torque the first is the hanging rest.
  const Equilibria<double, 3> rest = try_equilibria(c, Eigen::Vector3d::Zero().eval()).value();
  CHECK((rest.branch[0].angles - Eigen::Vector3d(-kPi / 2, 0, 0)).norm() < 1e-12);
  // Beyond the limits: the torque that admits none, named.
  CHECK(std::string(try_equilibria(c, Eigen::Vector3d(0, 0, 1.01 * k.g3)).error().field) ==
        "ankle_torque");
  CHECK(std::string(try_equilibria(c, Eigen::Vector3d(0, 1.01 * k.g2, 0)).error().field) ==
        "knee_torque");
  CHECK(std::string(try_equilibria(c, Eigen::Vector3d(1.01 * k.g1, 0, 0)).error().field) ==
        "hip_torque");
}
