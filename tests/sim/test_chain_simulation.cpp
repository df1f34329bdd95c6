// The 3-link leg (dynamics/chain.hpp) through the library's integrators, which are templated on
// the state: a frictionless release conserves its energy with DOP853, and RK4 and DOPRI5
// converge to DOP853's trajectory.
#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

#include "exoleg/dynamics/chain.hpp"
#include "exoleg/sim/dormand_prince.hpp"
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
