// The CVODE backend against RK4 and against physics: agreement on the release, RK4's order
// against a much finer CVODE run, energy conservation, dissipation, settling at the static
// equilibria, the analytic Jacobian callback, statistics, and every failure path.
#ifdef EXOLEG_TEST_WITH_CVODE
#include "exoleg/sim/cvode.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <stdexcept>

#include "exoleg/core/constants.hpp"
#include "exoleg/linear/equilibria.hpp"
#include "support/release.hpp"
#include "support/test_support.hpp"

using namespace exoleg;
using exoleg::test::release;

namespace {

CvodeOptions cvode(CvodeMethod method, double rtol, double atol) {
  CvodeOptions o;
  o.method = method;
  o.rtol = rtol;
  o.atol = atol;
  return o;
}

/// The range of the potential energy over all configurations, max V - min V = 2 (g1 + g2).
double potential_energy_range(const LegModeld& m) {
  const DynamicsCoefficients<double> k = coefficients(m);
  return 2.0 * (k.g1 + k.g2);
}

}  // namespace

TEST_CASE("CVODE BDF, CVODE Adams and a fine RK4 agree on the release experiment", "[cvode]") {
  const LegModeld m = test::paper_model<double>();
  const SimulationProblem<double> p = release(10.0, 0.01);
  const Simulation<double> bdf = simulate(m, p, cvode(CvodeMethod::bdf, 1e-10, 1e-12));
  const Simulation<double> adams = simulate(m, p, cvode(CvodeMethod::adams, 1e-10, 1e-12));
  const Simulation<double> rk4 = simulate(m, p, Rk4Options<double>{1e-3});
  REQUIRE(bdf.ok());
  REQUIRE(adams.ok());
  REQUIRE(rk4.ok());
  REQUIRE(bdf.trajectory.size() == 1001);
  REQUIRE(rk4.trajectory.size() == 1001);
  double worst_rk4 = 0.0;
  double worst_adams = 0.0;
  for (std::size_t i = 0; i < bdf.trajectory.size(); ++i) {
    CHECK(bdf.trajectory.time[i] == rk4.trajectory.time[i]);
    worst_rk4 = std::max(worst_rk4, (bdf.trajectory.state[i] - rk4.trajectory.state[i]).norm());
    worst_adams =
        std::max(worst_adams, (bdf.trajectory.state[i] - adams.trajectory.state[i]).norm());
  }
  INFO("max |x_bdf - x_rk4| = " << worst_rk4 << ", max |x_bdf - x_adams| = " << worst_adams);
  CHECK(worst_rk4 < 1e-6);
  CHECK(worst_adams < 1e-6);
  CHECK(bdf.stats.method == std::string("cvode-bdf"));
  CHECK(adams.stats.method == std::string("cvode-adams"));
}

TEMPLATE_TEST_CASE("RK4's error against a much finer CVODE run falls 16-fold per halved step",
                   "[cvode][rk4]", float, double) {
  using S = TestType;
  const LegModeld md = test::paper_model<double>();
  const Simulation<double> ref =
      simulate(md, release(1.0, 1.0), cvode(CvodeMethod::bdf, 1e-13, 1e-14));
  REQUIRE(ref.ok());
  const State<double> x_ref = ref.trajectory.state.back();
  const LegModel<S> m = md.cast<S>();
  auto error = [&](double h) {
    SimulationProblem<S> p;
    p.t_end = S(1);
    p.dt_out = S(1);
    const Simulation<S> s = simulate(m, p, Rk4Options<S>{static_cast<S>(h)});
    REQUIRE(s.ok());
    return (s.trajectory.state.back().template cast<double>() - x_ref).norm();
  };
  // Float rounding (~1e-6 after hundreds of steps) sets the smallest useful step: at h = 0.01
  // the error (1.7e-6) is partly rounding, and its ratio is no longer the method's.
  const double h = std::is_same_v<S, float> ? 0.08 : 0.02;
  const double e1 = error(h);
  const double e2 = error(h / 2);
  const double e4 = error(h / 4);
  INFO("errors " << e1 << " " << e2 << " " << e4);
  CHECK(e1 / e2 > 13.0);
  CHECK(e1 / e2 < 20.0);
  CHECK(e2 / e4 > (std::is_same_v<S, float> ? 12.0 : 13.0));
  CHECK(e2 / e4 < 20.0);
}

TEST_CASE("Without friction and torque, CVODE BDF at rtol 1e-10 conserves energy",
          "[cvode][energy]") {
  ModelOptions<double> o;
  o.friction_knee = 0.0;
  o.friction_ankle = 0.0;
  const LegModeld m = make_leg_model<double>(Subject<double>{1.90, 90.0}, o);
  const double scale = potential_energy_range(m);  // 43.8 J for test 1
  for (const CvodeMethod method : {CvodeMethod::bdf, CvodeMethod::adams}) {
    const Simulation<double> s = simulate(m, release(10.0, 0.01), cvode(method, 1e-10, 1e-12));
    REQUIRE(s.ok());
    double drift = 0.0;
    for (const double e : s.trajectory.energy) {
      drift = std::max(drift, std::abs(e - s.trajectory.energy.front()));
    }
    INFO(s.stats.method << ": max |E(t) - E(0)| = " << drift << " J, scale " << scale << " J");
    CHECK(drift < 1e-8 * scale);
  }
}

TEST_CASE("With friction the energy never increases, with or without torque", "[cvode][energy]") {
  const LegModeld m = test::paper_model<double>();
  const Simulation<double> s =
      simulate(m, release(20.0, 0.005), cvode(CvodeMethod::bdf, 1e-10, 1e-12));
  REQUIRE(s.ok());
  const std::vector<double>& E = s.trajectory.energy;
  // dE/dt = -qd.B.qd <= 0 (power balance with tau = 0); the slack is the solver tolerance.
  for (std::size_t i = 1; i < E.size(); ++i) CHECK(E[i] <= E[i - 1] + 1e-9);
  CHECK(E.back() < E.front() - 1.0);  // and it really dissipates
  // With a constant torque the conserved quantity is E - tau.q (the torque's potential).
  SimulationProblem<double> p = release(20.0, 0.005);
  p.torque.constant = Vector2<double>(6.0, 0.8);
  const Simulation<double> t = simulate(m, p, cvode(CvodeMethod::bdf, 1e-10, 1e-12));
  REQUIRE(t.ok());
  double previous = 1e300;
  for (std::size_t i = 0; i < t.trajectory.size(); ++i) {
    const State<double>& x = t.trajectory.state[i];
    const double h = t.trajectory.energy[i] - p.torque.constant.dot(angles(x));
    CHECK(h <= previous + 1e-9);
    previous = h;
  }
}

TEST_CASE("The damped release settles at the hanging rest, constant torques at G(q) = tau",
          "[cvode][equilibrium]") {
  const LegModeld m = test::paper_model<double>();
  const Simulation<double> rest = simulate(m, release(200.0, 1.0), CvodeOptions{});
  REQUIRE(rest.ok());
  const State<double> x = rest.trajectory.state.back();
  CHECK(std::abs(x(0) + kHalfPi) < 1e-6);
  CHECK(std::abs(x(2)) < 1e-6);
  CHECK(std::abs(x(1)) < 1e-6);
  CHECK(std::abs(x(3)) < 1e-6);
  // Torques inside the equilibrium bounds (g1 = 19.07, g2 = 2.84 N m).
  const Vector2<double> torques[] = {{6.0, 0.0}, {14.0, 0.0}, {0.0, 1.2}, {0.0, 2.0}, {-5.0, 1.5}};
  for (const Vector2<double>& tau : torques) {
    SimulationProblem<double> p = release(200.0, 1.0);
    p.torque.constant = tau;
    const Simulation<double> s = simulate(m, p, CvodeOptions{});
    REQUIRE(s.ok());
    const Result<Vector2<double>> q_eq = try_stable_equilibrium(m, tau);
    REQUIRE(q_eq.ok());
    const State<double> xe = s.trajectory.state.back();
    // A link that went over the top ends a whole number of turns away.
    const Vector2<double> d = angles(xe) - q_eq.value();
    const double two_pi = kTwoPi;
    INFO("tau = " << tau.transpose() << ", settled " << angles(xe).transpose() << ", q* "
                  << q_eq.value().transpose());
    CHECK(std::abs(d(0) - two_pi * std::round(d(0) / two_pi)) < 1e-5);
    CHECK(std::abs(d(1) - two_pi * std::round(d(1) / two_pi)) < 1e-5);
    CHECK(velocities(xe).norm() < 1e-5);
  }
}

namespace {
/// The Jacobian CVODE receives for the leg `m` (N joints) under `torque`, against central
/// differences of the right-hand side CVODE receives, at the state x and time t.
template <class Model, int N>
void check_cvode_jacobian(const Model& m, const TorqueInput<double, N>& torque,
                          const JointState<double, N>& x, double t) {
  SUNContext ctx_raw = nullptr;
  REQUIRE(SUNContext_Create(nullptr, &ctx_raw) == 0);
  const detail::CvodeContext ctx(ctx_raw);
  const detail::CvodeVector y(N_VNew_Serial(2 * N, ctx.get()));
  const detail::CvodeVector f(N_VNew_Serial(2 * N, ctx.get()));
  const detail::CvodeMatrix J(SUNDenseMatrix(2 * N, 2 * N, ctx.get()));
  detail::CvodeUserData<Model, N> ud;
  ud.model = &m;
  ud.torque = &torque;
  auto rhs = [&](const JointState<double, N>& z) {
    Eigen::Map<JointState<double, N>>(N_VGetArrayPointer(y.get())) = z;
    REQUIRE(detail::cvode_rhs<Model, N>(t, y.get(), f.get(), &ud) == 0);
    return detail::state_of<N>(f.get());
  };
  rhs(x);
  REQUIRE(detail::cvode_jacobian<Model, N>(t, y.get(), f.get(), J.get(), &ud, nullptr, nullptr,
                                           nullptr) == 0);
  for (int j = 0; j < 2 * N; ++j) {
    const double h = test::fd_step<double>() * std::max(1.0, std::abs(x(j)));
    JointState<double, N> xp = x;
    JointState<double, N> xm = x;
    xp(j) += h;
    xm(j) -= h;
    const JointState<double, N> col = (rhs(xp) - rhs(xm)) / (2 * h);
    for (int i = 0; i < 2 * N; ++i) {
      const double analytic = SUNDenseMatrix_Column(J.get(), j)[i];
      INFO("d f" << i << " / d x" << j);
      CHECK(std::abs(analytic - col(i)) <= 1e-5 * std::max(1.0, std::abs(col(i))));
    }
  }
}
}  // namespace

TEST_CASE("The Jacobian CVODE receives matches finite differences of its right-hand side",
          "[cvode][jacobian]") {
  test::Sampler<double> rnd;
  for (int trial = 0; trial < 200; ++trial) {
    INFO("trial " << trial);
    const LegModeld m = rnd.model();
    TorqueInput<double> torque;
    torque.constant = rnd.torques();
    if (trial % 2 == 1) {  // a PD law: the Jacobian adds B dtau/dx (by differences here)
      const double kp = rnd.uniform(0, 50);
      const double kd = rnd.uniform(0, 5);
      torque.law = [kp, kd](double t, const State<double>& x) {
        return Vector2<double>(-kp * (x(0) + 1.0) - kd * x(1) + std::sin(t),
                               -kp * x(2) * x(2) - kd * x(3));
      };
    }
    const State<double> x = make_state<double>(rnd.angles(), rnd.speeds());
    const double t = rnd.uniform(0, 10);
    check_cvode_jacobian(m, torque, x, t);
    // The same state and law on the 3-link leg of the same subject (the hip at 0.3 rad/s).
    const LegChain<double, 3> c3 =
        try_make_leg_chain3(Subject<double>{1.75, 70.0}, ThreeLinkOptions<double>{}).value();
    TorqueInput<double, 3> torque3;
    torque3.constant << 1.0, torque.constant;
    if (torque.law) {
      torque3.law = [&torque](double tt, const JointState<double, 3>& z) {
        const Vector2<double> knee_ankle = torque.law(tt, z.tail<4>());
        return Eigen::Vector3d(-2.0 * z(0), knee_ankle(0), knee_ankle(1));
      };
    }
    JointState<double, 3> x3;
    x3 << -1.2, 0.3, x;
    check_cvode_jacobian(c3, torque3, x3, t);
  }
}

TEST_CASE("CVODE uses the analytic Jacobian and does not step to hit output times",
          "[cvode][stats]") {
  const LegModeld m = test::paper_model<double>();
  const Simulation<double> coarse = simulate(m, release(10.0, 1.0), CvodeOptions{});
  const Simulation<double> dense = simulate(m, release(10.0, 1e-4), CvodeOptions{});
  REQUIRE(coarse.ok());
  REQUIRE(dense.ok());
  CHECK(dense.trajectory.size() == 100001);
  CHECK(coarse.stats.jacobian_evals > 0);
  CHECK(coarse.stats.fd_jacobian_rhs_evals == 0);  // no difference quotients of the rhs
  CHECK(coarse.stats.steps > 100);
  // 100000 output times cost (almost) no extra steps: outputs come from the interpolant.
  CHECK(dense.stats.steps < coarse.stats.steps * 11 / 10);
  CHECK(coarse.stats.t_reached == 10.0);
  // The same trajectory, sampled differently.
  CHECK((dense.trajectory.state.back() - coarse.trajectory.state.back()).norm() < 1e-6);
}

TEST_CASE("A torque law: CVODE with its analytic Jacobian, with differences, and RK4 agree",
          "[cvode]") {
  const LegModeld m = test::paper_model<double>();
  SimulationProblem<double> p = release(5.0, 0.05);
  // A PD law holding the shank at -45 deg and the foot aligned, plus gravity compensation.
  const double kp = 30.0;
  const double kd = 3.0;
  p.torque.law = [&m, kp, kd](double, const State<double>& x) {
    return Vector2<double>(
        gravity(m, angles(x)) +
        Vector2<double>(-kp * (x(0) + kHalfPi / 2) - kd * x(1), -kp * x(2) - kd * x(3)));
  };
  const Simulation<double> fd = simulate(m, p, cvode(CvodeMethod::bdf, 1e-10, 1e-12));
  p.torque.jacobian = [&m, kp, kd](double, const State<double>& x) {
    const Vector2<double> q = angles(x);
    const DynamicsCoefficients<double> k = coefficients(m);
    const double s12 = k.g2 * std::sin(q(0) + q(1));
    Matrix24<double> J;
    J << -k.g1 * std::sin(q(0)) - s12 - kp, -kd, -s12, 0, -s12, 0, -s12 - kp, -kd;
    return J;
  };
  const Simulation<double> an = simulate(m, p, cvode(CvodeMethod::bdf, 1e-10, 1e-12));
  const Simulation<double> rk = simulate(m, p, Rk4Options<double>{1e-3});
  REQUIRE(fd.ok());
  REQUIRE(an.ok());
  REQUIRE(rk.ok());
  CHECK((an.trajectory.state.back() - fd.trajectory.state.back()).norm() < 1e-7);
  CHECK((an.trajectory.state.back() - rk.trajectory.state.back()).norm() < 1e-6);
  CHECK(an.trajectory.state.back()(0) == Approx(-kHalfPi / 2).margin(1e-3));
  // The recorded torque is the law's output at the recorded state.
  CHECK((an.trajectory.torque[10] - p.torque.law(0.5, an.trajectory.state[10])).norm() < 1e-12);
}

TEST_CASE("CVODE failures come back with the flag name, the time reached, no complete result",
          "[cvode][failure]") {
  const LegModeld m = test::paper_model<double>();
  SECTION("max_steps = 10: CV_TOO_MUCH_WORK") {
    CvodeOptions o;
    o.max_steps = 10;
    const Simulation<double> s = simulate(m, release(10.0, 0.001), o);
    CHECK(s.status == SimulationStatus::integrator_failure);
    CHECK(s.failure.flag == CV_TOO_MUCH_WORK);
    CHECK(s.failure.flag_name == "CV_TOO_MUCH_WORK");
    CHECK(s.failure.t_reached > 0.0);
    CHECK(s.failure.t_reached < 10.0);
    CHECK(s.stats.steps <= 10);
    CHECK(s.trajectory.size() < 10001);
    CHECK(s.trajectory.time.back() <= s.failure.t_reached);
    CHECK_THROWS_AS(require_complete(s), IntegrationError);
    try {
      require_complete(s);
    } catch (const IntegrationError& e) {
      CHECK(std::string(e.what()).find("CV_TOO_MUCH_WORK") != std::string::npos);
    }
  }
  SECTION("tolerances below machine precision: CV_TOO_MUCH_ACC") {
    const Simulation<double> s =
        simulate(m, release(1.0, 0.1), cvode(CvodeMethod::bdf, 0.0, 1e-300));
    CHECK(s.status == SimulationStatus::integrator_failure);
    CHECK(s.failure.flag_name == "CV_TOO_MUCH_ACC");
    CHECK(s.failure.message.find("too much accuracy") != std::string::npos);
  }
  SECTION("a throwing torque law: CV_RHSFUNC_FAIL with the law's message") {
    SimulationProblem<double> p = release(1.0, 0.1);
    p.torque.law = [](double t, const State<double>&) {
      if (t > 0.5) throw std::runtime_error("sensor lost");
      return Vector2<double>(0.0, 0.0);
    };
    const Simulation<double> s = simulate(m, p, CvodeOptions{});
    CHECK(s.failure.flag_name == "CV_RHSFUNC_FAIL");
    CHECK(s.failure.message.find("sensor lost") != std::string::npos);
    CHECK(s.failure.t_reached == Approx(0.5).margin(0.05));
    // CVODE steps past an output time before it interpolates back to it, so the output at
    // 0.5 s may or may not have been reached when the step beyond 0.5 s failed.
    CHECK(s.trajectory.size() >= 5);
    CHECK(s.trajectory.size() <= 6);
    CHECK(s.trajectory.time.back() <= s.failure.t_reached);
  }
  SECTION("a torque law returning NaN") {
    SimulationProblem<double> p = release(1.0, 0.1);
    p.torque.law = [](double t, const State<double>&) {
      return Vector2<double>(t > 0.25 ? std::nan("") : 0.0, 0.0);
    };
    const Simulation<double> s = simulate(m, p, CvodeOptions{});
    CHECK(s.status == SimulationStatus::integrator_failure);
    CHECK(s.failure.message.find("non-finite torque") != std::string::npos);
    for (const State<double>& x : s.trajectory.state) CHECK(x.allFinite());
  }
  SECTION("rejected options name their field") {
    auto field = [&m](const CvodeOptions& o) {
      const Simulation<double> s = simulate(m, release(1.0, 0.1), o);
      CHECK(s.status == SimulationStatus::invalid_input);
      return std::string(s.input_error.field);
    };
    CHECK(field(cvode(CvodeMethod::bdf, -1e-6, 1e-10)) == "rtol");
    CHECK(field(cvode(CvodeMethod::bdf, 1e-6, 0.0)) == "atol");
    CHECK(field(cvode(CvodeMethod::bdf, std::nan(""), 1e-10)) == "rtol");
    CvodeOptions o;
    o.max_steps = 0;
    CHECK(field(o) == "max_steps");
    o = CvodeOptions{};
    o.initial_step = 5.0;  // beyond t_end = 1
    CHECK(field(o) == "initial_step");
  }
}

#endif  // EXOLEG_TEST_WITH_CVODE
