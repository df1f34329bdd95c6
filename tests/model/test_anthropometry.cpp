// Subject -> segment parameters: the paper's Table 1 and eq. 4-5, and input validation.
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>

#include "exoleg/exoleg.hpp"
#include "support/test_support.hpp"

using namespace exoleg;

TEMPLATE_TEST_CASE("Table 1 and eq. 4 for the paper's test-1 subject", "[anthropometry]", float,
                   double) {
  using S = TestType;
  const Anthropometry<S> a = anthropometry(Subject<S>{S(1.90), S(90)});
  // Eq. 4 (Winter sec. 4.1): rho = 1000 (0.69 + 0.9 * 1.90 / 90^(1/3)); docs/model.md: 1071.58.
  CHECK(a.density == Approx(1071.58).epsilon(5e-6));
  // Table 1 lengths: 0.246 H and 0.152 H; thigh 0.245 H.
  CHECK(a.shank.length == Approx(0.4674).epsilon(1e-6));
  CHECK(a.foot.length == Approx(0.2888).epsilon(1e-6));
  CHECK(a.thigh.length == Approx(0.4655).epsilon(1e-6));
  // Table 1 masses (0.0465, 0.0145, 0.1 of MT) and the section 3.1 hardware.
  CHECK(a.shank.segment_mass == Approx(4.185).epsilon(1e-6));
  CHECK(a.foot.segment_mass == Approx(1.305).epsilon(1e-6));
  CHECK(a.thigh.mass == Approx(9.0).epsilon(1e-6));
  CHECK(a.shank.mass == Approx(4.315).epsilon(1e-6));
  CHECK(a.foot.mass == Approx(2.005).epsilon(1e-6));
  // Radius ratios of Table 1.
  CHECK(a.shank.radius_proximal / a.shank.radius_distal == Approx(1.54));
  CHECK(a.thigh.radius_proximal / a.thigh.radius_distal == Approx(1.53));
  CHECK(a.foot.radius_proximal == Approx(0.5 * 0.039 * 1.90));
  CHECK(a.foot.radius_distal / a.foot.radius_proximal == Approx(0.77));
  CHECK(a.shank.com == Approx(a.shank.length / 2));
}

TEMPLATE_TEST_CASE("The cone radii give back the segment mass (eq. 2-3)", "[anthropometry]", float,
                   double) {
  using S = TestType;
  test::Sampler<S> rnd;
  for (int i = 0; i < 200; ++i) {
    const Subject<S> s{rnd.uniform(0.5, 2.5), rnd.uniform(5, 300)};
    const Anthropometry<S> a = anthropometry(s);
    // Frustum volume pi h (R^2 + R r + r^2) / 3 times the density is the segment mass.
    auto mass_of = [&](S h, S R, S r) {
      return a.density * S(kPi) * h * (R * R + R * r + r * r) / S(3);
    };
    CHECK(mass_of(a.shank.length, a.shank.radius_proximal, a.shank.radius_distal) ==
          Approx(a.shank.segment_mass).epsilon(1e-5));
    CHECK(mass_of(a.thigh.length, a.thigh.radius_proximal, a.thigh.radius_distal) ==
          Approx(a.thigh.mass).epsilon(1e-5));
  }
}

TEST_CASE("Eq. 5 against the cylinder and against numerical integration", "[anthropometry]") {
  // a = r/R = 1 is a solid cylinder of radius R: I = m (R^2/4 + h^2/12) (any mechanics text),
  // with R from m = rho pi R^2 h.
  const double m = 3.0, rho = 1050.0, h = 0.4;
  const double R = std::sqrt(m / (rho * kPi * h));
  CHECK(cone_inertia(m, rho, h, 1.0) == Approx(m * (R * R / 4 + h * h / 12)).epsilon(1e-12));

  // A frustum with a = 0.6: integrate thin discs dI = dm (r(z)^2/4 + (z - zc)^2) numerically.
  const double a = 0.6;
  const double Rr = std::sqrt(3 * m / (rho * kPi * h * (1 + a + a * a)));  // proximal radius
  const int n = 200000;
  double mass = 0, first = 0;
  for (int i = 0; i < n; ++i) {
    const double z = (i + 0.5) * h / n;
    const double r = Rr * (1 - (1 - a) * z / h);
    const double dm = rho * kPi * r * r * h / n;
    mass += dm;
    first += dm * z;
  }
  const double zc = first / mass;
  double inertia = 0;
  for (int i = 0; i < n; ++i) {
    const double z = (i + 0.5) * h / n;
    const double r = Rr * (1 - (1 - a) * z / h);
    const double dm = rho * kPi * r * r * h / n;
    inertia += dm * (r * r / 4 + (z - zc) * (z - zc));
  }
  CHECK(mass == Approx(m).epsilon(1e-8));
  CHECK(cone_inertia(m, rho, h, a) == Approx(inertia).epsilon(1e-7));
}

TEST_CASE("Invalid subjects are rejected with the field, value and allowed range",
          "[anthropometry][validation]") {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  struct Case {
    double height, mass;
    const char* field;
    Errc code;
  };
  const Case cases[] = {
      {0.49, 70, "height", Errc::out_of_range}, {2.51, 70, "height", Errc::out_of_range},
      {0.0, 70, "height", Errc::out_of_range},  {-1.7, 70, "height", Errc::out_of_range},
      {nan, 70, "height", Errc::not_finite},    {inf, 70, "height", Errc::not_finite},
      {1.7, 4.9, "mass", Errc::out_of_range},   {1.7, 301, "mass", Errc::out_of_range},
      {1.7, -65, "mass", Errc::out_of_range},   {1.7, nan, "mass", Errc::not_finite},
      {1.7, -inf, "mass", Errc::not_finite},
  };
  for (const Case& c : cases) {
    const Result<Anthropometry<double>> r = try_anthropometry(Subject<double>{c.height, c.mass});
    REQUIRE_FALSE(r.ok());
    CHECK(std::string(r.error().field) == c.field);
    CHECK(r.error().code == c.code);
    const std::string msg = to_string(r.error());
    CHECK_THAT(msg, Catch::Contains(c.field));
    CHECK_THAT(msg, Catch::Contains("allowed"));
    CHECK_THROWS_AS(anthropometry(Subject<double>{c.height, c.mass}), InvalidInput);
    CHECK_THROWS_AS(make_leg_model(Subject<double>{c.height, c.mass}), InvalidInput);
  }
  // Message names the value and range.
  CHECK(to_string(try_anthropometry(Subject<double>{3.0, 70}).error()) ==
        "height = 3 m is out of range; allowed: [0.5, 2.5] m");
  // The edges of the range are accepted (children and very large adults).
  CHECK(try_anthropometry(Subject<double>{0.5, 5}).ok());
  CHECK(try_anthropometry(Subject<double>{2.5, 300}).ok());
}

TEST_CASE("Invalid model options are rejected", "[leg_model][validation]") {
  const Subject<double> s{1.7, 65};
  auto rejects = [&](ModelOptions<double> o, const char* field) {
    const Result<LegModeld> r = try_make_leg_model(s, o);
    REQUIRE_FALSE(r.ok());
    CHECK(std::string(r.error().field) == field);
  };
  ModelOptions<double> o;
  o.hardware.shank_mass = -0.1;
  rejects(o, "exo_mass_shank");
  o = {};
  o.hardware.foot_mass = std::numeric_limits<double>::quiet_NaN();
  rejects(o, "exo_mass_foot");
  o = {};
  o.friction_knee = -0.3;
  rejects(o, "friction_knee");
  o = {};
  o.friction_ankle = 1e3;
  rejects(o, "friction_ankle");
  o = {};
  o.gravity = -9.8;
  rejects(o, "gravity");
  o = {};
  o.torque_limit_knee = 0;
  rejects(o, "torque_limit_knee");
  o = {};
  o.torque_limit_ankle = std::numeric_limits<double>::infinity();
  rejects(o, "torque_limit_ankle");
  // A bare leg (no hardware, no friction, no gravity) is a valid model.
  o = {};
  o.hardware = {0.0, 0.0};
  o.friction_knee = o.friction_ankle = 0;
  o.gravity = 0;
  CHECK(try_make_leg_model(s, o).ok());
}

TEST_CASE("cast<float>() keeps the model", "[leg_model]") {
  const LegModeld m = make_leg_model(Subject<double>{1.9, 90});
  const LegModelf f = m.cast<float>();
  CHECK(f.shank.inertia == Approx(m.shank.inertia).epsilon(1e-6));
  CHECK(f.foot.mass == Approx(m.foot.mass).epsilon(1e-6));
  CHECK(f.friction(1) == Approx(m.friction(1)));
  CHECK(f.torque_limit(0) == Approx(15.0));
  CHECK_FALSE(validate(f));
  CHECK_FALSE(validate(m));
}
