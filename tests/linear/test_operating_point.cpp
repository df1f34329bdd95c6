// try_linearize at an OperatingPoint (linear/operating_point.hpp), the one entry point of
// `exoleg linearize` and Python's exoleg.linearize, against the functions it chooses between.
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <string>

#include "exoleg/linear/operating_point.hpp"

using namespace exoleg;

TEMPLATE_TEST_CASE("try_linearize takes each operating point to its linearization", "[linear]",
                   float, double) {
  using S = TestType;
  const LegModel<S> m = make_leg_model(Subject<double>{1.8, 80}).template cast<S>();
  OperatingPoint<S> p;
  p.state = State<S>(S(-1.2), S(0.5), S(0.3), S(-0.2));
  p.torque = Vector2<S>(S(2), S(0.5));
  const auto at_state = try_linearize<4>(m, p);
  REQUIRE(at_state.ok());
  CHECK(at_state.value().A == linearize<4>(m, p.state, p.torque).A);

  p.kind = OperatingPointKind::equilibrium;
  const auto at_eq = try_linearize<2>(m, p);
  REQUIRE(at_eq.ok());
  const Vector2<S> q = try_stable_equilibrium(m, p.torque).value();
  CHECK(at_eq.value().x0 == make_state<S>(q, Vector2<S>::Zero()));
  // An equilibrium: f(x0, u0) = 0 to the scalar's round-off (G ~ 15 N m over M22 ~ 0.05 kg m^2).
  CHECK(at_eq.value().xdot0.norm() < S(1000) * std::numeric_limits<S>::epsilon());

  p.kind = OperatingPointKind::paper_style;
  const auto paper = try_linearize<2>(m, p);
  REQUIRE(paper.ok());
  CHECK(paper.value().A == paper_style_state_space<2>(m).A);
  p.paper_m11 = S(1.0839);
  const auto printed = try_linearize<2>(m, p);
  REQUIRE(printed.ok());
  CHECK(printed.value().B(1, 0) == S(1) / S(1.0839));
}

TEST_CASE("try_linearize names what it rejects", "[linear]") {
  const LegModeld m = make_leg_model(Subject<double>{1.8, 80});
  OperatingPoint<double> p;
  p.state(2) = std::nan("");
  CHECK(std::string(try_linearize<2>(m, p).error().field) == "state");
  p = OperatingPoint<double>{};
  p.kind = OperatingPointKind::equilibrium;
  p.torque = Vector2<double>(0, 50);  // beyond m2 lc2 g: the foot turns over
  const Error e = try_linearize<2>(m, p).error();
  CHECK(std::string(e.field) == "ankle_torque");
  CHECK(e.code == Errc::out_of_range);
  p = OperatingPoint<double>{};
  p.kind = OperatingPointKind::paper_style;
  p.paper_m11 = 0;
  CHECK(std::string(try_linearize<2>(m, p).error().field) == "paper_m11");
}

TEMPLATE_TEST_CASE("try_linearize of the 3-link leg at a state and at an equilibrium",
                   "[linear][three_link]", float, double) {
  using S = TestType;
  const LegChain<S, 3> c =
      try_make_leg_chain3(Subject<double>{1.8, 80}).value().template cast<S>();
  OperatingPoint<S, 3> p;
  CHECK(p.state == chain_hanging_rest<S, 3>());
  p.state << S(-1.2), S(0.5), S(0.3), S(-0.2), S(0.1), S(0);
  p.torque << S(5), S(2), S(0.5);
  const auto at_state = try_linearize<6>(c, p);
  REQUIRE(at_state.ok());
  CHECK(at_state.value().A == linearize<6>(c, p.state, p.torque).A);

  p.kind = OperatingPointKind::equilibrium;
  const auto at_eq = try_linearize<3>(c, p);
  REQUIRE(at_eq.ok());
  // The point is try_equilibria's first (stable) branch, at rest, and an equilibrium:
  // f(x0, u0) = 0 to round-off (G ~ 100 N m over the foot's ~0.01 kg m^2).
  const Equilibria<S, 3> all = try_equilibria(c, p.torque).value();
  CHECK(all.branch[0].stable);
  const JointVector<S, 3> q = angles(at_eq.value().x0);
  CHECK((q - all.branch[0].angles).cwiseAbs().maxCoeff() <=
        S(100) * std::numeric_limits<S>::epsilon());
  CHECK(velocities(at_eq.value().x0).isZero());
  CHECK(at_eq.value().xdot0.norm() < S(1e5) * std::numeric_limits<S>::epsilon());
  CHECK((gravity(c, q) - p.torque).norm() <= S(1000) * std::numeric_limits<S>::epsilon());

  p.torque(0) = S(500);  // beyond the thigh's g1 + tau2: it turns over
  const Error hip = try_linearize<3>(c, p).error();
  CHECK(std::string(hip.field) == "hip_torque");
  CHECK(hip.code == Errc::out_of_range);
  p.kind = OperatingPointKind::paper_style;
  CHECK(try_linearize<3>(c, p).error().code == Errc::unsupported);
  p = OperatingPoint<S, 3>{};
  p.state(5) = std::numeric_limits<S>::quiet_NaN();
  CHECK(std::string(try_linearize<3>(c, p).error().field) == "state");
}
