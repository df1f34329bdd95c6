// How far from the hanging rest the linear models stay valid: the leg released at rest from
// theta1 = -90 deg + a, theta2 = a (the paper's Figures 14-16 use a = 90 deg), zero torque,
// 10 s, simulated with the nonlinear model and with the exact and the paper-style linear
// models (all by RK4, h = 1 ms). Prints, per amplitude a, the largest angle error of each
// linear model over the run, in degrees and relative to a. Run by scripts/ci/lin.sh:
//   c++ -O2 -std=c++17 -Iinclude -isystem /usr/include/eigen3 scripts/lin/linear_validity.cpp
//   ./a.out [height mass]
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "exoleg/exoleg.hpp"

using namespace exoleg;

int main(int argc, char** argv) {
  const double height = argc > 2 ? std::atof(argv[1]) : 1.90;
  const double mass = argc > 2 ? std::atof(argv[2]) : 90.0;
  const LegModeld m = make_leg_model<double>(Subject<double>{height, mass});
  const StateSpace<double, 2> exact = linearize_at_rest(m);
  const StateSpace<double, 2> paper = paper_style_state_space(m);
  const LinearDynamics<double> fe(exact);
  const LinearDynamics<double> fp(paper);
  auto fn = [&m](double, const State<double>& x, const Eigen::Vector2d& u) noexcept {
    return state_derivative(m, x, u);
  };
  const double deg = 180.0 / 3.14159265358979323846;
  const double h = 1e-3;
  const Eigen::Vector2d u = Eigen::Vector2d::Zero();
  std::printf("subject %.2f m, %.1f kg: release from theta1 = -90 + a, theta2 = a [deg], 10 s\n",
              height, mass);
  std::printf("%8s  %22s  %22s\n", "a [deg]", "exact: max err [deg]", "paper-style: [deg]");
  for (const double a_deg : {1.0, 5.0, 10.0, 20.0, 45.0, 90.0}) {
    const double a = a_deg / deg;
    State<double> dx0;
    dx0 << a, 0, a, 0;
    State<double> x = exact.x0 + dx0;
    State<double> de = dx0;
    State<double> dp = dx0;
    double err_e = 0;
    double err_p = 0;
    for (int k = 0; k < 10000; ++k) {
      x = rk4_step(fn, 0.0, x, u, h);
      de = rk4_step(fe, 0.0, de, u, h);
      dp = rk4_step(fp, 0.0, dp, u, h);
      const State<double> dn = x - exact.x0;
      err_e = std::fmax(err_e, std::fmax(std::fabs(dn(0) - de(0)), std::fabs(dn(2) - de(2))));
      err_p = std::fmax(err_p, std::fmax(std::fabs(dn(0) - dp(0)), std::fabs(dn(2) - dp(2))));
    }
    std::printf("%8.0f  %12.4f (%5.1f %%)  %12.4f (%5.1f %%)\n", a_deg, err_e * deg,
                100 * err_e / a, err_p * deg, 100 * err_p / a);
  }
  return 0;
}
