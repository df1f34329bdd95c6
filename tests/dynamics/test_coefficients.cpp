// The coefficient object: from a LegModel against the textbook two-link formulas (Spong,
// Hutchinson, Vidyasagar, "Robot Modeling and Control", 2nd ed., sec. 6.4), from the base
// parameters (round trip), and the rejection of base parameters no physical leg has.
#include <Eigen/LU>
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <string>

#include "exoleg/exoleg.hpp"
#include "support/test_support.hpp"

using namespace exoleg;
using exoleg::test::near;

TEMPLATE_TEST_CASE("Coefficients of a model give the textbook M, G and B", "[dynamics][coef]",
                   float, double) {
  using S = TestType;
  test::for_random_models<S>(500, [&](const LegModel<S>& m, test::Sampler<S>& rnd) {
    const DynamicsCoefficients<S> k = coefficients(m);
    const Vector2<S> q = rnd.angles();
    const Vector2<S> qd = rnd.speeds();
    const S m1 = m.shank.mass, m2 = m.foot.mass, L1 = m.shank.length;
    const S lc1 = m.shank.com, lc2 = m.foot.com, I1 = m.shank.inertia, I2 = m.foot.inertia;
    const S c2 = std::cos(q(1));
    // Spong eq. 6.83-6.85 (d11, d12, d22) and 6.87-6.88 (phi1, phi2).
    const S d11 = m1 * lc1 * lc1 + m2 * (L1 * L1 + lc2 * lc2 + S(2) * L1 * lc2 * c2) + I1 + I2;
    const S d12 = m2 * (lc2 * lc2 + L1 * lc2 * c2) + I2;
    const S d22 = m2 * lc2 * lc2 + I2;
    const S phi2 = m2 * lc2 * m.gravity * std::cos(q(0) + q(1));
    const S phi1 = (m1 * lc1 + m2 * L1) * m.gravity * std::cos(q(0)) + phi2;
    const Matrix2<S> M = mass_matrix(k, q);
    const S t = test::tol<S>();
    CHECK(near(M(0, 0), d11, t));
    CHECK(near(M(0, 1), d12, t));
    CHECK(near(M(1, 0), d12, t));
    CHECK(near(M(1, 1), d22, t));
    const Vector2<S> G = gravity(k, q);
    CHECK(near(G(0), phi1, t));
    CHECK(near(G(1), phi2, t));
    const Vector2<S> B = friction(k, qd);
    CHECK(B(0) == m.friction(0) * qd(0));
    CHECK(B(1) == m.friction(1) * qd(1));
    // The coefficient overloads and the LegModel wrappers are one computation.
    const Vector2<S> tau = rnd.torques();
    CHECK(forward_dynamics(k, q, qd, tau) == forward_dynamics(m, q, qd, tau));
    // The kernel's cos(t1 + t2) by the angle-sum identity agrees with the direct one.
    const Vector2<S> via_identity =
        forward_dynamics(k,
                         JointTrig<S>{std::cos(q(0)), std::sin(q(1)), c2,
                                      std::cos(q(0)) * c2 - std::sin(q(0)) * std::sin(q(1))},
                         qd, tau);
    const Vector2<S> direct = forward_dynamics(k, q, qd, tau);
    CHECK(near(via_identity(0), direct(0), S(10) * t));
    CHECK(near(via_identity(1), direct(1), S(10) * t));
  });
}

TEMPLATE_TEST_CASE("LegModel -> coefficients -> base parameters -> coefficients is exact",
                   "[dynamics][coef]", float, double) {
  using S = TestType;
  test::Sampler<S> rnd;
  for (int i = 0; i < 500; ++i) {
    const DynamicsCoefficients<S> k = coefficients(rnd.model());
    const BaseParameters<S> p = base_parameters(k);
    const Result<DynamicsCoefficients<S>> back = try_make_coefficients(p);
    REQUIRE(back.ok());
    const DynamicsCoefficients<S>& b = back.value();
    // k2 = 2 k4 (times two is exact), k3 = k5, h = k4: every coefficient bit for bit.
    CHECK(b.k1 == k.k1);
    CHECK(b.k2 == k.k2);
    CHECK(b.k3 == k.k3);
    CHECK(b.k4 == k.k4);
    CHECK(b.k5 == k.k5);
    CHECK(b.h == k.h);
    CHECK(b.g1 == k.g1);
    CHECK(b.g2 == k.g2);
    CHECK(b.b1 == k.b1);
    CHECK(b.b2 == k.b2);
  }
  // cast<float>() of double coefficients equals the coefficients of the cast model to float
  // rounding.
  const LegModel<double> md = test::paper_model<double>();
  const DynamicsCoefficients<float> kf = coefficients(md).template cast<float>();
  const DynamicsCoefficients<float> kf2 = coefficients(md.cast<float>());
  CHECK(near(kf.k1, kf2.k1, 1e-6f));
  CHECK(near(kf.g1, kf2.g1, 1e-6f));
  CHECK(kf.b2 == kf2.b2);
}

TEMPLATE_TEST_CASE("Base parameters no physical leg has are rejected, naming the parameter",
                   "[dynamics][coef]", float, double) {
  using S = TestType;
  const BaseParameters<S> good = base_parameters(coefficients(test::paper_model<S>()));
  REQUIRE(!validate(good));
  auto rejected = [&](BaseParameters<S> p, const char* field, Errc code) {
    const Result<DynamicsCoefficients<S>> r = try_make_coefficients(p);
    REQUIRE(!r.ok());
    CHECK(std::string(r.error().field) == field);
    CHECK(r.error().code == code);
    CHECK(to_string(r.error()).rfind(field, 0) == 0);  // the message starts with the name
  };
  BaseParameters<S> p = good;
  p.k1 = std::numeric_limits<S>::quiet_NaN();
  rejected(p, "k1", Errc::not_finite);
  p = good;
  p.k5 = S(0);
  rejected(p, "k5", Errc::out_of_range);
  p = good;
  p.k1 = good.k5 * S(0.9);  // M11 - M22 = k1 - k5 must be positive
  rejected(p, "k1", Errc::out_of_range);
  p = good;
  p.k4 = -good.k4;
  rejected(p, "k4", Errc::out_of_range);
  p = good;
  p.g2 = S(-1);
  rejected(p, "g2", Errc::out_of_range);
  p = good;
  p.b1 = S(-0.1);
  rejected(p, "b1", Errc::out_of_range);
  p = good;
  p.b2 = std::numeric_limits<S>::infinity();
  rejected(p, "b2", Errc::not_finite);

  // The bound on k4 is where M stops being positive definite at theta2 = 0 or pi: just above
  // it det M(t2) <= 0 there (the rejection is physical), just below it M is positive definite
  // at every theta2.
  const S k4_max = std::sqrt(good.k5 * (good.k1 - good.k5));
  p = good;
  p.k4 = k4_max * S(1.001);
  rejected(p, "k4", Errc::out_of_range);
  const DynamicsCoefficients<S> bad = make_coefficients_unchecked(p);
  CHECK(mass_matrix_cos(bad, S(1)).determinant() <= S(0));
  CHECK(mass_matrix_cos(bad, S(-1)).determinant() <= S(0));
  p.k4 = k4_max * S(0.999);
  const Result<DynamicsCoefficients<S>> edge = try_make_coefficients(p);
  REQUIRE(edge.ok());
  for (int i = 0; i <= 64; ++i) {
    const S c = std::cos(S(kTwoPi) * S(i) / S(64));
    const Matrix2<S> M = mass_matrix_cos(edge.value(), c);
    CHECK(M(1, 1) > S(0));
    CHECK(M.determinant() > S(0));
  }
#if EXOLEG_HAS_EXCEPTIONS
  p.k5 = S(-1);
  CHECK_THROWS_AS(make_coefficients(p), InvalidInput);
#endif
}
