// Analysis of linear models checked against independent facts: modes of oscillators whose
// natural frequency and damping are known; the eigenvalues of the exact model as roots of
// det(M s^2 + Bf s + K); ranks of systems built to lose them and the PBH test naming the lost
// modes; Gramians against the time integral of the Lyapunov differential equation.
#include <Eigen/LU>
#include <catch2/catch.hpp>
#include <cmath>
#include <complex>

#include "exoleg/exoleg.hpp"
#include "exoleg/linear/analysis.hpp"
#include "support/test_support.hpp"

using namespace exoleg;

namespace {

/// Two decoupled damped oscillators, x = [p1, v1, p2, v2]: p'' + 2 zeta wn p' + wn^2 p = u.
template <class S>
Matrix4<S> oscillators(S wn1, S z1, S wn2, S z2) {
  Matrix4<S> A = Matrix4<S>::Zero();
  A(0, 1) = S(1);
  A(1, 0) = -wn1 * wn1;
  A(1, 1) = S(-2) * z1 * wn1;
  A(2, 3) = S(1);
  A(3, 2) = -wn2 * wn2;
  A(3, 3) = S(-2) * z2 * wn2;
  return A;
}

template <class S>
S loose() {
  return std::is_same_v<S, float> ? S(1e-4) : S(1e-10);
}

}  // namespace

TEMPLATE_TEST_CASE("Modes of known oscillators: natural frequency and damping ratio", "[analysis]",
                   float, double) {
  using S = TestType;
  const Modes<S> md = modes(oscillators(S(2), S(0.1), S(7), S(0.5)));
  // Sorted by natural frequency: 2, 2, 7, 7; conjugate pairs, negative imaginary part first.
  CHECK(std::abs(md.natural_frequency(0) - S(2)) < loose<S>());
  CHECK(std::abs(md.natural_frequency(1) - S(2)) < loose<S>());
  CHECK(std::abs(md.natural_frequency(2) - S(7)) < S(10) * loose<S>());
  CHECK(std::abs(md.natural_frequency(3) - S(7)) < S(10) * loose<S>());
  CHECK(std::abs(md.damping_ratio(0) - S(0.1)) < loose<S>());
  CHECK(std::abs(md.damping_ratio(3) - S(0.5)) < loose<S>());
  CHECK(md.eigenvalues(0).imag() < S(0));
  CHECK(std::abs(md.eigenvalues(0) - std::conj(md.eigenvalues(1))) < S(10) * loose<S>());
  // lambda = -zeta wn +- i wn sqrt(1 - zeta^2)
  CHECK(std::abs(md.eigenvalues(1).imag() - S(2) * std::sqrt(S(1) - S(0.01))) < loose<S>());
  CHECK(is_stable(md));
  // An undamped oscillator is not asymptotically stable, an unstable one has zeta < 0.
  CHECK(!is_stable(modes(oscillators(S(2), S(0), S(7), S(0.5)))));
  const Modes<S> un = modes(oscillators(S(2), S(-0.2), S(7), S(0.5)));
  CHECK(!is_stable(un));
  CHECK(un.damping_ratio(0) < S(0));
}

TEMPLATE_TEST_CASE("Eigenvalues of the exact model solve det(M s^2 + Bf s + K) = 0", "[analysis]",
                   float, double) {
  // The exact A at an equilibrium is the companion form of M q'' + Bf q' + K q = 0; its
  // eigenvalues are the roots of the quartic det(M s^2 + Bf s + K), evaluated here directly.
  using S = TestType;
  using C = std::complex<S>;
  test::for_random_models<S>(200, [&](const LegModel<S>& m, test::Sampler<S>& rnd) {
    const Vector2<S> q = rnd.angles();
    const StateSpace<S, 2> ss =
        linearize(m, make_state(q, Vector2<S>::Zero().eval()), gravity(m, q));
    const Matrix2<S> M = mass_matrix(m, q);
    const Matrix2<S> K = gravity_jacobian(m, q);
    const Matrix2<S> Bf = m.friction.asDiagonal();
    const Modes<S> md = modes(ss.A);
    for (int i = 0; i < 4; ++i) {
      const C s = md.eigenvalues(i);
      const Eigen::Matrix<C, 2, 2> P =
          M.template cast<C>() * (s * s) + Bf.template cast<C>() * s + K.template cast<C>();
      const C det = P(0, 0) * P(1, 1) - P(0, 1) * P(1, 0);
      // Scale: the size of the terms of the quartic at this s.
      const S scale = M.determinant() * std::norm(s) * std::norm(s) +
                      (M.norm() * Bf.norm() + Bf.norm() * Bf.norm()) * std::abs(s) * std::norm(s) +
                      (M.norm() + Bf.norm()) * K.norm() * std::norm(s) +
                      K.norm() * (Bf.norm() * std::abs(s) + K.norm()) + S(1e-12);
      CHECK(std::abs(det) <= (std::is_same_v<S, float> ? S(1e-3) : S(1e-9)) * scale);
    }
  });
}

TEMPLATE_TEST_CASE("Controllability and observability matrices are [B AB ..] and [C, CA, ..]",
                   "[analysis]", float, double) {
  using S = TestType;
  test::Sampler<S> rnd;
  const LegModel<S> m = rnd.model();
  const StateSpace<S, 2> ss = linearize(m, make_state(rnd.angles(), rnd.speeds()), rnd.torques());
  const Eigen::Matrix<S, 4, 8> Co = controllability_matrix<S, 2>(ss.A, ss.B);
  const Eigen::Matrix<S, 8, 4> O = observability_matrix<S, 2>(ss.A, ss.C);
  Matrix4<S> Ak = Matrix4<S>::Identity();
  for (int k = 0; k < 4; ++k) {
    const S sc = S(1) + (Ak * ss.B).norm();
    CHECK((Co.template middleCols<2>(2 * k) - Ak * ss.B).norm() <= S(10) * test::tol<S>() * sc);
    CHECK((O.template middleRows<2>(2 * k) - ss.C * Ak).norm() <=
          S(10) * test::tol<S>() * (S(1) + (ss.C * Ak).norm()));
    // Per input / per output: the columns / rows of one input / output.
    for (int j = 0; j < 2; ++j) {
      CHECK((input_controllability_matrix(ss.A, ss.B, j).col(k) - Co.col(2 * k + j)).norm() <=
            S(10) * test::tol<S>() * sc);
      CHECK((output_observability_matrix<S, 2>(ss.A, ss.C, j).row(k) - O.row(2 * k + j)).norm() <=
            S(10) * test::tol<S>() * (S(1) + O.row(2 * k + j).norm()));
    }
    Ak = (Ak * ss.A).eval();
  }
}

TEMPLATE_TEST_CASE("The leg is controllable and observable at rest, per input and per output",
                   "[analysis][paper]", float, double) {
  // Paper section 4: "the system is fully observable and controllable", from each input and
  // each output alone; true of the exact model too, for every subject in the human range.
  using S = TestType;
  test::Sampler<S> rnd;
  for (int n = 0; n < 50; ++n) {
    const LegModel<S> m = n == 0 ? test::paper_model<S>() : rnd.model();
    for (const StateSpace<S, 2>& ss : {linearize_at_rest(m), paper_style_state_space(m)}) {
      const LinearAnalysis<S, 2> r = analyze(ss);
      CHECK(r.stable);
      // The Krylov matrices [b, Ab, A^2 b, A^3 b] grow like |lambda|^3: for a small subject
      // (0.5 m / 5 kg: a foot mode at -452 1/s, cond(Co) ~ 3e10) they pass 1/(8 eps) in float and
      // the rank test cannot decide. Where double says sigma_min/sigma_max > 1e-4 float must agree;
      // double must always find rank 4. The PBH test below decides in both.
      const LinearAnalysis<double, 2> rd = analyze(StateSpace<double, 2>{
          ss.A.template cast<double>(), ss.B.template cast<double>(), ss.C.template cast<double>(),
          ss.D.template cast<double>(), ss.x0.template cast<double>(),
          ss.u0.template cast<double>(), ss.xdot0.template cast<double>()});
      auto decidable = [](const RankInfo<double, 4>& d) {
        return d.singular_values(3) > 1e-4 * d.singular_values(0);
      };
      CHECK(rd.controllability_rank.rank == 4);
      CHECK(rd.observability_rank.rank == 4);
      for (int i = 0; i < 2; ++i) {
        CHECK(rd.input_rank[static_cast<std::size_t>(i)].rank == 4);
        CHECK(rd.output_rank[static_cast<std::size_t>(i)].rank == 4);
        if (decidable(rd.input_rank[static_cast<std::size_t>(i)]))
          CHECK(r.input_rank[static_cast<std::size_t>(i)].rank == 4);
        if (decidable(rd.output_rank[static_cast<std::size_t>(i)]))
          CHECK(r.output_rank[static_cast<std::size_t>(i)].rank == 4);
      }
      if (decidable(rd.controllability_rank)) CHECK(r.controllability_rank.rank == 4);
      if (decidable(rd.observability_rank)) CHECK(r.observability_rank.rank == 4);
      if (n == 0) {  // the paper's subject is decidable in both scalars
        CHECK(r.controllability_rank.rank == 4);
        CHECK(r.input_rank[0].rank == 4);
        CHECK(r.input_rank[1].rank == 4);
        CHECK(r.output_rank[0].rank == 4);
        CHECK(r.output_rank[1].rank == 4);
      }
      for (const PbhMode<S>& p : r.pbh) {
        CHECK(p.controllable);
        CHECK(p.observable);
      }
      CHECK(r.has_gramians);
    }
  }
}

TEMPLATE_TEST_CASE("Rank loss is detected, and PBH names the uncontrollable modes", "[analysis]",
                   float, double) {
  using S = TestType;
  // Two oscillators, the input drives only the first, the output sees only the second.
  StateSpace<S, 2> ss;
  ss.A = oscillators(S(2), S(0.1), S(7), S(0.3));
  ss.B.setZero();
  ss.B(1, 0) = S(1);
  ss.C.setZero();
  ss.C(0, 2) = S(1);
  ss.D.setZero();
  ss.x0.setZero();
  ss.u0.setZero();
  ss.xdot0.setZero();
  const LinearAnalysis<S, 2> r = analyze(ss);
  CHECK(r.controllability_rank.rank == 2);
  CHECK(r.observability_rank.rank == 2);
  CHECK(r.input_rank[0].rank == 2);
  CHECK(r.input_rank[1].rank == 0);  // a zero column controls nothing
  CHECK(r.output_rank[0].rank == 2);
  CHECK(r.output_rank[1].rank == 0);
  // Singular values below the tolerance for the lost directions, well above it otherwise.
  CHECK(r.controllability_rank.singular_values(2) <= r.controllability_rank.tolerance);
  CHECK(r.controllability_rank.singular_values(1) > S(1e3) * r.controllability_rank.tolerance);
  for (const PbhMode<S>& p : r.pbh) {
    const bool first = std::abs(std::abs(p.eigenvalue) - S(2)) < S(1e-3);
    CHECK(p.controllable == first);  // the 2 rad/s oscillator is driven, the 7 rad/s one not
    CHECK(p.observable == !first);
    if (!first) CHECK(p.controllability_sigma_min <= S(1e3) * test::tol<S>());
  }
  CHECK(r.has_gramians);  // stable, so the Gramians exist (singular, as the system is not
                          // controllable: see the next test)
  CHECK(std::abs(r.controllability_gramian.template bottomRightCorner<2, 2>().norm()) <=
        test::tol<S>());
}

TEMPLATE_TEST_CASE("Rank tolerance: max(rows, cols) eps sigma_max", "[analysis]", float, double) {
  using S = TestType;
  Eigen::Matrix<S, 4, 8> M = Eigen::Matrix<S, 4, 8>::Zero();
  M(0, 0) = S(1000);
  M(1, 1) = S(1);
  M(2, 2) = S(1e-3);
  M(3, 3) = S(1000) * std::numeric_limits<S>::epsilon();  // below 8 eps sigma_max
  const auto r = numerical_rank(M);
  CHECK(r.rank == 3);
  CHECK(std::abs(r.tolerance - S(8) * std::numeric_limits<S>::epsilon() * S(1000)) <=
        S(1e-3) * r.tolerance);
  CHECK(r.singular_values(0) == Approx(1000.0));
  // A tolerance given by the caller replaces the default.
  CHECK(numerical_rank(M, S(0.01)).rank == 2);
}

TEMPLATE_TEST_CASE("Gramians solve the Lyapunov equation and equal the time integral", "[analysis][slow]",
                   float, double) {
  // Wc = int_0^T e^(At) B B' e^(A't) dt is the solution at T of W' = A W + W A' + B B',
  // W(0) = 0; integrated here by RK4 until e^(AT) is negligible, independently of the
  // Kronecker solve.
  using S = TestType;
  const LegModel<S> m = test::paper_model<S>();
  for (const StateSpace<S, 2>& ss : {linearize_at_rest(m), paper_style_state_space(m)}) {
    const Result<Matrix4<S>> wc = try_controllability_gramian<S, 2>(ss.A, ss.B);
    const Result<Matrix4<S>> wo = try_observability_gramian<S, 2>(ss.A, ss.C);
    REQUIRE(wc.ok());
    REQUIRE(wo.ok());
    const Matrix4<S> Wc = wc.value();
    const Matrix4<S> Wo = wo.value();
    const S scale = Wc.norm();
    // Residuals of the Lyapunov equations.
    const Matrix4<S> BBt = ss.B * ss.B.transpose();
    const Matrix4<S> CtC = ss.C.transpose() * ss.C;
    CHECK((ss.A * Wc + Wc * ss.A.transpose() + BBt).norm() <=
          S(100) * test::tol<S>() * (ss.A.norm() * scale + BBt.norm()));
    CHECK((ss.A.transpose() * Wo + Wo * ss.A + CtC).norm() <=
          S(100) * test::tol<S>() * (ss.A.norm() * Wo.norm() + CtC.norm()));
    // Symmetric positive definite (controllable and observable).
    CHECK((Wc - Wc.transpose()).norm() == S(0));
    CHECK(Eigen::SelfAdjointEigenSolver<Matrix4<S>>(Wc).eigenvalues().minCoeff() > S(0));
    CHECK(Eigen::SelfAdjointEigenSolver<Matrix4<S>>(Wo).eigenvalues().minCoeff() > S(0));
    // The time integral, in double for both scalars (the float Gramian is compared to it).
    const Matrix4<double> A = ss.A.template cast<double>();
    const Matrix4<double> Q = BBt.template cast<double>();
    const double decay = -modes(A).eigenvalues.real().maxCoeff();  // slowest decay rate
    const double T = 40.0 / decay;                                 // e^(-40) left
    const int steps = static_cast<int>(T / 2e-3) + 1;
    auto lyap = [&A, &Q](double, const Matrix4<double>& W, int) noexcept {
      return Matrix4<double>(A * W + W * A.transpose() + Q);
    };
    const Matrix4<double> W =
        rk4_integrate(lyap, 0.0, Matrix4<double>::Zero().eval(), 0, T / steps, steps);
    CHECK((W - Wc.template cast<double>()).norm() <=
          (std::is_same_v<S, float> ? 1e-3 : 1e-8) * W.norm());
  }
}

TEST_CASE("Gramians are refused for an unstable A", "[analysis]") {
  const LegModeld m = test::paper_model<double>();
  // Upright (both links above the knee), held by its own gravity torque: unstable.
  const Eigen::Vector2d q(kHalfPi, 0.0);
  const StateSpace<double, 2> up =
      linearize(m, make_state(q, Eigen::Vector2d::Zero().eval()), gravity(m, q));
  const Result<Matrix4<double>> wc = try_controllability_gramian<double, 2>(up.A, up.B);
  REQUIRE(!wc.ok());
  CHECK(wc.error().code == Errc::out_of_range);
  CHECK(std::string(wc.error().field) == "max_real_eigenvalue");
  CHECK(wc.error().value > 0.0);
  const LinearAnalysis<double, 2> r = analyze(up);
  CHECK(!r.stable);
  CHECK(!r.has_gramians);
  // Still controllable: the PBH test and the rank do not need stability.
  CHECK(r.controllability_rank.rank == 4);
}

TEST_CASE("Lyapunov solve: a known scalar-block case", "[analysis]") {
  // A = -a I: A X + X A' + Q = 0 gives X = Q / (2a).
  const Matrix4<double> A = -3.0 * Matrix4<double>::Identity();
  Matrix4<double> Q = Matrix4<double>::Random();
  Q = (Q * Q.transpose()).eval();
  const Result<Matrix4<double>> X = try_solve_lyapunov<double>(A, Q);
  REQUIRE(X.ok());
  CHECK((X.value() - Q / 6.0).norm() <= 1e-12 * Q.norm());
  // A with eigenvalues +1 and -1: lambda_i + lambda_j = 0, no unique solution.
  Matrix4<double> S = Matrix4<double>::Zero();
  S.diagonal() << 1, -1, -2, -3;
  const Result<Matrix4<double>> none = try_solve_lyapunov<double>(S, Q);
  REQUIRE(!none.ok());
  CHECK(none.error().code == Errc::singular);
  CHECK(std::string(none.error().field) == "lyapunov");
  CHECK(to_string(none.error()) == "lyapunov failed: the linear system is singular");
}

TEST_CASE("The real embedding gives the singular values and rank of a complex matrix",
          "[analysis]") {
  // Against Eigen's complex JacobiSVD (complex<double>, whose packet loads are aligned), at
  // random full-rank matrices and at matrices of rank 2 built as a product of 6x2 and 2x4.
  using Complex = std::complex<double>;
  for (int n = 0; n < 20; ++n) {
    Eigen::Matrix<double, 6, 4> X = Eigen::Matrix<double, 6, 4>::Random();
    Eigen::Matrix<double, 6, 4> Y = Eigen::Matrix<double, 6, 4>::Random();
    const bool deficient = n % 2 == 1;
    if (deficient) {
      const Eigen::Matrix<Complex, 6, 2> L = Eigen::Matrix<Complex, 6, 2>::Random();
      const Eigen::Matrix<Complex, 2, 4> R = Eigen::Matrix<Complex, 2, 4>::Random();
      const Eigen::Matrix<Complex, 6, 4> P = L * R;
      X = P.real();
      Y = P.imag();
    }
    Eigen::Matrix<Complex, 6, 4> Z;
    Z.real() = X;
    Z.imag() = Y;
    const Eigen::JacobiSVD<Eigen::Matrix<Complex, 6, 4>> svd(Z);
    const RankInfo<double, 4> r = detail::complex_rank(X, Y);
    CHECK((r.singular_values - svd.singularValues()).norm() <= 1e-12 * svd.singularValues()(0));
    CHECK(r.rank == (deficient ? 2 : 4));
  }
}
