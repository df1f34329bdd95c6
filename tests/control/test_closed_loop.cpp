// Closed-loop behaviour of the controllers on the nonlinear leg (RK4 plant, controller sampled
// at 1 kHz with zero-order hold). Every loop also checks that no torque ever exceeds the motor
// limit.
#include <Eigen/Eigenvalues>
#include <catch2/catch.hpp>
#include <cmath>

#include "exoleg/control/control.hpp"
#include "support/test_support.hpp"

using namespace exoleg;
using namespace exoleg::control;

namespace {

template <class S>
LegModel<S> subject_model(double height, double mass) {
  return make_leg_model<double>(Subject<double>{height, mass}).template cast<S>();
}

/// Seated posture angles [theta1, theta2] of a knee flexion and ankle dorsiflexion in degrees.
template <class S>
Vector2<S> seated(double knee_flexion_deg, double dorsiflexion_deg) {
  return from_clinical(
      ClinicalAngles<S>{deg_to_rad(S(knee_flexion_deg)), deg_to_rad(S(dorsiflexion_deg))});
}

/// Runs `controller` directly (no session) on `plant` for `seconds`; checks the torque limit
/// every tick; returns the final state and the RMS angle error against `reference`.
template <class S, class C, class Ref>
State<S> run(C& controller, const LegModel<S>& plant, State<S> x, Ref&& reference, double seconds,
             Vector2<double>* rms = nullptr, double rms_from = 0.0) {
  const S dt = S(0.001);
  const Rk4Plant<S> p{plant, 4};
  const long ticks = std::lround(seconds / 0.001);
  Vector2<double> sum = Vector2<double>::Zero();
  long n = 0;
  bool within_limit = true;
  for (long k = 0; k < ticks; ++k) {
    const S t = S(k) * dt;
    const Reference<S> r = reference(t);
    const Command<S> c = controller.update(x, r, dt);
    for (int i = 0; i < 2; ++i) {
      within_limit = within_limit && std::abs(c.torque(i)) <= controller.model().torque_limit(i);
    }
    if (static_cast<double>(t) >= rms_from) {
      const Vector2<S> e = r.q - angles(x);
      sum += e.template cast<double>().cwiseAbs2();
      ++n;
    }
    x = p.advance(x, c.torque, t, dt);
  }
  CHECK(within_limit);
  if (rms != nullptr) *rms = (sum / static_cast<double>(n > 0 ? n : 1)).cwiseSqrt();
  return x;
}

}  // namespace

TEMPLATE_TEST_CASE("PD + gravity reaches set points with zero steady-state error", "[control]",
                   float, double) {
  using S = TestType;
  const LegModel<S> m = subject_model<S>(1.75, 70);
  // From the seated rest (knee 90 deg, ankle neutral) to three set points inside the ROM.
  const double targets[3][2] = {{60, 10}, {100, -30}, {75, 0}};
  for (const auto& tg : targets) {
    PdGravity<S> pd(m);
    const Vector2<S> goal = seated<S>(tg[0], tg[1]);
    const State<S> x0 = make_state(seated<S>(90, 0), Vector2<S>(Vector2<S>::Zero()));
    const State<S> x = run(
        pd, m, x0, [&](S) { return set_point(goal); }, 6.0);
    // Exact model: the only equilibrium is the goal (Takegaki & Arimoto). Float: rounding.
    const S tol = std::is_same_v<S, float> ? S(2e-4) : S(1e-7);
    CHECK(std::abs(x(0) - goal(0)) <= tol);
    CHECK(std::abs(x(2) - goal(1)) <= tol);
    CHECK(std::abs(x(1)) <= S(10) * tol);
    CHECK(std::abs(x(3)) <= S(10) * tol);
  }
}

TEST_CASE("PD + gravity with a 20 % mass/height mismatch: bounded error, equal to dG/Kp",
          "[control]") {
  using S = double;
  const LegModel<S> believed = subject_model<S>(1.75, 70);
  const double scales[2] = {1.2, 0.8};
  for (const double s : scales) {
    const LegModel<S> real = subject_model<S>(1.75 * s, 70 * s);
    const Vector2<S> goal = seated<S>(60, 10);
    PdGravity<S> pd(believed);
    const State<S> x0 = make_state(seated<S>(90, 0), Vector2<S>(Vector2<S>::Zero()));
    const State<S> x = run(
        pd, real, x0, [&](S) { return set_point(goal); }, 8.0);
    const Vector2<S> q = angles(x);
    // At rest: Kp (goal - q) = G_real(q) - G_believed(q), the static balance of the law.
    const Vector2<S> expected =
        (gravity(real, q) - gravity(believed, q)).cwiseQuotient(pd.gains().kp);
    CHECK(std::abs((goal - q)(0) - expected(0)) <= 1e-6);
    CHECK(std::abs((goal - q)(1) - expected(1)) <= 1e-6);
    // The bound: |e_i| <= max over the ROM of |dG_i| / kp_i (dG evaluated on a grid).
    double bound[2] = {0, 0};
    for (int a = 0; a <= 135; a += 5) {
      for (int b = -50; b <= 20; b += 5) {
        const Vector2<S> qq = seated<S>(a, b);
        const Vector2<S> dG = gravity(real, qq) - gravity(believed, qq);
        for (int i = 0; i < 2; ++i)
          bound[i] = std::max(bound[i], std::abs(dG(i)) / pd.gains().kp(i));
      }
    }
    CHECK(std::abs((goal - q)(0)) <= bound[0] * 1.01);
    CHECK(std::abs((goal - q)(1)) <= bound[1] * 1.01);
    CHECK(std::abs((goal - q)(0)) > 1e-3);  // the mismatch is visible: the test can fail
    // With the integrator (anti-windup) the error goes to zero.
    PdGains<S> g;
    g.ki = Vector2<S>(200, 20);
    PdGravity<S> pid(believed, g);
    const State<S> xi = run(
        pid, real, x0, [&](S) { return set_point(goal); }, 8.0);
    CHECK(std::abs(xi(0) - goal(0)) <= 1e-4);
    CHECK(std::abs(xi(2) - goal(1)) <= 1e-4);
  }
}

TEST_CASE("Anti-windup: the integrator stays bounded while the torque is saturated", "[control]") {
  using S = double;
  const LegModel<S> m = subject_model<S>(1.90, 90);
  PdGains<S> g;
  g.ki = Vector2<S>(200, 20);
  PdGravity<S> pid(m, g);
  // The straight knee needs about 19 N m against gravity, more than the 15 N m motor: the knee
  // saturates for the whole run and the integrator must not wind up beyond the limit.
  const Vector2<S> goal = seated<S>(0, 0);
  const State<S> x0 = make_state(seated<S>(90, 0), Vector2<S>(Vector2<S>::Zero()));
  run(
      pid, m, x0, [&](S) { return set_point(goal); }, 3.0);
  CHECK(std::abs(pid.integral()(0)) <= m.torque_limit(0));
  CHECK(std::abs(pid.integral()(1)) <= m.torque_limit(1));
}

TEMPLATE_TEST_CASE("Computed torque tracks a knee/ankle sine", "[control]", float, double) {
  using S = TestType;
  const LegModel<S> m = subject_model<S>(1.75, 70);
  Sinusoid<S> sine;
  sine.center = seated<S>(75, 0);
  sine.amplitude = Vector2<S>(deg_to_rad(S(15)), deg_to_rad(S(10)));
  sine.frequency = Vector2<S>(S(0.5), S(0.5));
  ComputedTorque<S> ct(m);
  const Reference<S> r0 = sine.sample(S(0));
  Vector2<double> rms;
  run(
      ct, m, r0.state(), [&](S t) { return sine.sample(t); }, 4.0, &rms);
  // Measured (double and float): 1.1e-5 rad knee, 4.1e-5 rad ankle RMS, the lag of the
  // zero-order hold at 1 kHz (the torque is held 1 ms). Bounds: about 3x that.
  CHECK(rms(0) <= 4e-5);
  CHECK(rms(1) <= 1.2e-4);
  // A 20 % taller and heavier patient than the model believes: measured 0.0057 rad (0.33 deg)
  // knee and 0.043 rad (2.5 deg) ankle RMS after the first second. The ankle loop is soft:
  // its stiffness is M22 kp = 0.05 kg m^2 x 400 1/s^2 = 20 N m/rad against a gravity error
  // of ~1 N m. Bounds: 0.5 deg knee, 3 deg ankle.
  ComputedTorque<S> wrong(m);
  const LegModel<S> real = subject_model<S>(1.75 * 1.2, 70 * 1.2);
  Vector2<double> rms_wrong;
  run(
      wrong, real, r0.state(), [&](S t) { return sine.sample(t); }, 4.0, &rms_wrong, 1.0);
  CHECK(rms_wrong(0) <= 0.5 * kPi / 180);
  CHECK(rms_wrong(1) <= 3.0 * kPi / 180);
  CHECK(rms_wrong(0) > rms(0));
}

TEMPLATE_TEST_CASE("LQR stabilizes the hanging rest from a 20-degree disturbance", "[control]",
                   float, double) {
  using S = TestType;
  const LegModel<double> md = subject_model<double>(1.90, 90);
  const Vector2<double> rest(-kPi / 2, 0);
  const Result<LqrDesign<double>> d = design_lqr(md, rest);
  REQUIRE(d.ok());
  // The design is done in double and the gain cast, as for the firmware.
  const LegModel<S> m = md.cast<S>();
  Lqr<S> lqr(m, d.value().K.cast<S>());
  const S twenty = deg_to_rad(S(20));
  const Vector2<S> rest_s = rest.cast<S>();
  for (const double sign : {1.0, -1.0}) {
    State<S> x0 = make_state(rest_s, Vector2<S>(Vector2<S>::Zero()));
    x0(0) += S(sign) * twenty;
    x0(2) += S(sign) * twenty;
    const State<S> x = run(
        lqr, m, x0, [&](S) { return set_point(rest_s); }, 3.0);
    const S tol = std::is_same_v<S, float> ? S(1e-4) : S(1e-8);
    CHECK(std::abs(x(0) - rest_s(0)) <= tol);
    CHECK(std::abs(x(2) - rest_s(1)) <= tol);
    CHECK(x.template segment<1>(1).norm() + std::abs(x(3)) <= S(10) * tol);
  }
}

TEST_CASE("Gravity compensation holds the leg where it is released", "[control]") {
  using S = double;
  const LegModel<S> m = subject_model<S>(1.75, 70);
  GravityCompensation<S> g(m);
  const State<S> x0 = make_state(seated<S>(60, 10), Vector2<S>(Vector2<S>::Zero()));
  const State<S> x = run(
      g, m, x0, [&](S) { return Reference<S>{}; }, 2.0);
  CHECK((x - x0).norm() <= 1e-9);
  // A push (initial speed) decays through friction only: the leg ends at rest elsewhere.
  State<S> x1 = x0;
  x1(1) = 0.5;
  const State<S> y = run(
      g, m, x1, [&](S) { return Reference<S>{}; }, 10.0);
  CHECK(std::abs(y(1)) < 1e-2);
  CHECK(std::abs(y(0) - x0(0)) > 0.1);
}

TEST_CASE("The torque limit holds for an unreachable set point, for every controller",
          "[control]") {
  using S = double;
  const LegModel<S> m = subject_model<S>(1.90, 90);
  const Vector2<S> goal = seated<S>(0, 20);  // straight knee: ~19 N m of gravity > 15 N m
  const State<S> x0 = make_state(seated<S>(120, -40), Vector2<S>(Vector2<S>::Zero()));
  PdGravity<S> pd(m);
  ComputedTorque<S> ct(m);
  const Result<LqrDesign<S>> design = design_lqr(m, seated<S>(90, 0));
  REQUIRE(design.ok());
  Lqr<S> lqr(m, design.value().K);
  GravityCompensation<S> g(m, true);
  auto ref = [&](S) { return set_point(goal); };
  run(pd, m, x0, ref, 2.0);  // each run CHECKs |tau_i| <= limit_i on every tick
  run(ct, m, x0, ref, 2.0);
  run(lqr, m, x0, ref, 2.0);
  run(g, m, x0, ref, 2.0);
  const Command<S> c = ct.update(x0, set_point(goal), 0.001);
  CHECK(c.is_saturated());  // the test exercises saturation
  CHECK(std::abs(c.requested(0)) > m.torque_limit(0));
}

TEST_CASE("Float and double closed loops agree", "[control]") {
  // The same session (PD + gravity, sine reference, supervisor) in float and double.
  const LegModel<double> md = subject_model<double>(1.75, 70);
  const LegModel<float> mf = md.cast<float>();
  Sinusoid<double> sd;
  sd.center = seated<double>(75, 0);
  sd.amplitude = Vector2<double>(deg_to_rad(15.0), deg_to_rad(10.0));
  sd.frequency = Vector2<double>(0.25, 0.25);
  Sinusoid<float> sf{sd.center.cast<float>(), sd.amplitude.cast<float>(),
                     sd.frequency.cast<float>(), sd.phase.cast<float>()};
  ControlSession<double, ComputedTorque<double>> cd(
      ComputedTorque<double>(md), ReferenceLimits<double>{}, SafetyLimits<double>{});
  ControlSession<float, ComputedTorque<float>> cf(ComputedTorque<float>(mf),
                                                  ReferenceLimits<float>{}, SafetyLimits<float>{});
  State<double> xd = sd.sample(0).state();
  State<float> xf = xd.cast<float>();
  const Rk4Plant<double> pd{md, 4};
  const Rk4Plant<float> pf{mf, 4};
  double worst_angle = 0;
  double worst_torque = 0;
  for (long k = 0; k < 4000; ++k) {
    const TickResult<double> rd = cd.tick(xd, sd.sample(0.001 * double(k)), 0.001);
    const TickResult<float> rf = cf.tick(xf, sf.sample(0.001f * float(k)), 0.001f);
    worst_torque =
        std::max(worst_torque, (rd.torque - rf.torque.cast<double>()).cwiseAbs().maxCoeff());
    xd = pd.advance(xd, rd.torque, 0.001 * double(k), 0.001);
    xf = pf.advance(xf, rf.torque, 0.001f * float(k), 0.001f);
    worst_angle = std::max(worst_angle, std::abs(xd(0) - double(xf(0))));
    worst_angle = std::max(worst_angle, std::abs(xd(2) - double(xf(2))));
    REQUIRE(rd.fault == Fault::none);
    REQUIRE(rf.fault == Fault::none);
  }
  // Float: t in float loses ~1e-7 relative; the loop corrects drift. Tolerances: 1e-4 rad
  // (0.006 deg) and 0.05 N m (float's rounding amplified by the 400 1/s^2 gains).
  CHECK(worst_angle <= 1e-4);
  CHECK(worst_torque <= 5e-2);
}
