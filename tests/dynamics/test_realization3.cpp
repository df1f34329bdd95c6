// try_realize3 and try_realize3_on_masses (dynamics/realization.hpp): the 3-link LegChain of
// identified parameters (K1, K2, K3, h2, h3, h23, g1, g2, g3, b) on a prior's masses, or on the
// nearest masses that have one. Checked against the forward map coefficients(chain): the
// realized chain's parameters are the given ones, a chain's own parameters on its own masses
// give the chain back, and every way a theta can fail is an Error naming it.
#include <catch2/catch.hpp>
#include <cmath>
#include <string>

#include "exoleg/exoleg.hpp"
#include "support/test_support.hpp"

using namespace exoleg;

namespace {

template <class S>
constexpr S tol3() {
  return std::is_same_v<S, float> ? S(5e-5) : S(1e-12);
}

/// Each of the nine inertial and gravity constants relative to itself; the friction exactly.
template <class S>
void check_parameters(const ThreeLinkCoefficients<S>& got, const ThreeLinkCoefficients<S>& want,
                      S tol) {
  const S a[9] = {got.K1, got.K2, got.K3, got.h2, got.h3, got.h23, got.g1, got.g2, got.g3};
  const S b[9] = {want.K1, want.K2, want.K3, want.h2, want.h3, want.h23, want.g1, want.g2, want.g3};
  for (int i = 0; i < 9; ++i) {
    INFO("constant " << i << ": " << a[i] << " vs " << b[i]);
    CHECK(std::abs(a[i] - b[i]) <= tol * std::abs(b[i]));
  }
  CHECK(got.b == want.b);
}

LegChain<double, 3> chain_of(double height, double mass) {
  return make_leg_chain3_unchecked(Subject<double>{height, mass}, ThreeLinkOptions<double>{});
}

}  // namespace

TEMPLATE_TEST_CASE("A chain's parameters realized on its own masses give the chain back",
                   "[dynamics][realization][three_link]", float, double) {
  using S = TestType;
  test::Sampler<S> rnd;
  for (int n = 0; n < 500; ++n) {
    const LegChain<S, 3> c = rnd.chain3();
    const Result<LegChain<S, 3>> r = try_realize3_on_masses(coefficients(c), c);
    REQUIRE(r.ok());
    for (std::size_t i = 0; i < 3; ++i) {
      const Link<S>& a = r.value().links[i];
      const Link<S>& b = c.links[i];
      // Lengths and centres of mass relative to the length; inertias relative to J = I + m d^2
      // (I is J's difference, with J's rounding).
      CHECK(std::abs(a.length - b.length) <= S(10) * tol3<S>() * b.length);
      CHECK(std::abs(a.com - b.com) <= S(10) * tol3<S>() * b.length);
      CHECK(a.mass == b.mass);
      CHECK(std::abs(a.inertia - b.inertia) <=
            S(100) * tol3<S>() * (b.inertia + b.mass * b.com * b.com + b.mass * b.length * b.length));
    }
    CHECK(r.value().friction == c.friction);
    CHECK(r.value().torque_limit == c.torque_limit);
    CHECK(r.value().gravity == c.gravity);
  }
}

TEST_CASE("Another leg's parameters are realized on the prior's masses or the nearest ones",
          "[dynamics][realization][three_link]") {
  test::Sampler<double> rnd;
  int realized = 0;
  for (int n = 0; n < 500; ++n) {
    const LegChain<double, 3> truth = rnd.chain3();
    LegChain<double, 3> prior = rnd.chain3();
    prior.gravity = truth.gravity;
    const ThreeLinkCoefficients<double> k = coefficients(truth);
    const Result<LegChain<double, 3>> r = try_realize3(k, prior);
    if (!r.ok()) {
      // A prior whose foot is too short for the truth's foot: no mass serves.
      const std::string f = r.error().field;
      CHECK((f == "foot.mass" || f == "shank.mass" || f == "foot.com" || f == "thigh.com" ||
             f == "shank.com" || f == "foot.inertia" || f == "shank.inertia" ||
             f == "thigh.inertia"));
      continue;
    }
    ++realized;
    // Whatever the masses, the dynamics are the truth's: its 12 parameters.
    check_parameters(coefficients(r.value()), k, 1e-10);
    CHECK(r.value().links[2].length == prior.links[2].length);
    const Eigen::Vector3d q = rnd.vector3(-kPi, kPi), qd = rnd.vector3(-10, 10),
                          tau = rnd.vector3(-15, 15);
    const Eigen::Vector3d a = forward_dynamics(truth, q, qd, tau);
    CHECK((forward_dynamics(r.value(), q, qd, tau) - a).norm() <= 1e-8 * (1 + a.norm()));
  }
  // Random pairs of subjects from 0.5 m to 2.5 m, 5 to 300 kg: most are realized.
  CHECK(realized > 400);
  // The identification case: a 1.90 m, 90 kg leg on the 1.75 m, 70 kg prior.
  const Result<LegChain<double, 3>> big = try_realize3(coefficients(chain_of(1.90, 90)),
                                                       chain_of(1.75, 70));
  REQUIRE(big.ok());
  check_parameters(coefficients(big.value()), coefficients(chain_of(1.90, 90)), 1e-12);
}

TEST_CASE("3-link parameters without a chain are refused, each by name",
          "[dynamics][realization][three_link]") {
  const LegChain<double, 3> prior = chain_of(1.75, 70);
  const ThreeLinkCoefficients<double> k = coefficients(prior);
  auto field_of = [&](const ThreeLinkCoefficients<double>& t) {
    const Result<LegChain<double, 3>> r = try_realize3(t, prior);
    return r.ok() ? std::string() : std::string(r.error().field);
  };
  CHECK(field_of(k).empty());
  ThreeLinkCoefficients<double> t = k;
  t.K3 = 0;
  CHECK(field_of(t) == "K3");
  t = k;
  t.K2 = k.K3;
  CHECK(field_of(t) == "K2");
  t = k;
  t.K1 = 0.5 * k.K2;
  CHECK(field_of(t) == "K1");
  t = k;
  t.g2 = std::nan("");
  CHECK(try_realize3(t, prior).error().code == Errc::not_finite);
  t = k;
  t.g3 = 0;
  CHECK(field_of(t) == "g3");
  t = k;
  t.b(1) = -0.1;
  CHECK(field_of(t) == "friction");
  CHECK(try_realize3(t, prior).error().index == 1);
  // The thigh's two lengths 10 % apart: refused, the mismatch the value.
  t = k;
  t.h23 = 1.10 * k.h23;
  const Result<LegChain<double, 3>> far = try_realize3(t, prior);
  REQUIRE_FALSE(far.ok());
  CHECK(std::string(far.error().field) == "h23");
  CHECK(far.error().value > 0.04);
  CHECK(far.error().max == kMaxRealizationMismatch);
  // 1 % apart: realized, h2 and h23 each within 1 % and every other constant exact.
  t.h23 = 1.01 * k.h23;
  const Result<LegChain<double, 3>> near = try_realize3(t, prior);
  REQUIRE(near.ok());
  const ThreeLinkCoefficients<double> back = coefficients(near.value());
  CHECK(std::abs(back.h23 / t.h23 - 1) < 0.01);
  CHECK(std::abs(back.h2 / t.h2 - 1) < 0.01);
  for (const auto& [a, b] : {std::pair{back.K1, t.K1}, {back.K2, t.K2}, {back.K3, t.K3},
                             {back.h3, t.h3}, {back.g1, t.g1}, {back.g2, t.g2}, {back.g3, t.g3}}) {
    CHECK(std::abs(a - b) <= 1e-12 * std::abs(b));
  }
  // A foot twice as heavy as any foot of the prior's length can carry: no foot mass serves.
  t = k;
  t.g3 = 40 * k.g3;
  t.h3 = 40 * k.h3;
  t.h23 = 40 * k.h23;
  const std::string heavy = field_of(t);
  CHECK((heavy == "foot.mass" || heavy == "shank.mass"));
  CHECK(realization3_formula(heavy) != nullptr);
  CHECK(realization3_formula("K1") == nullptr);
}
