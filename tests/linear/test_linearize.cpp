// Linearization checked against independent computations: the analytic Jacobians against
// Eigen's AutoDiff (the model instantiated on AutoDiffScalar) and against central finite
// differences; the exact model at rest against M, dG/dq and the friction directly; the
// paper-style model against the paper's printed eq. 31 and section-4 matrices; and the linear
// model against the nonlinear one for small deviations (error quadratic in the deviation).
#include <Eigen/Core>
// AutoDiff needs Eigen/Core first.
#include <catch2/catch.hpp>
#include <cmath>
#include <unsupported/Eigen/AutoDiff>

#include "exoleg/linear/analysis.hpp"
#include "exoleg/exoleg.hpp"
#include "support/test_support.hpp"

using namespace exoleg;
using exoleg::test::near;

namespace {

/// Random state: angles in one turn, speeds up to 10 rad/s.
template <class S>
State<S> random_state(test::Sampler<S>& rnd) {
  return make_state(rnd.angles(), rnd.speeds());
}

/// Tolerance scale of entry (i, j): Jacobian rows of the accelerations reach 10^3 and cancel,
/// so compare relative to the largest entry of the row (and at least 1).
template <class S, int C>
S row_scale(const Eigen::Matrix<S, 4, C>& J, int i) {
  return std::max(S(1), J.row(i).cwiseAbs().maxCoeff());
}

}  // namespace

TEMPLATE_TEST_CASE("Analytic Jacobians equal Eigen AutoDiff of the model", "[linearize][autodiff]",
                   float, double) {
  using S = TestType;
  using AD = Eigen::AutoDiffScalar<Eigen::Matrix<S, 6, 1>>;
  test::for_random_models<S>(500, [&](const LegModel<S>& m, test::Sampler<S>& rnd) {
    const State<S> x = random_state(rnd);
    const Vector2<S> u = rnd.torques();
    // The whole model on the AutoDiff scalar: derivatives w.r.t. [x, u] by forward mode.
    const LegModel<AD> mad = m.template cast<AD>();
    State<AD> xad;
    Vector2<AD> uad;
    for (int i = 0; i < 4; ++i) xad(i) = AD(x(i), 6, i);
    for (int i = 0; i < 2; ++i) uad(i) = AD(u(i), 6, 4 + i);
    const State<AD> f = state_derivative(mad, xad, uad);
    const StateJacobians<S> J = state_jacobians(m, x, u);
    for (int i = 0; i < 4; ++i) {
      for (int j = 0; j < 4; ++j) {
        CHECK(std::abs(J.A(i, j) - f(i).derivatives()(j)) <=
              S(10) * test::tol<S>() * row_scale(J.A, i));
      }
      for (int j = 0; j < 2; ++j) {
        CHECK(std::abs(J.B(i, j) - f(i).derivatives()(4 + j)) <=
              S(10) * test::tol<S>() * row_scale(J.B, i));
      }
      // The value part is the plain model.
      CHECK(near(f(i).value(), state_derivative(m, x, u)(i), S(10) * test::tol<S>()));
    }
  });
}

TEMPLATE_TEST_CASE("Analytic Jacobians equal central finite differences", "[linearize]", float,
                   double) {
  using S = TestType;
  const S h = test::fd_step<S>();
  test::for_random_models<S>(500, [&](const LegModel<S>& m, test::Sampler<S>& rnd) {
    const State<S> x = random_state(rnd);
    const Vector2<S> u = rnd.torques();
    const StateJacobians<S> J = state_jacobians(m, x, u);
    for (int j = 0; j < 4; ++j) {
      State<S> dx = State<S>::Zero();
      dx(j) = h;
      const State<S> fd =
          (state_derivative(m, State<S>(x + dx), u) - state_derivative(m, State<S>(x - dx), u)) /
          (S(2) * h);
      for (int i = 0; i < 4; ++i) {
        CHECK(std::abs(J.A(i, j) - fd(i)) <= test::fd_tol<S>() * row_scale(J.A, i));
      }
    }
    for (int j = 0; j < 2; ++j) {
      Vector2<S> du = Vector2<S>::Zero();
      du(j) = h;
      const State<S> fd = (state_derivative(m, x, Vector2<S>(u + du)) -
                           state_derivative(m, x, Vector2<S>(u - du))) /
                          (S(2) * h);
      for (int i = 0; i < 4; ++i) {
        CHECK(std::abs(J.B(i, j) - fd(i)) <= test::fd_tol<S>() * row_scale(J.B, i));
      }
    }
  });
}

TEMPLATE_TEST_CASE("Exact linearization at an equilibrium is [0 I, -M^-1 K, -M^-1 Bf]",
                   "[linearize]", float, double) {
  // At rest (qd = 0, qdd = 0) the Coriolis terms and dM/dq qdd vanish, so A's lower rows are
  // -M^-1 dG/dq and -M^-1 diag(b): built here from mass_matrix and gravity_jacobian alone.
  using S = TestType;
  test::for_random_models<S>(200, [&](const LegModel<S>& m, test::Sampler<S>& rnd) {
    const Vector2<S> q = rnd.angles();
    const Vector2<S> tau = gravity(m, q);  // the torque that holds q: an equilibrium
    const StateSpace<S, 2> ss = linearize(m, make_state(q, Vector2<S>::Zero().eval()), tau);
    const Matrix2<S> Minv = mass_matrix(m, q).inverse();
    const Matrix2<S> AK = -Minv * gravity_jacobian(m, q);
    const Matrix2<S> AB = -Minv * Matrix2<S>(m.friction.asDiagonal());
    for (int i = 0; i < 2; ++i) {
      for (int j = 0; j < 2; ++j) {
        const S sc = std::max(S(1), ss.A.row(2 * i + 1).cwiseAbs().maxCoeff());
        CHECK(std::abs(ss.A(2 * i + 1, 2 * j) - AK(i, j)) <= S(10) * test::tol<S>() * sc);
        CHECK(std::abs(ss.A(2 * i + 1, 2 * j + 1) - AB(i, j)) <= S(10) * test::tol<S>() * sc);
        CHECK(std::abs(ss.B(2 * i + 1, j) - Minv(i, j)) <=
              S(10) * test::tol<S>() * std::max(S(1), Minv.cwiseAbs().maxCoeff()));
      }
    }
    CHECK(ss.xdot0.norm() <= S(100) * test::tol<S>() * (tau.norm() + S(1)));
    CHECK(ss.C == output_matrix<S, 2>());
    CHECK(ss.D.isZero());
  });
}

TEST_CASE("Output matrices: the paper's C (angles) and the full state", "[linearize]") {
  const Eigen::Matrix<double, 2, 4> C2 = output_matrix<double, 2>();
  Eigen::Matrix<double, 2, 4> paper;  // eq. 24, second line
  paper << 1, 0, 0, 0, 0, 0, 1, 0;
  CHECK(C2 == paper);
  const State<double> x(0.1, 0.2, 0.3, 0.4);
  CHECK((output_matrix<double, 4>() * x - x).norm() == 0.0);
  CHECK((C2 * x - Eigen::Vector2d(0.1, 0.3)).norm() == 0.0);
}

namespace {

/// |value - printed| <= half a unit of the printed last digit.
bool printed(double value, double paper, double half_unit) {
  return std::abs(value - paper) <= half_unit * (1 + 1e-9);
}

/// The paper prints M11(0) as the sum 0.8133 + 0.2706 of two 4-decimal numbers, so it knows
/// M11(0) only within [1.0838, 1.0840]. An entry that depends on M11(0) is reproduced when the
/// printed number lies between its values at both ends (widened by half a printed unit).
template <class F>
bool within_m11_range(F entry, double paper, double half_unit) {
  const double a = entry(1.0838);
  const double b = entry(1.0840);
  return paper >= std::min(a, b) - half_unit && paper <= std::max(a, b) + half_unit;
}

PaperStyleInertia<double> paper_inertia(const LegModeld& m, double m11) {
  return PaperStyleInertia<double>{m11, paper_style_inertia(m).m22};
}

}  // namespace

TEST_CASE("Paper-style model reproduces eq. 31 for test 1", "[linearize][paper]") {
  const LegModeld m = test::paper_model<double>();
  const StateSpace<double, 2> ps = paper_style_state_space(m);
  // Row 4 and B(4,2): eq. 5 M22 = 0.0566 (docs/model.md, errata 4 and 5); printed to 4 decimals.
  CHECK(printed(ps.A(3, 0), -50.1722, 5e-5));  // eq. 31, A(4,1)
  CHECK(ps.A(3, 1) == 0.0);
  CHECK(printed(ps.A(3, 2), -50.1722, 5e-5));  // eq. 31, A(4,3)
  // eq. 31 prints A(4,4) = -5.3099; the observability matrix O2 and Co2 use -5.3049, which is
  // b2 / M22: -5.3099 is a misprint (docs/linearization.md, errata).
  CHECK(printed(ps.A(3, 3), -5.3049, 5e-5));
  CHECK(!printed(ps.A(3, 3), -5.3099, 5e-5));
  CHECK(printed(ps.B(3, 1), 17.6830, 5e-5));  // eq. 31, B(4,2)
  CHECK(ps.B(3, 0) == 0.0);
  CHECK(ps.B(1, 1) == 0.0);
  // Structure of eq. 24: kinematic rows, no coupling of w2 into row 2, C picks the angles.
  CHECK(ps.A(0, 1) == 1.0);
  CHECK(ps.A(2, 3) == 1.0);
  CHECK(ps.A(1, 3) == 0.0);
  CHECK(ps.A.row(0).sum() == 1.0);
  CHECK(ps.A.row(2).sum() == 1.0);

  // Row 2 and B(2,1) with the paper's own M11(0) = 0.8133 + 0.2706 = 1.0839 (after eq. 25).
  auto row2 = [&](int col) {
    return [&m, col](double m11) {
      return paper_style_state_space(m, paper_inertia(m, m11)).A(1, col);
    };
  };
  CHECK(within_m11_range(row2(0), -20.2072, 5e-5));  // eq. 31, A(2,1)
  CHECK(within_m11_range(row2(1), -0.2768, 5e-5));   // eq. 31, A(2,2)
  CHECK(within_m11_range(row2(2), -2.6176, 5e-5));   // eq. 31, A(2,3)
  CHECK(within_m11_range(
      [&m](double m11) { return paper_style_state_space(m, paper_inertia(m, m11)).B(1, 0); },
      0.9225, 5e-5));  // eq. 31, B(2,1)

  // With exoleg's own M11(0) from eq. 5 (1.0789), row 2 is about 0.5 % larger in magnitude.
  const double rel = ps.A(1, 0) / -20.2072 - 1;
  CHECK(rel > 0.003);
  CHECK(rel < 0.007);
  CHECK(std::abs(paper_style_inertia(m).m11_at_zero - 1.0839) > 0.003);
}

TEST_CASE("Paper-style controllability and observability matrices of section 4",
          "[linearize][analysis][paper]") {
  const LegModeld m = test::paper_model<double>();
  // Co1 = [b1, A b1, A^2 b1, A^3 b1], section 4, printed to 4 decimals; it depends on M11(0).
  const double co1[4][4] = {{0, 0.9225, -0.2553, -18.5714},
                            {0.9225, -0.2553, -18.5714, 10.2993},
                            {0, 0, 0, -46.2861},
                            {0, 0, -46.2861, 258.3534}};
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j) {
      auto entry = [&m, i, j](double m11) {
        const StateSpace<double, 2> ps = paper_style_state_space(m, paper_inertia(m, m11));
        return input_controllability_matrix(ps.A, ps.B, 0)(i, j);
      };
      INFO("Co1(" << i + 1 << "," << j + 1 << ")");
      CHECK(within_m11_range(entry, co1[i][j], 5e-5));
    }
  }
  // Co2, printed to 1 decimal.
  const double co2[4][4] = {{0, 0, 0, -46.3},
                            {0, 0, -46.3, 258.4},
                            {0, 17.7, -93.8, -389.6},
                            {17.7, -93.8, -389.6, 6773.1}};
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j) {
      auto entry = [&m, i, j](double m11) {
        const StateSpace<double, 2> ps = paper_style_state_space(m, paper_inertia(m, m11));
        return input_controllability_matrix(ps.A, ps.B, 1)(i, j);
      };
      INFO("Co2(" << i + 1 << "," << j + 1 << ")");
      CHECK(within_m11_range(entry, co2[i][j], 0.05));
    }
  }
  // O2 = [c2; c2 A; c2 A^2; c2 A^3], printed to 4 decimals; independent of M11(0). The paper
  // prints O2(4,1) = -266.1583: it is (-5.3049)(-50.1722) = +266.1583 (a sign misprint).
  const StateSpace<double, 2> ps = paper_style_state_space(m);
  const Matrix4<double> O2 = output_observability_matrix<double, 2>(ps.A, ps.C, 1);
  const double o2[4][4] = {{0, 0, 1, 0},
                           {0, 0, 0, 1},
                           {-50.1722, 0, -50.1722, -5.3049},
                           {+266.1583, -50.1722, 266.1583, -22.0303}};
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j) {
      INFO("O2(" << i + 1 << "," << j + 1 << ")");
      // The product of two 4-decimal numbers: allow the propagated half unit.
      CHECK(std::abs(O2(i, j) - o2[i][j]) <= 5e-5 * (1 + 2 * std::abs(o2[i][j]) / 50));
    }
  }
  CHECK(std::abs(O2(3, 0) - -266.1583) > 500);  // the printed sign is wrong
  // O1 = [c1; c1 A; c1 A^2; c1 A^3], printed to 4 decimals; it depends on M11(0).
  const double o1[4][4] = {{1, 0, 0, 0},
                           {0, 1, 0, 0},
                           {-20.2072, -0.2768, -2.6176, 0},
                           {5.5926, -20.1306, 0.7244, -2.6176}};
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j) {
      auto entry = [&m, i, j](double m11) {
        const StateSpace<double, 2> p = paper_style_state_space(m, paper_inertia(m, m11));
        return output_observability_matrix<double, 2>(p.A, p.C, 0)(i, j);
      };
      INFO("O1(" << i + 1 << "," << j + 1 << ")");
      CHECK(within_m11_range(entry, o1[i][j], 5e-5));
    }
  }
}

TEST_CASE("Exact and paper-style models differ at rest (docs/model.md, erratum 5)", "[linearize][paper]") {
  const LegModeld m = test::paper_model<double>();
  const StateSpace<double, 2> ex = linearize_at_rest(m);
  const StateSpace<double, 2> ps = paper_style_state_space(m);
  // The exact model couples the joints through M12 = k3 + k4 = 0.19 kg m^2: the ankle torque
  // accelerates the knee, and B(2,2) is far from the paper-style 0.
  CHECK(std::abs(ex.B(1, 1)) > 1.0);
  CHECK(ps.B(1, 1) == 0.0);
  // Both are the same where the coupling does not enter: the kinematic rows.
  CHECK(ex.A.row(0) == ps.A.row(0));
  CHECK(ex.A.row(2) == ps.A.row(2));
  // Both are linearizations of the same potential at the same point, so both are stable and
  // both have zero drift.
  CHECK(ex.xdot0.norm() < 1e-12);
  CHECK(ps.xdot0.norm() == 0.0);
}

TEMPLATE_TEST_CASE("Linear model matches the nonlinear one to second order in the deviation",
                   "[linearize][simulation]", float, double) {
  // Both models by RK4 from x0 + eps d over 1 s (with a small torque step eps v); the gap
  // between them is the neglected higher-order term. At a held equilibrium it is second order:
  // halving eps divides it by ~4. At the hanging rest it is third order (ratio ~1/8): the
  // mirror image t1 -> -pi - t1, t2 -> -t2, tau -> -tau maps the leg's motions onto motions, so
  // f is odd about the rest and has no second-order term there.
  using S = TestType;
  const LegModel<S> m = test::paper_model<S>();
  struct Case {
    State<S> x0;
    S ratio_min, ratio_max;
  };
  const bool is_float = std::is_same_v<S, float>;
  const Case cases[2] = {
      {make_state(Vector2<S>(S(-1.0), S(0.6)), Vector2<S>::Zero().eval()), S(0.2), S(0.3)},
      {hanging_rest<S>(), S(0.1), is_float ? S(0.17) : S(0.15)}};
  for (const Case& c : cases) {
    const State<S> x0 = c.x0;
    const Vector2<S> u0 = gravity(m, angles(x0));  // the torque that holds x0
    const StateSpace<S, 2> ss = linearize(m, x0, u0);
    const LinearDynamics<S> lin(ss);
    auto nonlinear = [&m](S, const State<S>& x, const Vector2<S>& u) noexcept {
      return state_derivative(m, x, u);
    };
    const State<S> d(S(1), S(-0.5), S(-0.8), S(1.2));
    const Vector2<S> v(S(0.5), S(-0.1));
    const S h = S(1e-3);
    const int steps = 1000;
    // float: rounding over 1000 steps (~1e-5 rad) must stay below the smallest gap.
    const S eps0 = is_float ? S(0.08) : S(0.02);
    S gap[3];
    for (int k = 0; k < 3; ++k) {
      const S eps = eps0 / static_cast<S>(1 << k);
      const State<S> xn = rk4_integrate(nonlinear, S(0), State<S>(x0 + eps * d),
                                        Vector2<S>(u0 + eps * v), h, steps);
      const State<S> dxl =
          rk4_integrate(lin, S(0), State<S>(eps * d), Vector2<S>(eps * v), h, steps);
      gap[k] = (xn - (x0 + dxl)).norm();
      CHECK(gap[k] > S(0));
      CHECK(gap[k] < eps * S(0.3));  // small against the deviation itself
    }
    for (int k = 0; k < 2; ++k) {
      const S ratio = gap[k + 1] / gap[k];
      INFO("x0 " << x0.transpose() << ": gap " << gap[k] << " -> " << gap[k + 1] << " ratio "
                 << ratio);
      CHECK(ratio > c.ratio_min);
      CHECK(ratio < c.ratio_max);
    }
  }
}
