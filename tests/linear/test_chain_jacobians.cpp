// The chain's AutoDiff Jacobians (linear/chain_jacobians.hpp) against independent computations:
// for two links, the 2-link leg's analytic state_jacobians() (linearize.hpp, a hand derivation);
// for three, central finite differences of the closed-form right-hand side
// (ThreeLinkCoefficients, dynamics/chain.hpp), in float and double.
#include <Eigen/Core>
#include <catch2/catch.hpp>
#include <cmath>

#include "exoleg/exoleg.hpp"
#include "exoleg/linear/chain_jacobians.hpp"
#include "support/test_support.hpp"

using namespace exoleg;

namespace {
/// max |a - b| relative to a row's largest entry of a (at least 1), over the rows.
template <class A, class B>
double worst_row_relative(const A& a, const B& b) {
  double worst = 0.0;
  for (Eigen::Index i = 0; i < a.rows(); ++i) {
    const double scale =
        std::max(1.0, static_cast<double>(a.row(i).template cast<double>().cwiseAbs().maxCoeff()));
    const double d =
        (a.row(i).template cast<double>() - b.row(i).template cast<double>()).cwiseAbs().maxCoeff();
    worst = std::max(worst, d / scale);
  }
  return worst;
}
}  // namespace

TEMPLATE_TEST_CASE("The 2-link chain's AutoDiff Jacobians equal the analytic ones",
                   "[linear][chain]", float, double) {
  using S = TestType;
  const double tol = std::is_same_v<S, float> ? 2e-4 : 1e-12;
  test::for_random_models<S>(300, [&](const LegModel<S>& m, test::Sampler<S>& rnd) {
    const State<S> x = make_state(rnd.angles(), rnd.speeds());
    const Vector2<S> u = rnd.torques();
    const StateJacobians<S> analytic = state_jacobians(m, x, u);
    const ChainStateJacobians<S, 2> ad = chain_state_jacobians(chain_of(m), x, u);
    CHECK(worst_row_relative(analytic.A, ad.A) <= tol);
    CHECK(worst_row_relative(analytic.B, ad.B) <= tol);
  });
}

TEST_CASE("The 3-link chain's AutoDiff Jacobians equal finite differences of the closed form",
          "[linear][chain]") {
  test::Sampler<double> rnd;
  for (int n = 0; n < 200; ++n) {
    ThreeLinkOptions<double> o;
    for (int i = 0; i < 3; ++i) o.friction(i) = rnd.uniform_double(0, 1);
    const Subject<double> s{rnd.uniform_double(0.5, 2.5), rnd.uniform_double(5, 300)};
    const LegChain<double, 3> c = try_make_leg_chain3(s, o).value();
    const ThreeLinkCoefficients<double> k = coefficients(c);
    auto f = [&k](const JointState<double, 3>& x, const Eigen::Vector3d& u) {
      return state_rate(x, forward_dynamics(k, angles(x), velocities(x), u));
    };
    JointState<double, 3> x;
    for (int i = 0; i < 6; ++i) x(i) = i % 2 == 0 ? rnd.uniform(-kPi, kPi) : rnd.uniform(-10, 10);
    const Eigen::Vector3d u(rnd.uniform(-15, 15), rnd.uniform(-15, 15), rnd.uniform(-15, 15));
    const ChainStateJacobians<double, 3> J = chain_state_jacobians(c, x, u);
    Eigen::Matrix<double, 6, 6> A;
    Eigen::Matrix<double, 6, 3> B;
    const double h = 1e-5;  // central differences: error ~h^2 |f'''| + eps |f| / h
    for (int j = 0; j < 6; ++j) {
      JointState<double, 3> xp = x, xm = x;
      xp(j) += h;
      xm(j) -= h;
      A.col(j) = (f(xp, u) - f(xm, u)) / (2 * h);
    }
    for (int j = 0; j < 3; ++j) {
      Eigen::Vector3d up = u, um = u;
      up(j) += h;
      um(j) -= h;
      B.col(j) = (f(x, up) - f(x, um)) / (2 * h);
    }
    INFO("A: " << worst_row_relative(J.A, A) << ", B: " << worst_row_relative(J.B, B));
    CHECK(worst_row_relative(J.A, A) <= 1e-6);
    CHECK(worst_row_relative(J.B, B) <= 1e-6);
    // The structure: d theta_i dot / d omega_i = 1, nothing else in those rows; B's angle rows 0.
    for (int i = 0; i < 3; ++i) {
      CHECK(J.A(2 * i, 2 * i + 1) == 1.0);
      CHECK(J.A.row(2 * i).cwiseAbs().sum() == 1.0);
      CHECK(J.B.row(2 * i).isZero(0.0));
    }
  }
}

TEMPLATE_TEST_CASE("The 3-link leg linearized at the hanging rest is M qdd + B qd + K q = u",
                   "[linear][chain]", float, double) {
  // Independently of the Jacobians: M from the generic mass matrix, K = dG/dq by central
  // differences of the generic gravity torque (in double), B the friction.
  using S = TestType;
  const double tol = std::is_same_v<S, float> ? 2e-3 : 1e-7;
  for (const double height : {1.2, 1.75, 2.1}) {
    ThreeLinkOptions<double> o;
    o.friction << 0.2, 0.4, 0.1;
    const LegChain<double, 3> cd = try_make_leg_chain3(Subject<double>{height, 70.0}, o).value();
    const LegChain<S, 3> c = cd.template cast<S>();
    const StateSpace<S, 3, 3> ss = linearize<3>(c, chain_hanging_rest<S, 3>(),
                                                JointVector<S, 3>::Zero().eval());
    const Eigen::Vector3d q0(-kPi / 2, 0, 0);
    const Eigen::Matrix3d M = mass_matrix(cd, q0);
    Eigen::Matrix3d K;
    for (int j = 0; j < 3; ++j) {
      Eigen::Vector3d qp = q0, qm = q0;
      qp(j) += 1e-6;
      qm(j) -= 1e-6;
      K.col(j) = (gravity(cd, qp) - gravity(cd, qm)) / 2e-6;
    }
    const Eigen::Matrix3d Minv = M.inverse();
    Eigen::Matrix<double, 6, 6> A = Eigen::Matrix<double, 6, 6>::Zero();
    Eigen::Matrix<double, 6, 3> B = Eigen::Matrix<double, 6, 3>::Zero();
    for (int i = 0; i < 3; ++i) {
      A(2 * i, 2 * i + 1) = 1.0;
      for (int j = 0; j < 3; ++j) {
        A(2 * i + 1, 2 * j) = -(Minv * K)(i, j);
        A(2 * i + 1, 2 * j + 1) = -(Minv * o.friction.asDiagonal())(i, j);
        B(2 * i + 1, j) = Minv(i, j);
      }
    }
    INFO("height " << height);
    CHECK(worst_row_relative(A, ss.A) <= tol);
    CHECK(worst_row_relative(B, ss.B) <= tol);
    CHECK(ss.xdot0.template cast<double>().norm() <= tol);
    // K is positive definite at the hanging rest: every mode decays (with friction).
    const LinearAnalysis<S, 3, 3> r = analyze(ss);
    CHECK(r.stable);
    if constexpr (std::is_same_v<S, double>) {
      // In float the ranks are not decidable: the controllability matrix's singular values span
      // 4e7 to 41 (1.75 m), below float's rank tolerance 18 eps sigma_max = 86. The PBH test,
      // one eigenvalue at a time, is (both scalars, below).
      CHECK(r.controllability_rank.rank == 6);
      CHECK(r.observability_rank.rank == 6);
    }
    for (const PbhMode<S>& p : r.pbh) {
      CHECK(p.controllable);
      CHECK(p.observable);
    }
    // The Gramians solve their Lyapunov equations.
    REQUIRE(r.has_gramians);
    const Eigen::Matrix<S, 6, 6> Wc = r.controllability_gramian;
    const Eigen::Matrix<S, 6, 6> res = ss.A * Wc + Wc * ss.A.transpose() + ss.B * ss.B.transpose();
    CHECK(static_cast<double>(res.cwiseAbs().maxCoeff()) <=
          tol * 10 * static_cast<double>((ss.B * ss.B.transpose()).cwiseAbs().maxCoeff()));
    const Eigen::Matrix<S, 6, 6> Wo = r.observability_gramian;
    const Eigen::Matrix<S, 6, 6> reo = ss.A.transpose() * Wo + Wo * ss.A + ss.C.transpose() * ss.C;
    CHECK(static_cast<double>(reo.cwiseAbs().maxCoeff()) <= tol * 10);
  }
}

TEST_CASE("The 2-link chain linearizes and analyses as the 2-link LegModel", "[linear][chain]") {
  test::for_random_models<double>(50, [&](const LegModel<double>& m, test::Sampler<double>& rnd) {
    const State<double> x = make_state(rnd.angles(), rnd.speeds());
    const Vector2<double> u = rnd.torques();
    const StateSpace<double, 4> a = linearize<4>(m, x, u);
    const StateSpace<double, 4, 2> b = linearize<4>(chain_of(m), x, u);
    CHECK(worst_row_relative(a.A, b.A) <= 1e-12);
    CHECK(worst_row_relative(a.B, b.B) <= 1e-12);
    CHECK(a.C == b.C);
    CHECK((a.xdot0 - b.xdot0).cwiseAbs().maxCoeff() <= 1e-11 * (1 + a.xdot0.norm()));
  });
}
