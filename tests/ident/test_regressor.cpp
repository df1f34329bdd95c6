// The regressor checked against the dynamics: Y theta equals the inverse dynamics, and Y's
// columns are the derivatives of the inverse dynamics with respect to theta (Eigen AutoDiff on
// coefficients built from the base parameters, and central finite differences).
#include <Eigen/Core>
// AutoDiff needs Eigen/Core first.
#include <catch2/catch.hpp>
#include <cmath>
#include <unsupported/Eigen/AutoDiff>

#include "exoleg/exoleg.hpp"
#include "exoleg/ident/regressor.hpp"
#include "support/test_support.hpp"

using namespace exoleg;
using exoleg::test::near;

TEMPLATE_TEST_CASE("Y(q, qd, qdd) theta equals the inverse dynamics", "[ident][regressor]", float,
                   double) {
  using S = TestType;
  // Machine precision: a few rounding errors of the largest term.
  const S tol = std::is_same_v<S, float> ? S(2e-6) : S(5e-15);
  test::for_random_models<S>(1000, [&](const LegModel<S>& m, test::Sampler<S>& rnd) {
    const DynamicsCoefficients<S> k = coefficients(m);
    const Vector2<S> q = rnd.angles(), qd = rnd.speeds(), qdd = rnd.speeds() * S(10);
    const Vector2<S> tau = inverse_dynamics(k, q, qd, qdd);
    const ident::Regressor<S, 7> Y = ident::regressor<S>(q, qd, qdd);
    const ident::ParameterVector<S, 7> theta = ident::parameter_vector<S>(base_parameters(k));
    const Vector2<S> y = Y * theta;
    // Scale: the sum of the terms' magnitudes.
    const Vector2<S> scale = Y.cwiseAbs() * theta.cwiseAbs();
    for (int i = 0; i < 2; ++i) CHECK(std::abs(y(i) - tau(i)) <= tol * scale(i));
    // The Coulomb regressor adds its two columns and leaves the others.
    const ident::Regressor<S, 9> Yc = ident::regressor<S, 9>(q, qd, qdd);
    CHECK(Yc.template leftCols<7>() == Y);
    CHECK(Yc(1, 7) == S(0));
    CHECK(Yc(0, 8) == S(0));
  });
}

TEMPLATE_TEST_CASE("The regressor's columns are d tau / d theta (AutoDiff, finite differences)",
                   "[ident][regressor][autodiff]", float, double) {
  using S = TestType;
  using AD = Eigen::AutoDiffScalar<Eigen::Matrix<S, 7, 1>>;
  test::Sampler<S> rnd;
  for (int n = 0; n < 300; ++n) {
    const DynamicsCoefficients<S> k = coefficients(rnd.model());
    const Vector2<S> q = rnd.angles(), qd = rnd.speeds(), qdd = rnd.speeds() * S(10);
    const ident::ParameterVector<S, 7> theta = ident::parameter_vector<S>(base_parameters(k));
    BaseParameters<AD> pad{};
    AD* fields[7] = {&pad.k1, &pad.k4, &pad.k5, &pad.g1, &pad.g2, &pad.b1, &pad.b2};
    for (int j = 0; j < 7; ++j) *fields[j] = AD(theta(j), 7, j);
    const DynamicsCoefficients<AD> kad = make_coefficients_unchecked(pad);
    const Vector2<AD> tau =
        inverse_dynamics(kad, Vector2<AD>(q.template cast<AD>()),
                         Vector2<AD>(qd.template cast<AD>()), Vector2<AD>(qdd.template cast<AD>()));
    const ident::Regressor<S, 7> Y = ident::regressor<S>(q, qd, qdd);
    for (int i = 0; i < 2; ++i) {
      for (int j = 0; j < 7; ++j) CHECK(near(tau(i).derivatives()(j), Y(i, j), test::tol<S>()));
    }
    // Central differences in double (the dynamics are linear in theta: only rounding remains).
    const Vector2<double> qq = q.template cast<double>(), vv = qd.template cast<double>(),
                          aa = qdd.template cast<double>();
    for (int j = 0; j < 7; ++j) {
      ident::ParameterVector<double, 7> tp = theta.template cast<double>(), tm = tp;
      const double h = 1e-3 * std::max(1.0, std::abs(tp(j)));
      tp(j) += h;
      tm(j) -= h;
      const Vector2<double> d =
          (inverse_dynamics(make_coefficients_unchecked(ident::base_parameters<double, 7>(tp)), qq,
                            vv, aa) -
           inverse_dynamics(make_coefficients_unchecked(ident::base_parameters<double, 7>(tm)), qq,
                            vv, aa)) /
          (2 * h);
      for (int i = 0; i < 2; ++i) CHECK(near(static_cast<S>(d(i)), Y(i, j), test::fd_tol<S>()));
    }
  }
}

TEMPLATE_TEST_CASE("The smooth Coulomb sign is odd, bounded and tends to the sign",
                   "[ident][regressor]", float, double) {
  using S = TestType;
  const S vs = S(ident::kCoulombVelocityScale);
  for (S w : {S(1e-4), S(0.003), S(0.05), S(0.5), S(10)}) {
    CHECK(ident::smooth_sign(-w, vs) == -ident::smooth_sign(w, vs));
    CHECK(ident::smooth_sign(w, vs) > S(0));
    CHECK(ident::smooth_sign(w, vs) < S(1));
  }
  CHECK(ident::smooth_sign(S(0), vs) == S(0));
  CHECK(ident::smooth_sign(S(5) * vs, vs) > S(0.98));
  CHECK(ident::smooth_sign(S(100) * vs, vs) > S(0.9999));
}
