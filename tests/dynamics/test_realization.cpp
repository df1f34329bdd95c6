// try_realize and try_realize_on_masses (dynamics/realization.hpp): the LegModel of identified
// base parameters on a prior's masses, or on the nearest masses that have one. Checked against the forward map coefficients(): the realized model's
// coefficients are the given theta, and realizing the coefficients of a model on its own masses
// gives the model back; every way theta can fail to have a physical leg is an Error naming it.
#include <catch2/catch.hpp>
#include <cmath>
#include <string>

#include "exoleg/exoleg.hpp"
#include "support/test_support.hpp"

using namespace exoleg;

namespace {

/// Relative tolerance for one round trip of a few arithmetic operations (and one cancellation
/// in I1 = k1 - k5 - ..., whose error is relative to k1).
template <class S>
constexpr S round_trip_tol() {
  return std::is_same_v<S, float> ? S(2e-5) : S(1e-12);
}

template <class S>
bool rel_near(S a, S b, S tolerance, S scale) {
  return std::abs(a - b) <= tolerance * scale;
}

template <class S>
void check_theta(const BaseParameters<S>& got, const BaseParameters<S>& want) {
  const S t = round_trip_tol<S>();
  // Each coefficient relative to itself; k4 (a product) and g1 within the scale of k1, g1.
  CHECK(rel_near(got.k1, want.k1, t, std::abs(want.k1)));
  CHECK(rel_near(got.k4, want.k4, t, std::abs(want.k4)));
  CHECK(rel_near(got.k5, want.k5, t, std::abs(want.k5)));
  CHECK(rel_near(got.g1, want.g1, t, std::abs(want.g1)));
  CHECK(rel_near(got.g2, want.g2, t, std::abs(want.g2)));
  CHECK(got.b1 == want.b1);
  CHECK(got.b2 == want.b2);
}

/// A leg with the masses, foot length, gravity and limits of `prior` but other geometry and
/// inertias (each within +-30 %) and other friction: what an identification could find.
template <class S>
LegModel<S> other_leg(const LegModel<S>& prior, test::Sampler<S>& rnd) {
  LegModel<S> m = prior;
  m.shank.length *= rnd.uniform(0.7, 1.3);
  m.shank.com = std::min(m.shank.length, prior.shank.com * rnd.uniform(0.7, 1.3));
  m.shank.inertia *= rnd.uniform(0.7, 1.3);
  m.foot.com = std::min(m.foot.length, prior.foot.com * rnd.uniform(0.7, 1.3));
  m.foot.inertia *= rnd.uniform(0.7, 1.3);
  m.friction << rnd.uniform(0, 2), rnd.uniform(0, 2);
  return m;
}

template <class S>
std::string field_of(const Result<LegModel<S>>& r) {
  return r.ok() ? std::string("(accepted)") : std::string(r.error().field);
}

}  // namespace

TEMPLATE_TEST_CASE("try_realize: the realized leg's coefficients are the given theta",
                   "[dynamics][realize]", float, double) {
  using S = TestType;
  test::Sampler<S> rnd;
  int realized = 0;
  for (int i = 0; i < 300; ++i) {
    const LegModel<S> prior = rnd.model();
    const LegModel<S> truth = other_leg(prior, rnd);
    const BaseParameters<S> theta = base_parameters(coefficients(truth));
    const Result<LegModel<S>> r = try_realize(theta, prior);
    INFO("case " << i << ": " << field_of(r));
    REQUIRE(r.ok());
    check_theta(base_parameters(coefficients(r.value())), theta);
    // The inverse of the forward map: the same masses give back the same leg.
    const LegModel<S>& m = r.value();
    const S t = S(10) * round_trip_tol<S>();
    const S k1 = theta.k1;  // I1 comes from a difference of terms of size k1
    CHECK(rel_near(m.shank.length, truth.shank.length, t, truth.shank.length));
    CHECK(rel_near(m.shank.com, truth.shank.com, t, truth.shank.length));
    CHECK(rel_near(m.shank.inertia, truth.shank.inertia, t, k1));
    CHECK(rel_near(m.foot.com, truth.foot.com, t, truth.foot.length));
    CHECK(rel_near(m.foot.inertia, truth.foot.inertia, t, theta.k5));
    CHECK(m.shank.mass == prior.shank.mass);
    CHECK(m.foot.mass == prior.foot.mass);
    CHECK(m.foot.length == prior.foot.length);
    CHECK(m.gravity == prior.gravity);
    CHECK(m.torque_limit == prior.torque_limit);
    ++realized;
  }
  CHECK(realized == 300);
}

TEMPLATE_TEST_CASE("try_realize: independent +-30 % changes of theta realize exactly, on the "
                   "prior's masses where they serve and on other masses where not",
                   "[dynamics][realize]", float, double) {
  using S = TestType;
  test::Sampler<S> rnd;
  int on_prior = 0, on_other = 0, rejected = 0;
  for (int i = 0; i < 500; ++i) {
    const LegModel<S> prior = rnd.model();
    BaseParameters<S> theta = base_parameters(coefficients(prior));
    theta.k1 *= rnd.uniform(0.7, 1.3);
    theta.k4 *= rnd.uniform(0.7, 1.3);
    theta.k5 *= rnd.uniform(0.7, 1.3);
    theta.g1 *= rnd.uniform(0.7, 1.3);
    theta.g2 *= rnd.uniform(0.7, 1.3);
    if (validate(theta)) continue;
    const Result<LegModel<S>> strict = try_realize_on_masses(theta, prior);
    const Result<LegModel<S>> r = try_realize(theta, prior);
    INFO("case " << i << ": on the masses " << field_of(strict) << ", chosen " << field_of(r));
    if (strict.ok()) {
      ++on_prior;
      REQUIRE(r.ok());  // the prior's masses serve: they are kept
      CHECK(r.value().shank.mass == prior.shank.mass);
      CHECK(r.value().foot.mass == prior.foot.mass);
      check_theta(base_parameters(coefficients(r.value())), theta);
      continue;
    }
    // On the prior's masses: an Error naming the link quantity that has no physical value.
    const std::string f = strict.error().field;
    CHECK(strict.error().code == Errc::out_of_range);
    CHECK((f.rfind("shank.", 0) == 0 || f.rfind("foot.", 0) == 0));
    if (r.ok()) {
      ++on_other;
      CHECK(!validate(r.value()));
      check_theta(base_parameters(coefficients(r.value())), theta);
      CHECK((r.value().shank.mass != prior.shank.mass || r.value().foot.mass != prior.foot.mass));
      CHECK(r.value().foot.length == prior.foot.length);
      // The chosen masses realize theta on their own (the realization is a fixed point).
      const Result<LegModel<S>> again = try_realize_on_masses(theta, r.value());
      REQUIRE(again.ok());
      CHECK(again.value().shank.inertia == r.value().shank.inertia);
    } else {
      ++rejected;
      CHECK(std::string(r.error().field).rfind("foot.mass", 0) == 0);
    }
  }
  // Each branch occurs in this neighbourhood (a test of one branch alone could not fail on a
  // realization that takes the other every time).
  CHECK(on_prior > 50);
  CHECK(on_other > 10);
  INFO("rejected on every mass: " << rejected);
  CHECK(rejected < on_other);
}

TEMPLATE_TEST_CASE("try_realize: a heavier leg than the prior's realizes on heavier masses",
                   "[dynamics][realize]", float, double) {
  using S = TestType;
  // The 1.90 m, 90 kg subject's leg identified against the 1.75 m, 70 kg prior (the session
  // of tests/cli/test_cli_coefficients.cpp): on the prior's masses I1 < 0.
  const LegModel<S> heavy = make_leg_model(Subject<S>{S(1.90), S(90)});
  const LegModel<S> prior = make_leg_model(Subject<S>{S(1.75), S(70)});
  const BaseParameters<S> theta = base_parameters(coefficients(heavy));
  REQUIRE_FALSE(try_realize_on_masses(theta, prior).ok());
  const Result<LegModel<S>> r = try_realize(theta, prior);
  INFO(field_of(r));
  REQUIRE(r.ok());
  check_theta(base_parameters(coefficients(r.value())), theta);
  CHECK(r.value().shank.mass > prior.shank.mass);  // the shank's k1 needs more mass
  CHECK(r.value().foot.length == prior.foot.length);
}

TEMPLATE_TEST_CASE("try_realize_on_masses: each impossible theta or prior is an Error naming it, "
                   "try_realize finds other masses or says that none exist",
                   "[dynamics][realize]", float, double) {
  using S = TestType;
  const LegModel<S> prior = test::paper_model<S>();
  const BaseParameters<S> base = base_parameters(coefficients(prior));
  const S m1 = prior.shank.mass, m2 = prior.foot.mass, g = prior.gravity;
  const S L1 = prior.shank.length, lc1 = prior.shank.com, lc2 = prior.foot.com;
  // On the prior's masses the Error names `prefix`; with chosen masses (try_realize) the result
  // names `chosen`, or "(accepted)" when other masses realize theta exactly.
  auto expect = [&](const BaseParameters<S>& theta, const std::string& prefix,
                    const LegModel<S>& p, const std::string& chosen) {
    const Result<LegModel<S>> r = try_realize_on_masses(theta, p);
    INFO(field_of(r));
    REQUIRE_FALSE(r.ok());
    CHECK(std::string(r.error().field) == prefix);  // the quantity's name, no formula
    // The formula of a realization's quantity (not of validate(theta)'s k5) starts with it.
    const char* formula = realization_formula(r.error().field);
    CHECK((formula != nullptr) == (prefix != "k5"));
    if (formula != nullptr) CHECK(std::string(formula).rfind(prefix + " ", 0) == 0);
    const Result<LegModel<S>> c = try_realize(theta, p);
    INFO("chosen masses: " << field_of(c));
    CHECK(field_of(c).rfind(chosen, 0) == 0);
    if (c.ok()) check_theta(base_parameters(coefficients(c.value())), theta);
  };
  // Each case passes validate(theta) (checked), so that the failure is the realization's.
  auto physical = [](const BaseParameters<S>& t) {
    REQUIRE_FALSE(validate(t));
    return t;
  };
  BaseParameters<S> t = base;
  t.g2 = 0;  // no foot moment: L1 = g k4 / g2 undetermined
  expect(physical(t), "g2", prior, "g2");
  t = base;
  t.k5 = S(0.8) * m2 * lc2 * lc2;  // the foot's inertia would be negative
  expect(physical(t), "foot.inertia", prior, "(accepted)");
  t = base;
  t.g1 = S(0.5) * m2 * L1 * g;  // the shank's centre of mass above the knee (with the foot's
  // centre of mass at mid-length this is the edge of the mass interval: either outcome)
  expect(physical(t), "shank.com", prior, "");
  t.g1 = S(0.3) * m2 * L1 * g;  // ... so far that no foot mass leaves the shank a mass
  expect(physical(t), "shank.com", prior, "foot.mass");
  t = base;
  t.g1 = (m1 * S(1.2) * L1 + m2 * L1) * g;  // ... or below the ankle
  expect(physical(t), "shank.com", prior, "(accepted)");
  t = base;
  t.k1 = base.k5 + m1 * lc1 * lc1 + m2 * L1 * L1 - S(0.01);  // the shank's inertia negative
  expect(physical(t), "shank.inertia", prior, "(accepted)");
  t = base;
  t.g2 = m2 * S(1.2) * prior.foot.length * g;  // the foot's centre of mass past its toe
  expect(physical(t), "foot.com", prior, "(accepted)");
  t = base;
  t.k5 = S(-0.1);  // not a leg at all: validate(theta)'s error
  expect(t, "k5", prior, "k5");
  LegModel<S> weightless = prior;
  weightless.gravity = 0;
  expect(base, "gravity", weightless, "gravity");
  LegModel<S> broken = prior;
  broken.foot.mass = 0;
  expect(base, "foot.mass", broken, "foot.mass");
#if EXOLEG_HAS_EXCEPTIONS
  t = base;
  t.g2 = 0;
  CHECK_THROWS_AS(realize(t, prior), InvalidInput);
  CHECK_NOTHROW(realize(base, prior));
#endif
}
