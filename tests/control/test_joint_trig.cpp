// The controllers' update(x, trig, ref, dt) and ControlSession::tick(x, trig, ...): given the
// trigonometry of the measured angles by the caller (the firmware's tick evaluates it once for
// the controller and its RK4 prediction), the command is the one the controller computes from
// the angles itself. The trigonometry here comes from std::sin/std::cos of the test, not from
// the library's joint_trig, so a wrong field (c1 for c2, c12 from the wrong identity) shows.
#include <catch2/catch.hpp>
#include <cmath>

#include "exoleg/control/control.hpp"
#include "exoleg/control/cooperative.hpp"
#include "support/test_support.hpp"

using namespace exoleg;
using namespace exoleg::control;

namespace {

/// The trigonometry of angles q [rad] from std::, in double, then rounded to S.
template <class S>
JointTrig<S> std_trig(const Vector2<S>& q) {
  const double q1 = static_cast<double>(q(0));
  const double q2 = static_cast<double>(q(1));
  return JointTrig<S>{static_cast<S>(std::cos(q1)), static_cast<S>(std::sin(q2)),
                      static_cast<S>(std::cos(q2)), static_cast<S>(std::cos(q1 + q2))};
}

/// Commands agree: torques (and requests) to tol relative, the same saturation bits.
template <class S>
void require_same(const Command<S>& a, const Command<S>& b, double tol) {
  for (int i = 0; i < 2; ++i) {
    INFO("joint " << i << ": " << a.requested(i) << " vs " << b.requested(i));
    REQUIRE(test::near(static_cast<double>(a.requested(i)), static_cast<double>(b.requested(i)),
                       tol));
    REQUIRE(test::near(static_cast<double>(a.torque(i)), static_cast<double>(b.torque(i)), tol));
  }
  REQUIRE(a.saturated == b.saturated);
}

/// Rounding of the trigonometry (a few ulp of 1) times torques of tens of N m.
template <class S>
constexpr double tolerance() {
  return std::is_same_v<S, float> ? 2e-5 : 1e-12;
}

template <class S>
LegModel<S> subject(double height, double mass) {
  return make_leg_model<double>(Subject<double>{height, mass}).template cast<S>();
}

}  // namespace

TEMPLATE_TEST_CASE("Controllers given the joint trigonometry command what they compute alone",
                   "[control][trig]", float, double) {
  using S = TestType;
  STATIC_REQUIRE(kTakesJointTrig<GravityCompensation<S>, S>);
  STATIC_REQUIRE(kTakesJointTrig<PdGravity<S>, S>);
  STATIC_REQUIRE(kTakesJointTrig<ComputedTorque<S>, S>);
  STATIC_REQUIRE(kTakesJointTrig<Transparent<S>, S>);
  STATIC_REQUIRE(kTakesJointTrig<Impedance<S>, S>);
  STATIC_REQUIRE(kTakesJointTrig<AssistAsNeeded<S>, S>);
  STATIC_REQUIRE_FALSE(kTakesJointTrig<Lqr<S>, S>);  // its gravity is of the reference

  const LegModel<S> full = subject<S>(1.75, 70);
  const Result<LegModel<double>> leg =
      patient_leg_model(Subject<double>{1.75, 70}, ModelOptions<double>{});
  REQUIRE(leg.ok());
  const LegModel<S> patient = leg.value().template cast<S>();
  PdGains<S> gains;
  gains.ki = Vector2<S>(S(20), S(2));  // the integrator too
  // Pairs run in lockstep: the stateful ones (integrator, acceleration filter, bins) must stay
  // together over the whole sequence.
  GravityCompensation<S> g_a(full, true), g_b(full, true);
  PdGravity<S> pd_a(full, gains), pd_b(full, gains);
  ComputedTorque<S> ct_a(full), ct_b(full);
  Transparent<S> tr_a(full, patient), tr_b(full, patient);
  Impedance<S> im_a(full, patient), im_b(full, patient);
  AssistOptions<S> ao;
  ao.period = S(0.5);
  ao.bins = 10;
  AssistAsNeeded<S> aan_a(full, patient, ImpedanceGains<S>{}, ao),
      aan_b(full, patient, ImpedanceGains<S>{}, ao);

  test::Sampler<S> s;
  const S dt = S(1e-3);
  for (int i = 0; i < 3000; ++i) {
    const State<S> x = make_state(s.angles(), s.speeds());
    Reference<S> ref;
    ref.q = s.angles();
    ref.qd = s.speeds();
    ref.qdd = S(10) * s.speeds();
    const JointTrig<S> trig = std_trig(angles(x));
    const double tol = tolerance<S>();
    require_same(g_a.update(x, trig, ref, dt), g_b.update(x, ref, dt), tol);
    require_same(pd_a.update(x, trig, ref, dt), pd_b.update(x, ref, dt), tol);
    require_same(ct_a.update(x, trig, ref, dt), ct_b.update(x, ref, dt), tol);
    require_same(tr_a.update(x, trig, ref, dt), tr_b.update(x, ref, dt), tol);
    require_same(im_a.update(x, trig, ref, dt), im_b.update(x, ref, dt), tol);
    require_same(aan_a.update(x, trig, ref, dt), aan_b.update(x, ref, dt), tol);
  }
  REQUIRE(aan_a.repetition() > 2);  // the learned table was in use, not only the first pass
}

TEMPLATE_TEST_CASE("The trigonometry given is the one used: gravity compensation of other angles",
                   "[control][trig]", float, double) {
  // G comes from the trigonometry alone: given that of angles p, the torque is G(p), whatever
  // the state's own angles are.
  using S = TestType;
  const LegModel<S> m = subject<S>(1.6, 60);
  GravityCompensation<S> g(m);
  test::Sampler<S> s;
  for (int i = 0; i < 2000; ++i) {
    const State<S> x = make_state(s.angles(), s.speeds());
    const Vector2<S> p = s.angles();
    const Command<S> given = g.update(x, std_trig(p), Reference<S>{}, S(1e-3));
    const Command<S> at_p = g.update(make_state(p, velocities(x)), Reference<S>{}, S(1e-3));
    require_same(given, at_p, tolerance<S>());
  }
}

TEMPLATE_TEST_CASE("ControlSession::tick with the joint trigonometry: the same tick",
                   "[control][trig][session]", float, double) {
  using S = TestType;
  const LegModel<S> m = subject<S>(1.75, 75);
  const Result<LqrDesign<double>> d =
      design_lqr(m.template cast<double>(), Vector2<double>(-kPi / 2, 0.0));
  REQUIRE(d.ok());
  ControlSession<S, PdGravity<S>> pd_a(PdGravity<S>(m), ReferenceLimits<S>{}, SafetyLimits<S>{});
  ControlSession<S, PdGravity<S>> pd_b(PdGravity<S>(m), ReferenceLimits<S>{}, SafetyLimits<S>{});
  const Lqr<S> lqr(m, d.value().K.template cast<S>());
  ControlSession<S, Lqr<S>> lq_a(lqr, ReferenceLimits<S>{}, SafetyLimits<S>{});
  ControlSession<S, Lqr<S>> lq_b(lqr, ReferenceLimits<S>{}, SafetyLimits<S>{});
  // A slow seated knee and ankle motion inside the range of motion (no fault, no clipping).
  const Vector2<double> seated =
      from_clinical(ClinicalAngles<double>{deg_to_rad(75.0), deg_to_rad(0.0)});
  const S dt = S(1e-3);
  for (int k = 0; k < 2000; ++k) {
    const double t = 1e-3 * k;
    const Vector2<S> q(S(seated(0) + 0.3 * std::sin(2.0 * t)),
                       S(seated(1) + 0.1 * std::cos(3.0 * t)));
    const Vector2<S> qd(S(0.6 * std::cos(2.0 * t)), S(-0.3 * std::sin(3.0 * t)));
    const State<S> x = make_state(q, qd);
    Reference<S> ref;
    ref.q = q + Vector2<S>(S(0.01), S(-0.01));
    const JointTrig<S> trig = std_trig(q);
    const TickResult<S> a = pd_a.tick(x, trig, ref, dt);
    const TickResult<S> b = pd_b.tick(x, ref, dt);
    REQUIRE(a.fault == Fault::none);
    REQUIRE(b.fault == Fault::none);
    require_same(a.command, b.command, tolerance<S>());
    // A controller without update(x, trig, ...) ignores the trigonometry: the same bits.
    const TickResult<S> c = lq_a.tick(x, trig, ref, dt);
    const TickResult<S> e = lq_b.tick(x, ref, dt);
    REQUIRE(c.torque(0) == e.torque(0));
    REQUIRE(c.torque(1) == e.torque(1));
    REQUIRE(c.fault == e.fault);
  }
}

TEMPLATE_TEST_CASE("3-joint controllers given the closed form's trigonometry command what they "
                   "compute alone",
                   "[control][trig][chain]", float, double) {
  // The firmware's three-joint tick gives the controller ThreeLinkKernel's trigonometry; here
  // it comes from std::sin/std::cos of the test (each field from its own angle sum).
  using S = TestType;
  STATIC_REQUIRE(kTakesJointTrig<GravityCompensation<S, 3>, S>);
  STATIC_REQUIRE(kTakesJointTrig<PdGravity<S, 3>, S>);
  STATIC_REQUIRE(kTakesJointTrig<ComputedTorque<S, 3>, S>);
  ThreeLinkOptions<double> o;
  o.torque_limit = JointVector<double, 3>(200, 150, 100);
  const LegChain<S, 3> leg =
      try_make_leg_chain3(Subject<double>{1.75, 70}, o).value().template cast<S>();
  PdGains<S, 3> gains;
  gains.ki = JointVector<S, 3>(S(20), S(10), S(2));
  GravityCompensation<S, 3> g_a(leg, true), g_b(leg, true);
  PdGravity<S, 3> pd_a(leg, gains), pd_b(leg, gains);
  ComputedTorque<S, 3> ct_a(leg), ct_b(leg);
  test::Sampler<S> s;
  auto sample3 = [&s](double scale) -> JointVector<S, 3> {  // a value: not an expression
    const Vector2<S> a = s.speeds();
    const Vector2<S> b = s.speeds();
    return JointVector<S, 3>(a(0), a(1), b(0)) * static_cast<S>(scale);
  };
  for (int i = 0; i < 3000; ++i) {
    const JointVector<S, 3> q = sample3(0.3);
    const JointState<S, 3> x = make_state(q, sample3(1.0));
    Reference<S, 3> ref;
    ref.q = sample3(0.3);
    ref.qd = sample3(1.0);
    ref.qdd = sample3(10.0);
    const double q1 = static_cast<double>(q(0)), q2 = static_cast<double>(q(1)),
                 q3 = static_cast<double>(q(2));
    detail::ThreeLinkTrig<S> trig{};
    trig.c2 = static_cast<S>(std::cos(q2));
    trig.s2 = static_cast<S>(std::sin(q2));
    trig.c3 = static_cast<S>(std::cos(q3));
    trig.s3 = static_cast<S>(std::sin(q3));
    trig.c23 = static_cast<S>(std::cos(q2 + q3));
    trig.s23 = static_cast<S>(std::sin(q2 + q3));
    trig.cphi1 = static_cast<S>(std::cos(q1));
    trig.cphi2 = static_cast<S>(std::cos(q1 + q2));
    trig.cphi3 = static_cast<S>(std::cos(q1 + q2 + q3));
    // Torques of up to 10^3 N m here (computed torque at 10 rad/s^2 and more).
    const double tol = std::is_same_v<S, float> ? 1e-4 : 1e-11;
    for (auto [a, b] : {std::pair{g_a.update(x, trig, ref, S(1e-3)), g_b.update(x, ref, S(1e-3))},
                        std::pair{pd_a.update(x, trig, ref, S(1e-3)), pd_b.update(x, ref, S(1e-3))},
                        std::pair{ct_a.update(x, trig, ref, S(1e-3)),
                                  ct_b.update(x, ref, S(1e-3))}}) {
      for (int j = 0; j < 3; ++j) {
        INFO("sample " << i << " joint " << j);
        REQUIRE(test::near(static_cast<double>(a.requested(j)),
                           static_cast<double>(b.requested(j)), tol));
      }
      REQUIRE(a.saturated == b.saturated);
    }
  }
}
