// simulate_linear() against the closed-form solution of a linear ODE with constant input,
//   x(t) = x0 + e^(At) (x(0) - x0) + int_0^t e^(As) ds (xdot0 + B (u - u0))
// (Eigen's matrix exponential, unsupported/Eigen/MatrixFunctions: Pade approximation with
// scaling and squaring, an algorithm independent of RK4 and CVODE), for RK4 in float and double
// and for CVODE; its steady state against the static gain K^-1 of the gravity torque; and the
// rejection of a linear model that is not finite.
#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <unsupported/Eigen/MatrixFunctions>

#include "exoleg/sim/simulate.hpp"
#include "support/test_support.hpp"
#ifdef EXOLEG_TEST_WITH_CVODE
#include "exoleg/sim/cvode.hpp"
#endif

using namespace exoleg;

namespace {

/// The closed-form state of the linear model at time t [s] for a constant torque u [N m], in
/// double: d/dt [x - x0; 1] = [A, f; 0, 0] [x - x0; 1] with f = xdot0 + B (u - u0), so the
/// state is the exponential of that 5 x 5 matrix times t applied to [x(0) - x0; 1] (no
/// inverse of A, which may be near singular away from the rest).
State<double> closed_form(const LinearDynamics<double>& l, const State<double>& x_start,
                          const Vector2<double>& u, double t) {
  Eigen::Matrix<double, 5, 5> Z = Eigen::Matrix<double, 5, 5>::Zero();
  Z.topLeftCorner<4, 4>() = l.A;
  Z.topRightCorner<4, 1>() = l.xdot0 + l.B * (u - l.u0);
  Eigen::Matrix<double, 5, 1> z0;
  z0 << x_start - l.x0, 1.0;
  const Eigen::Matrix<double, 5, 5> E = (Z * t).exp();
  return State<double>(l.x0 + (E * z0).head<4>());
}

/// The same linear model in double.
LinearDynamics<double> in_double(const LinearDynamics<float>& l) {
  StateSpace<double, 2> ss;
  ss.A = l.A.cast<double>();
  ss.B = l.B.cast<double>();
  ss.xdot0 = l.xdot0.cast<double>();
  ss.x0 = l.x0.cast<double>();
  ss.u0 = l.u0.cast<double>();
  return LinearDynamics<double>(ss);
}
LinearDynamics<double> in_double(const LinearDynamics<double>& l) { return l; }

/// A problem that starts away from the operating point, with a constant torque.
template <class S>
SimulationProblem<S> away_from(const State<S>& x0, const Vector2<S>& tau) {
  SimulationProblem<S> p;
  p.initial_state = x0;
  p.initial_state(0) += S(0.4);
  p.initial_state(1) += S(-0.3);
  p.initial_state(2) += S(0.7);
  p.torque.constant = tau;
  p.t_end = S(4);
  p.dt_out = S(0.05);
  return p;
}

}  // namespace

TEMPLATE_TEST_CASE("RK4 on a linear model follows the matrix exponential", "[simulate][linear][slow]",
                   float, double) {
  using S = TestType;
  test::Sampler<S> rng;
  int beyond_float = 0;
  for (int n = 0; n < 12; ++n) {
    const LegModel<S> m = rng.model();
    // Both linear models at the rest, and the exact one at a random state and torque (where
    // xdot0 != 0, so the affine term is exercised too).
    const State<S> xr = make_state<S>(rng.angles(), rng.speeds());
    const Vector2<S> ur = rng.torques();
    const StateSpace<S, 2> models[] = {linearize_at_rest(m), paper_style_state_space(m),
                                       linearize(m, xr, ur)};
    for (const StateSpace<S, 2>& ss : models) {
      const LinearDynamics<S> lin(ss);
      const Vector2<S> tau = ss.u0 + Vector2<S>(S(1.5), S(-0.4));
      const SimulationProblem<S> p = away_from(ss.x0, tau);
      // A step small against the fastest mode 1/|lambda| keeps RK4's error small.
      const double fastest = Eigen::EigenSolver<Matrix4<double>>(ss.A.template cast<double>())
                                 .eigenvalues()
                                 .cwiseAbs()
                                 .maxCoeff();
      const S step = static_cast<S>(std::min(1e-3, 0.05 / fastest));
      // A linearization at a random moving state can be unstable: where its exact solution
      // grows within t_end (like e^(Re(lambda) t)) beyond what float can square (the run
      // checks that the energy of each output is finite: |qd| of some 1e19 overflows it), there
      // is nothing to compare in float.
      const LinearDynamics<double> ld = in_double(lin);
      const double end_size =
          closed_form(ld, p.initial_state.template cast<double>(), tau.template cast<double>(),
                      static_cast<double>(p.t_end))
              .cwiseAbs()
              .maxCoeff();
      if (std::is_same_v<S, float> && !(end_size < 1e17)) {
        ++beyond_float;
        continue;
      }
      const Simulation<S> sim = simulate_linear(m, lin, p, Rk4Options<S>{step});
      INFO("model " << n << ": status " << static_cast<int>(sim.status) << " "
                    << sim.input_error.field << " " << sim.failure.flag_name << " at "
                    << sim.failure.t_reached << " s, step " << step << " s, exact end "
                    << end_size);
      REQUIRE(sim.ok());
      REQUIRE(sim.trajectory.size() == 81);
      double worst = 0.0;
      double scale = 1.0;
      for (std::size_t i = 0; i < sim.trajectory.size(); ++i) {
        const State<double> want =
            closed_form(ld, p.initial_state.template cast<double>(), tau.template cast<double>(),
                        static_cast<double>(sim.trajectory.time[i]));
        const State<double> got = sim.trajectory.state[i].template cast<double>();
        worst = std::max(worst, (got - want).cwiseAbs().maxCoeff());
        scale = std::max(scale, want.cwiseAbs().maxCoeff());
      }
      CHECK(worst <= (std::is_same_v<S, float> ? 1e-3 : 1e-8) * scale);
    }
  }
  // Of the 36 linear models, only a few of the random-state ones leave float's range.
  INFO(beyond_float << " of 36 models grow beyond float's range");
  CHECK(beyond_float <= 3);
}

TEST_CASE("A linear model settles at the static gain K^-1 dtau of the gravity torque",
          "[simulate][linear]") {
  // Both linear models of the rest share the steady state dq = K^-1 dtau, K = dG/dq.
  const LegModeld m = test::paper_model<double>();
  const Matrix2<double> K = gravity_jacobian(m, angles(hanging_rest<double>()));
  const Vector2<double> tau(2.0, 0.5);
  const Vector2<double> dq = K.fullPivLu().solve(tau);
  for (const StateSpace<double, 2>& ss : {linearize_at_rest(m), paper_style_state_space(m)}) {
    SimulationProblem<double> p = away_from(ss.x0, tau);
    p.t_end = 120.0;  // the slowest mode decays as e^(-0.07 t) or faster
    p.dt_out = 1.0;
    const Simulation<double> sim =
        simulate_linear(m, LinearDynamics<double>(ss), p, Rk4Options<double>{0.002});
    REQUIRE(sim.ok());
    const State<double>& x = sim.trajectory.state.back();
    CHECK(std::abs(x(0) - (ss.x0(0) + dq(0))) < 1e-3);
    CHECK(std::abs(x(2) - (ss.x0(2) + dq(1))) < 1e-3);
    CHECK(std::abs(x(1)) < 1e-3);
    CHECK(std::abs(x(3)) < 1e-3);
  }
}

TEMPLATE_TEST_CASE("A linear model that is not finite is rejected before the run",
                   "[simulate][linear]", float, double) {
  using S = TestType;
  const LegModel<S> m = test::paper_model<S>();
  LinearDynamics<S> lin(linearize_at_rest(m));
  lin.A(3, 2) = std::numeric_limits<S>::quiet_NaN();
  const Simulation<S> sim = simulate_linear(m, lin, SimulationProblem<S>{}, Rk4Options<S>{});
  CHECK(sim.status == SimulationStatus::invalid_input);
  CHECK(std::string(sim.input_error.field) == "linear_model");
  CHECK(sim.input_error.code == Errc::not_finite);
  CHECK(sim.trajectory.size() == 0);
  LinearDynamics<S> huge(linearize_at_rest(m));
  huge.u0(1) = S(1e30);
  const Simulation<S> big = simulate_linear(m, huge, SimulationProblem<S>{}, Rk4Options<S>{});
  CHECK(big.status == SimulationStatus::invalid_input);
  CHECK(big.input_error.code == Errc::out_of_range);
}

#ifdef EXOLEG_TEST_WITH_CVODE
TEST_CASE("CVODE on a linear model follows the matrix exponential, Jacobian A",
          "[simulate][linear][cvode]") {
  const LegModeld m = test::paper_model<double>();
  for (const StateSpace<double, 2>& ss : {linearize_at_rest(m), paper_style_state_space(m)}) {
    const LinearDynamics<double> lin(ss);
    const Vector2<double> tau(1.0, 0.3);
    const SimulationProblem<double> p = away_from(ss.x0, tau);
    for (const CvodeMethod method : {CvodeMethod::bdf, CvodeMethod::adams}) {
      CvodeOptions o;
      o.method = method;
      o.rtol = 1e-10;
      o.atol = 1e-12;
      const Simulation<double> sim = simulate_linear(m, lin, p, o);
      REQUIRE(sim.ok());
      double worst = 0.0;
      for (std::size_t i = 0; i < sim.trajectory.size(); ++i) {
        const State<double> want = closed_form(lin, p.initial_state, tau, sim.trajectory.time[i]);
        worst = std::max(worst, (sim.trajectory.state[i] - want).cwiseAbs().maxCoeff());
      }
      CHECK(worst < 1e-6);
      if (method == CvodeMethod::bdf) CHECK(sim.stats.jacobian_evals > 0);
    }
    LinearDynamics<double> bad = lin;
    bad.B(1, 0) = std::numeric_limits<double>::infinity();
    const Simulation<double> rejected = simulate_linear(m, bad, p, CvodeOptions{});
    CHECK(rejected.status == SimulationStatus::invalid_input);
    CHECK(std::string(rejected.input_error.field) == "linear_model");
  }
}
#endif
