// The 3-link leg (dynamics/chain.hpp) through the library's integrators, which are templated on
// the state: a frictionless release conserves its energy with DOP853, and RK4 and DOPRI5
// converge to DOP853's trajectory; simulate() of a LegChain with every integrator kind agrees
// with DOP853's (and, for the 2-link chain, with the 2-link LegModel's simulate()).
#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

#include "exoleg/dynamics/chain.hpp"
#include "exoleg/sim/dormand_prince.hpp"
#include "exoleg/sim/integrator.hpp"
#include "exoleg/sim/rk4.hpp"

using namespace exoleg;

namespace {
using State3 = JointState<double, 3>;

LegChain<double, 3> frictionless_leg() {
  ThreeLinkOptions<double> o;
  o.friction.setZero();
  return try_make_leg_chain3(Subject<double>{1.75, 70.0}, o).value();
}

/// The state at the times `ts` [s] of the leg under constant torques `tau` [N m] from x0, by
/// the Dormand-Prince stepper `Stepper` at rtol = atol = `tol`.
template <template <class, class> class Stepper>
std::vector<State3> run(const LegChain<double, 3>& c, const State3& x0, const Eigen::Vector3d& tau,
                        const std::vector<double>& ts, double tol) {
  auto f = [&](double, const State3& x) noexcept { return state_derivative(c, x, tau); };
  std::vector<State3> out;
  out.reserve(ts.size());
  auto sink = [&](double, const State3& x) noexcept { out.push_back(x); };
  Stepper<double, State3> stepper;
  DormandPrinceOptions<double> o;
  o.rtol = tol;
  o.atol = tol;
  const DormandPrinceResult<double> r =
      integrate_dormand_prince(stepper, f, 0.0, x0, ts.back(), ts.data(), ts.size(), o, sink);
  REQUIRE(r.status == DormandPrinceStatus::complete);
  REQUIRE(out.size() == ts.size());
  return out;
}
}  // namespace

TEST_CASE("A frictionless 3-link release conserves its energy with DOP853", "[sim][chain]") {
  const LegChain<double, 3> c = frictionless_leg();
  State3 x0;
  x0 << 0.0, 0.0, 0.0, 0.0, 0.0, 0.0;  // the whole leg horizontal, at rest: a chaotic swing
  std::vector<double> ts;
  for (int i = 1; i <= 100; ++i) ts.push_back(0.1 * i);  // 10 s
  const std::vector<State3> xs = run<Dop853Stepper>(c, x0, Eigen::Vector3d::Zero(), ts, 1e-12);
  const double e0 = total_energy(c, angles(x0), velocities(x0));
  double drift = 0.0;
  double peak_kinetic = 0.0;
  for (const State3& x : xs) {
    drift = std::max(drift, std::abs(total_energy(c, angles(x), velocities(x)) - e0));
    peak_kinetic = std::max(peak_kinetic, kinetic_energy(c, angles(x), velocities(x)));
  }
  // docs/model.md states the drift: relative to the peak kinetic energy (the energy that
  // moves; the total is zero at the horizontal start).
  INFO("energy drift " << drift << " J of a peak kinetic energy " << peak_kinetic << " J");
  CHECK(peak_kinetic > 10.0);
  CHECK(drift <= 1e-8 * peak_kinetic);
}

TEST_CASE("RK4 and DOPRI5 converge to DOP853 on the 3-link leg", "[sim][chain]") {
  ThreeLinkOptions<double> o;  // with the paper's friction
  const LegChain<double, 3> c = try_make_leg_chain3(Subject<double>{1.60, 55.0}, o).value();
  State3 x0;
  x0 << -1.2, 0.5, 0.8, -1.0, 0.4, 2.0;
  const Eigen::Vector3d tau(4.0, -2.0, 0.5);
  const std::vector<double> ts{1.0};
  const State3 ref = run<Dop853Stepper>(c, x0, tau, ts, 1e-13)[0];
  auto rhs = [&](double, const State3& x, const Eigen::Vector3d& u) noexcept {
    return state_derivative(c, x, u);
  };
  // RK4 is 4th order: halving h divides the error by about 16.
  const double e1 = (rk4_integrate(rhs, 0.0, x0, tau, 1e-3, 1000) - ref).norm();
  const double e2 = (rk4_integrate(rhs, 0.0, x0, tau, 5e-4, 2000) - ref).norm();
  INFO("RK4 errors " << e1 << ", " << e2);
  CHECK(e1 < 1e-6);
  CHECK(e1 / e2 > 12.0);
  CHECK(e1 / e2 < 20.0);
  const State3 dopri5 = run<Dopri5Stepper>(c, x0, tau, ts, 1e-10)[0];
  CHECK((dopri5 - ref).norm() < 1e-7);
}

namespace {
/// A 3-link problem: a swing from a bent leg under a torque law (a PD pull towards hanging,
/// the kind of law a controller is) over 2 s, outputs every 0.05 s.
SimulationProblem<double, 3> swing_problem() {
  SimulationProblem<double, 3> p;
  p.initial_state << -0.6, 1.0, 0.9, -2.0, 0.3, 1.5;
  p.torque.law = [](double, const State3& x) {
    const Eigen::Vector3d hang(-kPi / 2, 0.0, 0.0);
    return Eigen::Vector3d(-5.0 * (angles(x) - hang) - 0.5 * velocities(x));
  };
  p.t_end = 2.0;
  p.dt_out = 0.05;
  return p;
}
}  // namespace

TEST_CASE("simulate() of the 3-link leg: every integrator kind agrees with DOP853",
          "[sim][chain]") {
  const LegChain<double, 3> c =
      try_make_leg_chain3(Subject<double>{1.75, 70.0}, ThreeLinkOptions<double>{}).value();
  const SimulationProblem<double, 3> p = swing_problem();
  IntegratorSettings tight;
  tight.rtol = 1e-12;
  tight.atol = 1e-12;
  const Simulation<double, 3> ref = simulate(c, p, IntegratorKind::dop853, tight);
  REQUIRE(ref.ok());
  REQUIRE(ref.trajectory.size() == 41);
  // The energy column is the leg's T + V, the torque column the law's value.
  const State3& x_end = ref.trajectory.state.back();
  CHECK(ref.trajectory.energy.back() == total_energy(c, angles(x_end), velocities(x_end)));
  CHECK((ref.trajectory.torque.back() - p.torque.at(2.0, x_end)).norm() == 0.0);

  IntegratorSettings s;
  s.rtol = 1e-9;
  s.atol = 1e-9;
  s.rk4_step = 2e-4;
  std::vector<IntegratorKind> kinds{IntegratorKind::rk4, IntegratorKind::dopri5,
                                    IntegratorKind::dop853};
  if (kHaveCvode) {
    kinds.push_back(IntegratorKind::cvode_bdf);
    kinds.push_back(IntegratorKind::cvode_adams);
  }
  for (const IntegratorKind k : kinds) {
    const Simulation<double, 3> r = simulate(c, p, k, s);
    INFO(integrator_name(k));
    REQUIRE(r.ok());
    REQUIRE(r.trajectory.size() == ref.trajectory.size());
    double worst = 0.0;
    for (std::size_t i = 0; i < r.trajectory.size(); ++i) {
      const State3 d = r.trajectory.state[i] - ref.trajectory.state[i];
      worst = std::max(worst, d.cwiseAbs().maxCoeff());
    }
    INFO("largest state difference " << worst);
    CHECK(worst < 1e-5);
    if (k == IntegratorKind::cvode_bdf) {
      // The Newton matrix is the AutoDiff Jacobian: CVODE never differences the right-hand side.
      CHECK(r.stats.jacobian_evals > 0);
      CHECK(r.stats.fd_jacobian_rhs_evals == 0);
    }
  }
}

TEST_CASE("simulate() of a leg chain refuses what it cannot run, naming it", "[sim][chain]") {
  const LegChain<double, 3> c =
      try_make_leg_chain3(Subject<double>{1.75, 70.0}, ThreeLinkOptions<double>{}).value();
  SimulationProblem<double, 3> p;
  p.t_end = 0.1;
  const Simulation<double, 3> taylor =
      simulate(c, p, IntegratorKind::taylor, IntegratorSettings{});
  CHECK(taylor.status == SimulationStatus::invalid_input);
  CHECK(taylor.error().code == Errc::unsupported);
  CHECK(std::string(taylor.error().field) == "integrator");
  CHECK(IntegratorSettings{}.validate(IntegratorKind::taylor, p).code == Errc::unsupported);
  p.initial_state(5) = std::nan("");
  const Simulation<double, 3> bad = simulate(c, p, IntegratorKind::dop853, IntegratorSettings{});
  CHECK(bad.status == SimulationStatus::invalid_input);
  CHECK(std::string(bad.error().field) == "initial_state");
  CHECK(bad.error().index == 5);
  p.initial_state(5) = 0.0;
  p.torque.constant(2) = 1e5;
  CHECK(std::string(validate(p).field) == "torque");
  CHECK(validate(p).index == 2);
}

TEMPLATE_TEST_CASE("The 2-link chain simulates as the 2-link LegModel", "[sim][chain]", float,
                   double) {
  using S = TestType;
  const LegModel<S> m = make_leg_model(Subject<S>{S(1.70), S(65)});
  const LegChain<S, 2> c = chain_of(m);
  SimulationProblem<S, 2> p;
  p.initial_state << S(-1.0), S(0.5), S(0.7), S(-1.0);
  p.torque.constant << S(3), S(-1);
  p.t_end = S(1);
  p.dt_out = S(0.1);
  Rk4Options<S> o;
  o.step = S(1e-3);
  const Simulation<S, 2> a = simulate(m, p, o);
  const Simulation<S, 2> b = simulate(c, p, o);
  REQUIRE(a.ok());
  REQUIRE(b.ok());
  REQUIRE(a.trajectory.size() == b.trajectory.size());
  // Two derivations of the same dynamics (closed form, Newton-Euler chain): rounding apart.
  const double tol = std::is_same_v<S, float> ? 2e-4 : 1e-11;
  for (std::size_t i = 0; i < a.trajectory.size(); ++i) {
    const Eigen::Vector4d d =
        (a.trajectory.state[i] - b.trajectory.state[i]).template cast<double>();
    CHECK(d.cwiseAbs().maxCoeff() <= tol);
    CHECK(std::abs(static_cast<double>(a.trajectory.energy[i] - b.trajectory.energy[i])) <=
          tol * 10.0);
  }
}

TEST_CASE("A float 3-link RK4 simulation follows the double one", "[sim][chain]") {
  const LegChain<double, 3> cd =
      try_make_leg_chain3(Subject<double>{1.75, 70.0}, ThreeLinkOptions<double>{}).value();
  const LegChain<float, 3> cf = cd.cast<float>();
  SimulationProblem<double, 3> pd;
  pd.initial_state << -1.2, 0.0, 0.5, 0.0, 0.2, 0.0;
  pd.t_end = 0.5;
  pd.dt_out = 0.1;
  SimulationProblem<float, 3> pf;
  pf.initial_state = pd.initial_state.cast<float>();
  pf.t_end = 0.5F;
  pf.dt_out = 0.1F;
  const Simulation<double, 3> d = simulate(cd, pd, Rk4Options<double>{});
  const Simulation<float, 3> f = simulate(cf, pf, Rk4Options<float>{});
  REQUIRE(d.ok());
  REQUIRE(f.ok());
  REQUIRE(d.trajectory.size() == f.trajectory.size());
  const State3 diff = d.trajectory.state.back() - f.trajectory.state.back().cast<double>();
  CHECK(diff.cwiseAbs().maxCoeff() < 1e-3);
}
