// Dynamics checked by its properties and against independent computations: the paper's
// reproducible coefficients, M symmetric positive definite, Mdot - 2C skew-symmetric, c from
// the Christoffel symbols of M, G = dV/dq, inverse of forward, and the power balance.
#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>

#include "exoleg/exoleg.hpp"
#include "support/test_support.hpp"

using namespace exoleg;
using exoleg::test::near;

TEMPLATE_TEST_CASE("The paper's printed coefficients for test 1 (after eq. 25)", "[dynamics]",
                   float, double) {
  using S = TestType;
  const DynamicsCoefficients<S> k = coefficients(test::paper_model<S>());
  // Printed to 4 decimals in the paper: check to half a unit of the last digit.
  CHECK(std::abs(k.g1 - S(19.0664)) <= S(0.00005));  // G(1,1): 19.0664 cos(t1)
  CHECK(std::abs(k.g2 - S(2.8373)) <= S(0.00005));   // G: 2.8373 cos(t1 + t2)
  CHECK(std::abs(k.k2 - S(0.2706)) <= S(0.00005));   // M(1,1): 0.2706 cos(t2)
  CHECK(std::abs(k.k4 - S(0.1353)) <= S(0.00005));   // M(1,2): 0.1353 cos(t2)
  // docs/model.md, erratum 4: eq. 5 gives M22 about 0.0566, not the printed 0.0616.
  CHECK(std::abs(k.k5 - S(0.0566)) <= S(0.00005));
  CHECK(std::abs(k.k5 - S(0.0616)) > S(0.004));
}

TEMPLATE_TEST_CASE("M(q) is symmetric positive definite", "[dynamics]", float, double) {
  using S = TestType;
  test::for_random_models<S>(500, [&](const LegModel<S>& m, test::Sampler<S>& rnd) {
    const Matrix2<S> M = mass_matrix(m, rnd.angles());
    CHECK(M(0, 1) == M(1, 0));
    CHECK(M(0, 0) > S(0));
    CHECK(M(0, 0) * M(1, 1) - M(0, 1) * M(1, 0) > S(0));
  });
}

TEMPLATE_TEST_CASE("Mdot - 2C is skew-symmetric (Mdot by finite differences)", "[dynamics]", float,
                   double) {
  using S = TestType;
  const S eps = test::fd_step<S>();
  test::for_random_models<S>(300, [&](const LegModel<S>& m, test::Sampler<S>& rnd) {
    const Vector2<S> q = rnd.angles();
    const Vector2<S> qd = rnd.speeds();
    const Matrix2<S> Mdot =
        (mass_matrix(m, Vector2<S>(q + eps * qd)) - mass_matrix(m, Vector2<S>(q - eps * qd))) /
        (S(2) * eps);
    const Matrix2<S> N = Mdot - S(2) * coriolis_matrix(m, q, qd);
    const S scale = Mdot.norm() + S(1);
    CHECK(std::abs(N(0, 0)) <= test::fd_tol<S>() * scale);
    CHECK(std::abs(N(1, 1)) <= test::fd_tol<S>() * scale);
    CHECK(std::abs(N(0, 1) + N(1, 0)) <= test::fd_tol<S>() * scale);
    // c = C qd
    const Vector2<S> c = coriolis(m, q, qd);
    const Vector2<S> Cqd = coriolis_matrix(m, q, qd) * qd;
    CHECK(near(c(0), Cqd(0), test::tol<S>()));
    CHECK(near(c(1), Cqd(1), test::tol<S>()));
  });
}

TEST_CASE("c(q, qd) equals the Christoffel-symbol sum of M (Lagrange's equations)", "[dynamics]") {
  // c_i = sum_jk (dM_ij/dq_k - 1/2 dM_jk/dq_i) qd_j qd_k (Spong et al. eq. 6.56), with the
  // partial derivatives of M by central differences: independent of exoleg's closed form.
  test::Sampler<double> rnd;
  const double e = 1e-6;
  for (int n = 0; n < 300; ++n) {
    const LegModeld m = rnd.model();
    const Eigen::Vector2d q = rnd.angles();
    const Eigen::Vector2d qd = rnd.speeds();
    Eigen::Matrix2d dM[2];
    for (int k = 0; k < 2; ++k) {
      Eigen::Vector2d dq = Eigen::Vector2d::Zero();
      dq(k) = e;
      dM[k] = (mass_matrix(m, Eigen::Vector2d(q + dq)) - mass_matrix(m, Eigen::Vector2d(q - dq))) /
              (2 * e);
    }
    Eigen::Vector2d c = Eigen::Vector2d::Zero();
    for (int i = 0; i < 2; ++i)
      for (int j = 0; j < 2; ++j)
        for (int k = 0; k < 2; ++k) c(i) += (dM[k](i, j) - 0.5 * dM[i](j, k)) * qd(j) * qd(k);
    const Eigen::Vector2d mine = coriolis(m, q, qd);
    CHECK(near(mine(0), c(0), 1e-6));
    CHECK(near(mine(1), c(1), 1e-6));
  }
}

TEST_CASE("The paper's V(1,1) is not the Lagrangian Coriolis term (docs/model.md, erratum 2)",
          "[dynamics][paper]") {
  // Paper, after eq. 25: V(1,1) = -0.1231 sin(t2) t1d t2d + 0.1353 sin(t2) t2d^2 (+ friction).
  // Lagrange gives -2h sin(t2) t1d t2d - h sin(t2) t2d^2 with h = 0.1353.
  const LegModeld m = test::paper_model<double>();
  const Eigen::Vector2d q(0.3, 1.1);
  const Eigen::Vector2d qd(0.7, -1.9);
  const double paper =
      -0.1231 * std::sin(q(1)) * qd(0) * qd(1) + 0.1353 * std::sin(q(1)) * qd(1) * qd(1);
  const double h = coefficients(m).h;
  const double lagrange =
      -2 * h * std::sin(q(1)) * qd(0) * qd(1) - h * std::sin(q(1)) * qd(1) * qd(1);
  CHECK(coriolis(m, q, qd)(0) == Approx(lagrange).epsilon(1e-12));
  CHECK(std::abs(coriolis(m, q, qd)(0) - paper) > 0.5);

  // With the paper's V(1,1) in place of c1, the power balance dE/dt = qd.tau - qd.B.qd fails
  // (no torque, no friction: the energy would have to stay constant); with exoleg's it holds.
  LegModeld free = m;
  free.friction.setZero();
  auto dEdt = [&](const Eigen::Vector2d& c) {
    const Eigen::Vector2d qdd =
        solve_mass_matrix(mass_matrix(free, q), Eigen::Vector2d(-c - gravity(free, q)));
    const double e = 1e-6;
    return (total_energy(free, Eigen::Vector2d(q + e * qd), Eigen::Vector2d(qd + e * qdd)) -
            total_energy(free, Eigen::Vector2d(q - e * qd), Eigen::Vector2d(qd - e * qdd))) /
           (2 * e);
  };
  const Eigen::Vector2d c_exo = coriolis(free, q, qd);
  const Eigen::Vector2d c_paper(paper, 0.1353 * std::sin(q(1)) * qd(0) * qd(0));
  CHECK(std::abs(dEdt(c_exo)) < 1e-6);
  CHECK(std::abs(dEdt(c_paper)) > 0.1);
}

TEMPLATE_TEST_CASE("G(q) is the gradient of the potential energy", "[dynamics]", float, double) {
  using S = TestType;
  const S e = test::fd_step<S>();
  test::for_random_models<S>(300, [&](const LegModel<S>& m, test::Sampler<S>& rnd) {
    const Vector2<S> q = rnd.angles();
    const Vector2<S> G = gravity(m, q);
    for (int k = 0; k < 2; ++k) {
      Vector2<S> dq = Vector2<S>::Zero();
      dq(k) = e;
      const S fd =
          (potential_energy(m, Vector2<S>(q + dq)) - potential_energy(m, Vector2<S>(q - dq))) /
          (S(2) * e);
      CHECK(near(G(k), fd, test::fd_tol<S>()));
    }
  });
}

TEMPLATE_TEST_CASE("Inverse dynamics of forward dynamics returns the torque", "[dynamics]", float,
                   double) {
  using S = TestType;
  test::for_random_models<S>(1000, [&](const LegModel<S>& m, test::Sampler<S>& rnd) {
    const Vector2<S> q = rnd.angles();
    const Vector2<S> qd = rnd.speeds();
    const Vector2<S> tau = rnd.torques();
    const Vector2<S> qdd = forward_dynamics(m, q, qd, tau);
    const Vector2<S> back = inverse_dynamics(m, q, qd, qdd);
    // Relative to the size of the terms that cancel (accelerations can reach 10^3 rad/s^2).
    const S scale = (mass_matrix(m, q) * qdd).norm() + tau.norm() + S(1);
    CHECK(std::abs(back(0) - tau(0)) <= S(10) * test::tol<S>() * scale);
    CHECK(std::abs(back(1) - tau(1)) <= S(10) * test::tol<S>() * scale);
    // And against Eigen's LU solve of the same system (the 2x2 closed form is not eq. 28).
    const Vector2<S> rhs = tau - coriolis(m, q, qd) - gravity(m, q) - friction(m, qd);
    const Vector2<S> lu = mass_matrix(m, q).partialPivLu().solve(rhs);
    CHECK((lu - qdd).norm() <= S(10) * test::tol<S>() * (qdd.norm() + S(1)));
  });
}

TEMPLATE_TEST_CASE("The pivot-M22 solve is backward stable and agrees with Cramer's rule",
                   "[dynamics]", float, double) {
  // solve_mass_matrix(M, r, 1 / M22) (the RK4 kernel's) against Eigen's LDL^T solve in long
  // double (another algorithm, 11 more bits), on random legs, angles and right-hand sides.
  using S = TestType;
  const S eps = std::numeric_limits<S>::epsilon();
  test::for_random_models<S>(2000, [&](const LegModel<S>& m, test::Sampler<S>& rnd) {
    const DynamicsCoefficients<S> k = coefficients(m);
    const Matrix2<S> M = mass_matrix(k, rnd.angles());
    const Vector2<S> r(rnd.uniform(-50, 50), rnd.uniform(-50, 50));
    const Vector2<S> a = solve_mass_matrix(M, r, S(1) / k.k5);
    // Backward stability: the residual is a few roundings of |M| |a| + |r|, per component.
    const Vector2<S> res = M * a - r;
    for (int j = 0; j < 2; ++j) {
      const S size = std::abs(M(j, 0) * a(0)) + std::abs(M(j, 1) * a(1)) + std::abs(r(j));
      CHECK(std::abs(res(j)) <= S(8) * eps * size);
    }
    // Forward error within the condition number's amplification of that.
    using L = long double;
    const Eigen::Matrix<L, 2, 2> ML = M.template cast<L>();
    const Eigen::Matrix<L, 2, 1> ref = ML.ldlt().solve(r.template cast<L>());
    const L cond = ML.norm() * ML.inverse().norm();
    const L err = (a.template cast<L>() - ref).norm();
    CHECK(err <= L(16) * L(eps) * cond * ref.norm());
    const Vector2<S> cramer = solve_mass_matrix(M, r);
    CHECK((cramer - a).norm() <= S(32) * eps * S(cond) * a.norm());
  });
}

TEMPLATE_TEST_CASE("Power balance dE/dt = qd.tau - qd.B.qd", "[dynamics][energy]", float, double) {
  using S = TestType;
  test::Sampler<S> rnd;
  // dE/dt along the flow, by a central difference of E along xdot = f(x, u); done in double so
  // that the float case checks the float dynamics, not float rounding in the difference.
  const double e = 1e-6;
  for (int i = 0; i < 300; ++i) {
    const LegModel<S> ms = rnd.model();
    const LegModeld m = ms.template cast<double>();
    const Vector2<S> q = rnd.angles();
    const Vector2<S> qd = rnd.speeds();
    const Vector2<S> tau = rnd.torques();
    const Vector2<S> qdd = forward_dynamics(ms, q, qd, tau);  // the scalar under test
    const Eigen::Vector2d qdbl = q.template cast<double>();
    const Eigen::Vector2d qddbl = qd.template cast<double>();
    const Eigen::Vector2d qdd_d = qdd.template cast<double>();
    auto energy_at = [&](double dt) {
      return total_energy(m, Eigen::Vector2d(qdbl + dt * qddbl),
                          Eigen::Vector2d(qddbl + dt * qdd_d));
    };
    const double dEdt = (energy_at(e) - energy_at(-e)) / (2 * e);
    const Eigen::Vector2d taud = tau.template cast<double>();
    const double power = qddbl.dot(taud) - qddbl.dot(friction(m, qddbl));
    const double scale = std::abs(qddbl.dot(taud)) + std::abs(qddbl.dot(friction(m, qddbl))) +
                         std::abs(kinetic_energy(m, qdbl, qddbl)) + 1;
    CHECK(std::abs(dEdt - power) <= (std::is_same_v<S, float> ? 2e-3 : 1e-6) * scale);
  }
}

TEMPLATE_TEST_CASE("Energy: T = 1/2 qd' M qd >= 0 and the hanging rest is the minimum of V",
                   "[dynamics][energy]", float, double) {
  using S = TestType;
  test::Sampler<S> rnd;
  const LegModel<S> m = test::paper_model<S>();
  const Vector2<S> rest(S(-kHalfPi), S(0));
  const S v_rest = potential_energy(m, rest);
  // V at rest = -(g1 + g2), the lowest point of both centres of mass.
  const DynamicsCoefficients<S> k = coefficients(m);
  CHECK(near(v_rest, -(k.g1 + k.g2), test::tol<S>()));
  for (int i = 0; i < 300; ++i) {
    const Vector2<S> q = rnd.angles();
    CHECK(kinetic_energy(m, q, rnd.speeds()) >= S(0));
    CHECK(potential_energy(m, q) >= v_rest - test::tol<S>());
  }
  // Gravity vanishes at the hanging rest, and the leg does not move there.
  const Vector2<S> g = gravity(m, rest);
  CHECK(std::abs(g(0)) < S(1e-4));
  CHECK(std::abs(g(1)) < S(1e-4));
}

TEMPLATE_TEST_CASE("float and double dynamics agree", "[dynamics]", float) {
  test::Sampler<double> rnd;
  for (int i = 0; i < 300; ++i) {
    const LegModeld md = rnd.model();
    const LegModelf mf = md.cast<float>();
    const Eigen::Vector2d q = rnd.angles(), qd = rnd.speeds(), tau = rnd.torques();
    const Eigen::Vector2d a = forward_dynamics(md, q, qd, tau);
    const Eigen::Vector2f af =
        forward_dynamics(mf, Eigen::Vector2f(q.cast<float>()), Eigen::Vector2f(qd.cast<float>()),
                         Eigen::Vector2f(tau.cast<float>()));
    CHECK((af.cast<double>() - a).norm() <= 1e-3 * (a.norm() + 1));
  }
}
