// The dynamics on exoleg::sincos against the same dynamics on std::sin/std::cos: sincos2 is two
// sincos bit for bit, the forward dynamics and the kernel's anchored RK4 step (SincosTrig: the
// later stages' trigonometry rotated from the first by double-accurate polynomials) agree with
// the StdTrig kernel to rounding (the accelerations' own conditioning).
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstring>
#include <limits>
#include <random>

#include "exoleg/dynamics/kernel.hpp"
#include "exoleg/sim/kernel_rk4.hpp"
#include "exoleg/model/anthropometry.hpp"

namespace {

exoleg::LegModel<double> model() {
  return exoleg::make_leg_model(exoleg::Subject<double>{1.90, 90.0});
}

double rel(double a, double b) { return std::fabs(a - b) / std::max(1.0, std::fabs(b)); }

}  // namespace

TEST_CASE("sincos2 equals two calls of sincos bit for bit", "[sincos][kernel]") {
  std::mt19937_64 rng(21u);
  std::uniform_real_distribution<double> u(-20.0, 20.0);
  std::uniform_real_distribution<double> wide(-2e6, 2e6);
  const double special[] = {0.0,
                            -0.0,
                            1e-30,
                            std::numeric_limits<double>::infinity(),
                            std::numeric_limits<double>::quiet_NaN(),
                            1048576.5};
  for (int i = 0; i < 1000000; ++i) {
    // Every 10th x0 within 1e-5 rad of a multiple of pi/2 (the reduction's Knuth two-sum in
    // one lane, the fast one in the other).
    const double near = std::nearbyint(u(rng)) * 1.5707963267948966 + 1e-5 * (u(rng) / 20.0);
    const double x0 = i % 100 == 0 ? wide(rng) : (i % 10 == 3 ? near : u(rng));
    const double x1 = i % 1000 == 1 ? special[(i / 1000) % 6] : u(rng);
    double s0, c0, s1, c1, t0, d0, t1, d1;
    exoleg::sincos2(x0, x1, s0, c0, s1, c1);
    exoleg::sincos(x0, t0, d0);
    exoleg::sincos(x1, t1, d1);
    REQUIRE(std::memcmp(&s0, &t0, sizeof s0) == 0);
    REQUIRE(std::memcmp(&c0, &d0, sizeof c0) == 0);
    REQUIRE(std::memcmp(&s1, &t1, sizeof s1) == 0);
    REQUIRE(std::memcmp(&c1, &d1, sizeof c1) == 0);
  }
}

TEST_CASE("Dynamics on exoleg::sincos agree with the std::sin/std::cos kernel to rounding",
          "[sincos][kernel]") {
  using namespace exoleg;
  const LegModel<double> m = model();
  const DynamicsCoefficients<double> k = coefficients(m);
  const auto fast = DynamicsKernel<double>::make(k);  // SincosTrig, anchored stages
  const auto ref = DynamicsKernel<double, StdTrig>::make(k);
  std::mt19937_64 rng(22u);
  std::uniform_real_distribution<double> angle(-7.0, 7.0);
  std::uniform_real_distribution<double> speed(-40.0, 40.0);  // beyond the anchor's 1/32 rad
  std::uniform_real_distribution<double> torque(-15.0, 15.0);
  double worst_fd = 0.0;
  double worst_rk4 = 0.0;
  for (int i = 0; i < 200000; ++i) {
    const Vector2<double> q(angle(rng), angle(rng));
    const Vector2<double> qd(speed(rng), speed(rng));
    const Vector2<double> tau(torque(rng), torque(rng));
    const Vector2<double> a = forward_dynamics(k, q, qd, tau);
    const Vector2<double> b = ref.forward_dynamics(q, qd, tau);
    for (int j = 0; j < 2; ++j) worst_fd = std::max(worst_fd, rel(a(j), b(j)));
    const State<double> x = make_state(q, qd);
    const State<double> y = exoleg::rk4_step(fast, x, tau, 1e-3);
    const State<double> z = exoleg::rk4_step(ref, x, tau, 1e-3);
    for (int j = 0; j < 4; ++j) worst_rk4 = std::max(worst_rk4, rel(y(j), z(j)));
  }
  INFO("forward dynamics " << worst_fd << ", RK4 step " << worst_rk4);
  // One ulp of sin theta2 moves h sin t2 w^2 (75 N m at 40 rad/s) by 1e-14 N m, and the
  // residual tau - bias cancels to ~1 N m: the accelerations are conditioned to ~1e-13 (seen
  // 2.6e-13). The oracle tolerance of the model tests (1e-12) holds.
  CHECK(worst_fd <= 1e-12);
  CHECK(worst_rk4 <= 1e-14);
}
