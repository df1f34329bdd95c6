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
    const Result<CareSolution<double, 1>> s =
        solve_care<double, 1, 1>(Eigen::Matrix<double, 1, 1>(a), Eigen::Matrix<double, 1, 1>(b),
                                 Eigen::Matrix<double, 1, 1>(q), Eigen::Matrix<double, 1, 1>(r));
    REQUIRE(s.ok());
    CHECK(s.value().P(0, 0) ==
          Approx(r * (a + std::sqrt(a * a + b * b * q / r)) / (b * b)).epsilon(1e-12));
  }
}

TEMPLATE_TEST_CASE("No stabilizing solution for an unstabilizable pair", "[care]", float, double) {
  using S = TestType;
  // An unstable mode (eigenvalue +1) that the input cannot reach.
  Eigen::Matrix<S, 2, 2> A;
  A << S(1), S(0), S(0), S(-1);
  const Eigen::Matrix<S, 2, 1> B(S(0), S(1));
  const Result<CareSolution<S, 2>> s =
      solve_care<S, 2, 1>(A, B, Eigen::Matrix<S, 2, 2>::Identity(), Eigen::Matrix<S, 1, 1>(S(1)));
  REQUIRE(!s.ok());
  CHECK(s.error().code == Errc::not_stabilizable);
  CHECK(std::string(s.error().field) == "care");
  CHECK(to_string(s.error()) ==
        "care failed: no stabilizing solution (the pair (A, B) is not stabilizable, or a mode on "
        "the imaginary axis is not observable through Q)");
}

TEST_CASE("Kleinman's iteration from a gain that is not stabilizing fails with an Error",
          "[care]") {
  // A = diag(1, -1), B = [1; 0]: K0 = 0 leaves A - B K0 = A with eigenvalues +1 and -1, which
  // sum to zero: the first Lyapunov system is singular.
  Eigen::Matrix2d A;
  A << 1, 0, 0, -1;
  const Eigen::Vector2d B(1, 0);
  const Result<CareSolution<double, 2>> s = solve_care_kleinman<double, 2, 1>(
      A, B, Eigen::Matrix2d::Identity(), Eigen::Matrix<double, 1, 1>(1.0),
      Eigen::Matrix<double, 1, 2>::Zero());
  REQUIRE(!s.ok());
  CHECK(s.error().code == Errc::singular);
  CHECK(to_string(s.error()) == "care_kleinman failed: the linear system is singular");
  // One iteration is not enough to converge from a stabilizing gain: not_converged, with the
  // count in the message.
  const Result<CareSolution<double, 2>> one = solve_care_kleinman<double, 2, 1>(
      A, B, Eigen::Matrix2d::Identity(), Eigen::Matrix<double, 1, 1>(1.0),
      Eigen::Matrix<double, 1, 2>(3.0, 0.0), 1);
  REQUIRE(!one.ok());
  CHECK(one.error().code == Errc::not_converged);
  CHECK(to_string(one.error()) ==
        "care_kleinman failed: the iteration did not converge in 1 iterations");
}

TEST_CASE("The CARE that does not converge in its iteration budget says so", "[care]") {
  Eigen::Matrix2d A;
  A << 0, 1, 2, -1;
  const Eigen::Vector2d B(0, 1);
  const Result<CareSolution<double, 2>> s = solve_care<double, 2, 1>(
      A, B, Eigen::Matrix2d::Identity(), Eigen::Matrix<double, 1, 1>(1.0), 1);
  REQUIRE(!s.ok());
  CHECK(s.error().code == Errc::not_converged);
  CHECK(s.error().value == 1.0);
  CHECK(to_string(s.error()) == "care failed: the iteration did not converge in 1 iterations");
}

TEST_CASE("LQR with a singular input weight reports the CARE's Error", "[care]") {
  // The CARE needs R^-1 (in B R^-1 B'): with R = 0 it is a singular system.
  const LegModeld m = make_leg_model<double>(Subject<double>{1.75, 70});
  LqrWeights<double> w;
  w.R.setZero();
  const Result<LqrDesign<double>> d = design_lqr(m, Vector2<double>(-kPi / 2, 0), w);
  REQUIRE(!d.ok());
  CHECK(d.error().code == Errc::singular);
  CHECK(to_string(d.error()) == "care failed: the linear system is singular");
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
    const Result<LqrDesign<S>> design = design_lqr(m, Vector2<S>(q0.cast<S>()));
    REQUIRE(design.ok());
    const LqrDesign<S>& d = design.value();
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
    const Result<CareSolution<double, 4>> kl =
        solve_care_kleinman<double, 4, 2>(A, B, w.Q, w.R, K0);
    REQUIRE(kl.ok());
    const double agree = std::is_same_v<S, float> ? 1e-3 : 1e-9;
    CHECK((kl.value().P - P).norm() <= agree * P.norm());
  }
}

TEMPLATE_TEST_CASE("LQR of the 3-link leg: residual, stability, Kleinman, regulation",
                   "[care][three_link]", float, double) {
  using S = TestType;
  const LqrWeights<double, 3> w;
  const Subject<double> subjects[] = {{1.55, 50}, {1.75, 70}, {1.95, 110}};
  // Operating points: the hanging rest, and standing postures with the hip, knee and ankle
  // flexed (model angles: theta1 from +x, theta2 = -knee flexion, theta3 ankle).
  const Eigen::Vector3d postures[] = {
      {-kPi / 2, 0, 0}, {-kPi / 2 + 0.4, -0.6, 0.2}, {-kPi / 2 - 0.2, -0.2, -0.15}};
  for (const Subject<double>& subject : subjects) {
    for (const Eigen::Vector3d& q0 : postures) {
      INFO(subject.height << " m, q0 " << q0.transpose());
      const LegChain<S, 3> m = try_make_leg_chain3(subject).value().template cast<S>();
      const Result<LqrDesign<S, 3>> design =
          design_lqr(m, JointVector<S, 3>(q0.template cast<S>()));
      REQUIRE(design.ok());
      const LqrDesign<S, 3>& d = design.value();
      const Eigen::Matrix<double, 6, 6> A = d.A.template cast<double>();
      const Eigen::Matrix<double, 6, 3> B = d.B.template cast<double>();
      const Eigen::Matrix<double, 6, 6> P = d.P.template cast<double>();
      const Eigen::Matrix<double, 6, 6> res = care_residual<double, 6, 3>(A, B, w.Q, w.R, P);
      const double scale = (A.transpose() * P).norm() + w.Q.norm();
      CHECK(res.norm() <= (std::is_same_v<S, float> ? 1e-3 : 1e-10) * scale);
      CHECK(Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 6, 6>>(P).eigenvalues().minCoeff() >
            0);
      const Eigen::Matrix<double, 3, 6> K = d.K.template cast<double>();
      CHECK(Eigen::EigenSolver<Eigen::Matrix<double, 6, 6>>(A - B * K)
                .eigenvalues()
                .real()
                .maxCoeff() < 0);
      // The operating torque holds the posture: G(q0) (the leg at rest there).
      CHECK((d.u0.template cast<double>() - gravity(try_make_leg_chain3(subject).value(), q0))
                .norm() <= (std::is_same_v<S, float> ? 1e-3 : 1e-9) *
                               (1 + static_cast<double>(d.u0.norm())));
      // Kleinman's iteration from the default PD gains of three joints, in double.
      const PdGains<double, 3> pd;
      Eigen::Matrix<double, 3, 6> K0 = Eigen::Matrix<double, 3, 6>::Zero();
      for (int i = 0; i < 3; ++i) {
        K0(i, 2 * i) = pd.kp(i);
        K0(i, 2 * i + 1) = pd.kd(i);
      }
      REQUIRE(Eigen::EigenSolver<Eigen::Matrix<double, 6, 6>>(A - B * K0)
                  .eigenvalues()
                  .real()
                  .maxCoeff() < 0);
      const Result<CareSolution<double, 6>> kl =
          solve_care_kleinman<double, 6, 3>(A, B, w.Q, w.R, K0);
      REQUIRE(kl.ok());
      CHECK((kl.value().P - P).norm() <= (std::is_same_v<S, float> ? 1e-3 : 1e-9) * P.norm());
    }
  }
  // Regulation on the nonlinear leg: from 10 deg off on every joint back to the hanging rest
  // (RK4, the law sampled at every step).
  const LegChain<S, 3> m = try_make_leg_chain3(Subject<double>{1.75, 70}).value().template cast<S>();
  const JointVector<S, 3> rest(-S(kPi / 2), S(0), S(0));
  const Result<LqrDesign<S, 3>> design = design_lqr(m, rest);
  REQUIRE(design.ok());
  Lqr<S, 3> lqr(m, design.value().K);
  SimulationProblem<S, 3> p;
  p.initial_state = make_state(rest, JointVector<S, 3>::Zero());
  for (int i = 0; i < 3; ++i) p.initial_state(2 * i) += deg_to_rad(S(10));
  p.torque.law = [&lqr](S, const JointState<S, 3>& x) {
    return JointVector<S, 3>(lqr.update(x, set_point(JointVector<S, 3>(-S(kPi / 2), S(0), S(0))),
                                        S(0.001))
                                 .torque);
  };
  p.t_end = S(4);
  p.dt_out = S(0.5);
  Rk4Options<S> rk4;
  rk4.step = S(0.001);
  const Simulation<S, 3> sim = simulate(m, p, rk4);
  REQUIRE(sim.ok());
  const JointState<S, 3> end = sim.trajectory.state.back();
  const S tol = std::is_same_v<S, float> ? S(1e-4) : S(1e-7);
  CHECK((angles(end) - rest).cwiseAbs().maxCoeff() <= tol);
  CHECK(velocities(end).cwiseAbs().maxCoeff() <= S(10) * tol);
}

TEST_CASE("Lyapunov solver against its definition", "[care]") {
  Matrix4<double> F;
  F << -1, 2, 0, 0.5, 0, -3, 1, 0, 0.2, 0, -2, 1, 0, 0, -0.3, -1;
  Matrix4<double> S = Matrix4<double>::Identity();
  S(0, 2) = S(2, 0) = 0.3;
  const Result<Matrix4<double>> X = solve_lyapunov<double, 4>(F, S);
  REQUIRE(X.ok());
  CHECK((F.transpose() * X.value() + X.value() * F + S).norm() <= 1e-12);
  // F with eigenvalues +1 and -1 (and -2, -3): lambda_i + lambda_j = 0, singular.
  Matrix4<double> G = Matrix4<double>::Zero();
  G.diagonal() << 1, -1, -2, -3;
  const Result<Matrix4<double>> none = solve_lyapunov<double, 4>(G, S);
  REQUIRE(!none.ok());
  CHECK(none.error().code == Errc::singular);
  CHECK(to_string(none.error()) == "lyapunov failed: the linear system is singular");
}
