// DynamicsKernel (dynamics/kernel.hpp: precomputed coefficients, trigonometry policy) and its
// RK4 step with anchored stages (sim/kernel_rk4.hpp) against the library's forward_dynamics and
// rk4_step over state_derivative.
#include <catch2/catch.hpp>

#include "exoleg/dynamics/kernel.hpp"
#include "exoleg/sim/kernel_rk4.hpp"
#include "support/test_support.hpp"

using namespace exoleg;

namespace {
State<double> library_rk4(const LegModel<double>& m, const State<double>& x,
                          const Vector2<double>& u, double h) {
  auto f = [&m](double, const State<double>& xs, const Vector2<double>& us) {
    return state_derivative(m, xs, us);
  };
  return rk4_step(f, 0.0, x, u, h);
}
}  // namespace

TEST_CASE("DynamicsKernel<double, StdTrig> equals the library's dynamics to rounding",
          "[firmware][kernel]") {
  test::Sampler<double> s;
  for (int i = 0; i < 2000; ++i) {
    const LegModel<double> m = s.model();
    const auto k = DynamicsKernel<double, StdTrig>::make(m);
    const Vector2<double> q = s.angles();
    const Vector2<double> qd = s.speeds();
    const Vector2<double> tau = s.torques();
    const Vector2<double> a = k.forward_dynamics(q, qd, tau);
    const Vector2<double> b = forward_dynamics(m, q, qd, tau);
    for (int j = 0; j < 2; ++j) REQUIRE(test::near(a(j), b(j), 1e-10));
    const State<double> x = make_state(q, qd);
    const State<double> ya = exoleg::rk4_step(k, x, tau, 1e-3);
    const State<double> yb = library_rk4(m, x, tau, 1e-3);
    for (int j = 0; j < 4; ++j) REQUIRE(test::near(ya(j), yb(j), 1e-10));
  }
}

TEST_CASE("DynamicsKernel<float, FastTrig> RK4 step agrees with the library in double",
          "[firmware][kernel]") {
  test::Sampler<double> s;
  const LegModel<double> md = test::paper_model<double>();
  const auto kf = DynamicsKernel<float, FastTrig>::make(md.cast<float>());
  for (int i = 0; i < 20000; ++i) {
    const Vector2<double> q = s.angles();
    // Speeds from slow (anchored stages) to 60 rad/s (beyond kAnchorMaxShift: full sincos).
    const Vector2<double> qd = s.speeds() * (i % 2 == 0 ? 1.0 : 6.0);
    const Vector2<double> tau = s.torques();
    const State<double> x = make_state(q, qd);
    const State<float> xf = x.cast<float>();
    const State<double> y =
        library_rk4(md, xf.cast<double>(), tau.cast<float>().cast<double>(), 1e-3);
    const State<float> yf = exoleg::rk4_step(kf, xf, tau.cast<float>(), 1e-3f);
    // Float rounding of the state (ulp(60) = 4e-6) and of the accelerations over one step:
    // 2e-5 relative (or absolute below 1) is ~10 ulp of the largest component.
    for (int j = 0; j < 4; ++j) REQUIRE(test::near(static_cast<double>(yf(j)), y(j), 2e-5));
  }
}

TEST_CASE("Anchored RK4 stages equal fresh trigonometry (double, FastTrig vs StdTrig)",
          "[firmware][kernel]") {
  // In double the only difference between the anchored FastTrig step and the StdTrig step is
  // the Taylor rotation and the float-accurate polynomials: the result must agree to 1e-6
  // relative per step, far below the step's own change.
  test::Sampler<double> s;
  const LegModel<double> m = test::paper_model<double>();
  const auto fast = DynamicsKernel<double, FastTrig>::make(m);
  const auto ref = DynamicsKernel<double, StdTrig>::make(m);
  for (int i = 0; i < 20000; ++i) {
    const State<double> x = make_state(s.angles(), s.speeds());
    const Vector2<double> tau = s.torques();
    const State<double> a = exoleg::rk4_step(fast, x, tau, 1e-3);
    const State<double> b = exoleg::rk4_step(ref, x, tau, 1e-3);
    for (int j = 0; j < 4; ++j) REQUIRE(test::near(a(j), b(j), 1e-6));
  }
}

TEMPLATE_TEST_CASE("DynamicsKernel from base parameters equals the kernel of the model",
                   "[firmware][kernel]", float, double) {
  // The firmware's kernel takes the coefficient object: built from identified base parameters
  // that equal the model's, it must step exactly as the kernel made from the model.
  using S = TestType;
  test::Sampler<double> s;
  const LegModel<S> m = test::paper_model<S>();
  const Result<DynamicsCoefficients<S>> k = try_make_coefficients(base_parameters(coefficients(m)));
  REQUIRE(k.ok());
  const auto from_model = DynamicsKernel<S, FastTrig>::make(m);
  const auto from_base = DynamicsKernel<S, FastTrig>::make(k.value());
  for (int i = 0; i < 1000; ++i) {
    const State<S> x = make_state(s.angles(), s.speeds()).template cast<S>();
    const Vector2<S> tau = s.torques().template cast<S>();
    REQUIRE(exoleg::rk4_step(from_model, x, tau, S(1e-3)) ==
            exoleg::rk4_step(from_base, x, tau, S(1e-3)));
  }
}
