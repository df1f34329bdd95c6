// The Riccati solver: residual, stability of A - BK, agreement with Kleinman's iteration and
// with the closed form of the scalar case, detection of an unstabilizable pair.
#include <Eigen/Eigenvalues>
#include <catch2/catch.hpp>
#include <cmath>

#include "exoleg/control/control.hpp"
#include "support/test_support.hpp"

using namespace exoleg;
using namespace exoleg::control;

TEST_CASE("Scalar CARE against its closed form", "[care]") {
  // a p + p a - p^2 b^2 / r + q = 0  ->  p = r (a + sqrt(a^2 + b^2 q / r)) / b^2.
  for (const double a : {-2.0, 0.0, 3.0}) {
    const double b = 0.7, q = 5.0, r = 0.3;
    const CareSolution<double, 1> s =
        solve_care<double, 1, 1>(Eigen::Matrix<double, 1, 1>(a), Eigen::Matrix<double, 1, 1>(b),
                                 Eigen::Matrix<double, 1, 1>(q), Eigen::Matrix<double, 1, 1>(r));
    REQUIRE(s.ok);
    CHECK(s.P(0, 0) == Approx(r * (a + std::sqrt(a * a + b * b * q / r)) / (b * b)).epsilon(1e-12));
  }
}

TEST_CASE("No stabilizing solution for an unstabilizable pair", "[care]") {
  // An unstable mode (eigenvalue +1) that the input cannot reach.
  Eigen::Matrix2d A;
  A << 1, 0, 0, -1;
  const Eigen::Vector2d B(0, 1);
  const CareSolution<double, 2> s =
      solve_care<double, 2, 1>(A, B, Eigen::Matrix2d::Identity(), Eigen::Matrix<double, 1, 1>(1.0));
  CHECK(!s.ok);
}

TEMPLATE_TEST_CASE("LQR of the exact linear model: residual, stability, Kleinman", "[care]", float,
                   double) {
  using S = TestType;
  test::Sampler<double> rnd;
  const LqrWeights<double> w;
  for (int i = 0; i < 20; ++i) {
    const LegModeld md = rnd.model();
    // Operating points inside the seated ROM (knee 20..130 deg flexion, ankle -45..15 deg) and
    // the paper's hanging rest.
    const Vector2<double> q0 =
        i == 0 ? Vector2<double>(-kPi / 2, 0)
               : from_clinical(ClinicalAngles<double>{deg_to_rad(rnd.uniform(20, 130)),
                                                      deg_to_rad(rnd.uniform(-45, 15))});
    const LegModel<S> m = md.cast<S>();
    const LqrDesign<S> d = design_lqr(m, Vector2<S>(q0.cast<S>()));
    REQUIRE(d.ok);
    const Matrix4<double> A = d.A.template cast<double>();
    const Matrix42<double> B = d.B.template cast<double>();
    const Matrix4<double> P = d.P.template cast<double>();
    // Riccati residual relative to the size of its terms.
    const Matrix4<double> res = care_residual<double, 4, 2>(A, B, w.Q, w.R, P);
    const double scale = (A.transpose() * P).norm() + w.Q.norm();
    const double tol = std::is_same_v<S, float> ? 1e-3 : 1e-10;
    CHECK(res.norm() <= tol * scale);
    // P symmetric positive definite, A - BK Hurwitz.
    CHECK((P - P.transpose()).norm() == 0);
    const Eigen::SelfAdjointEigenSolver<Matrix4<double>> eig(P);
    CHECK(eig.eigenvalues().minCoeff() > 0);
    const Eigen::Matrix<double, 2, 4> K = d.K.template cast<double>();
    const Eigen::EigenSolver<Matrix4<double>> cl(A - B * K);
    CHECK(cl.eigenvalues().real().maxCoeff() < 0);
    // Kleinman's iteration from a stabilizing PD-like gain (the open loop is unstable at some
    // of these points), in double, on the same A, B.
    Eigen::Matrix<double, 2, 4> K0;
    K0 << 1000, 100, 0, 0, 0, 0, 100, 10;
    REQUIRE(Eigen::EigenSolver<Matrix4<double>>(A - B * K0).eigenvalues().real().maxCoeff() < 0);
    const CareSolution<double, 4> kl = solve_care_kleinman<double, 4, 2>(A, B, w.Q, w.R, K0);
    REQUIRE(kl.ok);
    const double agree = std::is_same_v<S, float> ? 1e-3 : 1e-9;
    CHECK((kl.P - P).norm() <= agree * P.norm());
  }
}

TEST_CASE("Lyapunov solver against its definition", "[care]") {
  Matrix4<double> F;
  F << -1, 2, 0, 0.5, 0, -3, 1, 0, 0.2, 0, -2, 1, 0, 0, -0.3, -1;
  Matrix4<double> S = Matrix4<double>::Identity();
  S(0, 2) = S(2, 0) = 0.3;
  const Matrix4<double> X = solve_lyapunov<double, 4>(F, S);
  CHECK((F.transpose() * X + X * F + S).norm() <= 1e-12);
}
