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

// ---- The 3-link kernel (the three-joint firmware's prediction) ----

namespace {
LegChain<double, 3> sampled_chain(test::Sampler<double>& s) {
  // A subject in the human range (1.0-2.2 m, 30-150 kg) with random exoskeleton masses.
  ThreeLinkOptions<double> o;
  o.exo_mass_thigh = s.uniform_double(0, 3);
  o.exo_mass_shank = s.uniform_double(0, 2);
  o.exo_mass_foot = s.uniform_double(0, 1);
  const Subject<double> subject{s.uniform_double(1.0, 2.2), s.uniform_double(30, 150)};
  return try_make_leg_chain3(subject, o).value();
}
JointState<double, 3> chain_rk4(const LegChain<double, 3>& c, const JointState<double, 3>& x,
                                const JointVector<double, 3>& u, double h) {
  // The generic chain (composite-rigid-body M, recursive Newton-Euler bias, Cholesky): a
  // second derivation beside the kernel's closed form.
  auto f = [&c](double, const JointState<double, 3>& xs, const JointVector<double, 3>& us) {
    return state_derivative(c, xs, us);
  };
  return rk4_step(f, 0.0, x, u, h);
}
JointVector<double, 3> sample3(test::Sampler<double>& s, double scale) {
  const Vector2<double> a = s.speeds();
  const Vector2<double> b = s.speeds();
  return JointVector<double, 3>(a(0), a(1), b(0)) * scale;
}
}  // namespace

TEST_CASE("ThreeLinkKernel<double, StdTrig> equals the generic chain's dynamics to rounding",
          "[firmware][kernel][chain]") {
  test::Sampler<double> s;
  for (int i = 0; i < 500; ++i) {
    const LegChain<double, 3> c = sampled_chain(s);
    const auto k = ThreeLinkKernel<double, StdTrig>::make(c);
    const JointVector<double, 3> q = sample3(s, 1.0);
    const JointVector<double, 3> qd = sample3(s, 1.0);
    const JointVector<double, 3> tau = sample3(s, 5.0);
    const auto trig = ThreeLinkKernel<double, StdTrig>::trig_of(q);
    const JointVector<double, 3> a = k.forward_dynamics(trig, qd, tau);
    const JointVector<double, 3> b = forward_dynamics(c, q, qd, tau);
    for (int j = 0; j < 3; ++j) REQUIRE(test::near(a(j), b(j), 1e-10));
    const JointMatrix<double, 3> Mk = k.mass_matrix(trig);
    const JointMatrix<double, 3> Mc = mass_matrix(c, q);
    REQUIRE((Mk - Mc).cwiseAbs().maxCoeff() <= 1e-12 * Mc.norm());
    const JointState<double, 3> x = make_state(q, qd);
    const JointState<double, 3> ya = exoleg::rk4_step(k, x, tau, 1e-3);
    const JointState<double, 3> yb = chain_rk4(c, x, tau, 1e-3);
    for (int j = 0; j < 6; ++j) REQUIRE(test::near(ya(j), yb(j), 1e-10));
  }
}

TEST_CASE("ThreeLinkKernel's anchored RK4 stages equal fresh trigonometry (double)",
          "[firmware][kernel][chain]") {
  test::Sampler<double> s;
  int anchored = 0;
  for (int i = 0; i < 2000; ++i) {
    const LegChain<double, 3> c = sampled_chain(s);
    const auto fresh = ThreeLinkKernel<double, StdTrig>::make(c);
    const auto anchor = ThreeLinkKernel<double, SincosTrig>::make(c);
    // Speeds from slow (every stage rotated) to beyond kAnchorMaxShift (full sincos).
    const JointState<double, 3> x =
        make_state(sample3(s, 1.0), sample3(s, i % 4 == 0 ? 8.0 : 1.0));
    const JointVector<double, 3> tau = sample3(s, 5.0);
    const JointState<double, 3> ya = exoleg::rk4_step(anchor, x, tau, 1e-3);
    const JointState<double, 3> yb = exoleg::rk4_step(fresh, x, tau, 1e-3);
    for (int j = 0; j < 6; ++j) REQUIRE(test::near(ya(j), yb(j), 1e-12));
    anchored += velocities(x).norm() * 1e-3 < kAnchorMaxShift / 2 ? 1 : 0;
  }
  REQUIRE(anchored > 1000);  // most steps took the rotated stages
}

TEST_CASE("ThreeLinkKernel<float, FastTrig> RK4 step agrees with the generic chain in double",
          "[firmware][kernel][chain]") {
  test::Sampler<double> s;
  for (int i = 0; i < 5000; ++i) {
    const LegChain<double, 3> c = sampled_chain(s);
    const auto kf = ThreeLinkKernel<float, FastTrig>::make(c.cast<float>());
    const JointVector<double, 3> q = sample3(s, 1.0);
    const JointVector<double, 3> qd = sample3(s, i % 2 == 0 ? 1.0 : 6.0);
    const JointVector<double, 3> tau = sample3(s, 5.0);
    const JointState<float, 3> xf = make_state(q, qd).cast<float>();
    const JointState<double, 3> y = chain_rk4(c.cast<float>().cast<double>(), xf.cast<double>(),
                                              tau.cast<float>().cast<double>(), 1e-3);
    const JointState<float, 3> yf = exoleg::rk4_step(kf, xf, tau.cast<float>(), 1e-3f);
    // Float rounding of the state and of one step's accelerations (the foot's small inertia
    // gives accelerations of 10^3 rad/s^2 and more): 2e-5 relative, or absolute below 1.
    for (int j = 0; j < 6; ++j) REQUIRE(test::near(static_cast<double>(yf(j)), y(j), 2e-5));
  }
}
