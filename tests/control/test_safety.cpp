// The safety supervisor inside a running session: every fault latches on the tick its
// condition is met, zeroes the torque from that tick, stays latched until reset, and keeps
// the first fault. Reference clipping is reported and is not a fault.
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>

#include "exoleg/control/control.hpp"

using namespace exoleg;
using namespace exoleg::control;

namespace {

template <class S>
Vector2<S> seated(double knee_deg, double ankle_deg) {
  return from_clinical(ClinicalAngles<S>{deg_to_rad(S(knee_deg)), deg_to_rad(S(ankle_deg))});
}

template <class S>
struct Bench {
  LegModel<S> model = make_leg_model<double>(Subject<double>{1.75, 70}).template cast<S>();
  SafetyLimits<S> limits{};
  ControlSession<S, PdGravity<S>> session{PdGravity<S>(model), ReferenceLimits<S>{}, limits};
  State<S> rest = make_state(seated<S>(90, 0), Vector2<S>(Vector2<S>::Zero()));
  Reference<S> hold = set_point(seated<S>(90, 0));
  const S dt = S(0.001);

  explicit Bench(const SafetyLimits<S>& l = SafetyLimits<S>{})
      : limits(l), session(PdGravity<S>(model), ReferenceLimits<S>{}, l) {}
};

/// Feeds `bad` for one tick after 10 good ticks; checks latch, zero torque, persistence with
/// good input, and reset.
template <class S>
void check_latches(Bench<S>& b, const State<S>& bad, const Reference<S>& bad_ref, Fault expected) {
  for (int k = 0; k < 10; ++k) {
    const TickResult<S> r = b.session.tick(b.rest, b.hold, b.dt);
    REQUIRE(r.fault == Fault::none);
    // Holding the seated rest needs the gravity torque: nonzero output while running.
    REQUIRE(r.torque.norm() > S(0.1));
  }
  const TickResult<S> r = b.session.tick(bad, bad_ref, b.dt);
  CHECK(r.fault == expected);  // latched in this very tick
  CHECK(r.torque(0) == S(0));
  CHECK(r.torque(1) == S(0));
  for (int k = 0; k < 100; ++k) {  // good input again: stays latched, torque stays zero
    const TickResult<S> g = b.session.tick(b.rest, b.hold, b.dt);
    CHECK(g.fault == expected);
    CHECK(g.torque.norm() == S(0));
  }
  b.session.reset();
  const TickResult<S> after = b.session.tick(b.rest, b.hold, b.dt);
  CHECK(after.fault == Fault::none);
  CHECK(after.torque.norm() > S(0.1));
}

}  // namespace

TEMPLATE_TEST_CASE("Each fault latches within one tick, zeroes the torque, holds until reset",
                   "[safety]", float, double) {
  using S = TestType;
  const S nan = std::numeric_limits<S>::quiet_NaN();
  SECTION("NaN angle") {
    Bench<S> b;
    State<S> x = b.rest;
    x(0) = nan;
    check_latches(b, x, b.hold, Fault::sensor_not_finite);
  }
  SECTION("NaN speed") {
    Bench<S> b;
    State<S> x = b.rest;
    x(3) = nan;
    check_latches(b, x, b.hold, Fault::sensor_not_finite);
  }
  SECTION("NaN reference") {
    Bench<S> b;
    Reference<S> r = b.hold;
    r.q(1) = nan;
    check_latches(b, b.rest, r, Fault::reference_not_finite);
  }
  SECTION("knee outside the ROM plus margin (hyperextension)") {
    Bench<S> b;
    // ROM knee 0..135 deg flexion, margin 5 deg: -6 deg faults ...
    check_latches(b, make_state(seated<S>(-6, 0), Vector2<S>(Vector2<S>::Zero())), b.hold,
                  Fault::knee_out_of_range);
  }
  SECTION("ankle outside the ROM plus margin (plantarflexion)") {
    Bench<S> b;
    check_latches(b, make_state(seated<S>(90, -56), Vector2<S>(Vector2<S>::Zero())), b.hold,
                  Fault::ankle_out_of_range);
  }
  SECTION("knee overspeed") {
    Bench<S> b;
    State<S> x = b.rest;
    x(1) = b.limits.max_velocity(0) * S(1.01);
    check_latches(b, x, b.hold, Fault::knee_overspeed);
  }
  SECTION("ankle overspeed") {
    Bench<S> b;
    State<S> x = b.rest;
    x(3) = -b.limits.max_velocity(1) * S(1.01);
    check_latches(b, x, b.hold, Fault::ankle_overspeed);
  }
  SECTION("tracking error, zero persistence time") {
    SafetyLimits<S> l;
    l.tracking_time = S(0);
    Bench<S> b(l);
    // 20 deg behind the reference, over the 15 deg threshold.
    check_latches(b, make_state(seated<S>(110, 0), Vector2<S>(Vector2<S>::Zero())), b.hold,
                  Fault::knee_tracking);
  }
}

TEMPLATE_TEST_CASE("Inside the margin no fault, the tick the margin is crossed faults", "[safety]",
                   float, double) {
  using S = TestType;
  Bench<S> b;
  const TickResult<S> in =
      b.session.tick(make_state(seated<S>(-4, 0), Vector2<S>(Vector2<S>::Zero())), b.hold, b.dt);
  CHECK(in.fault == Fault::none);
  const TickResult<S> out =
      b.session.tick(make_state(seated<S>(-5.5, 0), Vector2<S>(Vector2<S>::Zero())), b.hold, b.dt);
  CHECK(out.fault == Fault::knee_out_of_range);
}

TEMPLATE_TEST_CASE("Tracking and saturation faults latch on the tick their time runs out",
                   "[safety]", float, double) {
  using S = TestType;
  SECTION("tracking error for 0.25 s") {
    Bench<S> b;
    const State<S> lagging = make_state(seated<S>(110, 0), Vector2<S>(Vector2<S>::Zero()));
    const int needed = static_cast<int>(std::lround(0.25 / 0.001));
    for (int k = 1; k < needed; ++k) {
      REQUIRE(b.session.tick(lagging, b.hold, b.dt).fault == Fault::none);
    }
    const TickResult<S> r = b.session.tick(lagging, b.hold, b.dt);  // tick number `needed`
    CHECK(r.fault == Fault::knee_tracking);
    CHECK(r.torque.norm() == S(0));
  }
  SECTION("an interrupted condition restarts the timer") {
    Bench<S> b;
    const State<S> lagging = make_state(seated<S>(110, 0), Vector2<S>(Vector2<S>::Zero()));
    for (int k = 0; k < 200; ++k)
      REQUIRE(b.session.tick(lagging, b.hold, b.dt).fault == Fault::none);
    REQUIRE(b.session.tick(b.rest, b.hold, b.dt).fault == Fault::none);
    for (int k = 0; k < 200; ++k)
      REQUIRE(b.session.tick(lagging, b.hold, b.dt).fault == Fault::none);
  }
  SECTION("saturation for 0.5 s") {
    SafetyLimits<S> l;
    l.check_tracking = false;
    Bench<S> c(l);
    // A straight-knee set point 90 deg away: the PD term alone asks for ~157 N m.
    const Reference<S> straight = set_point(seated<S>(0, 0));
    const int needed = static_cast<int>(std::lround(0.5 / 0.001));
    for (int k = 1; k < needed; ++k) {
      const TickResult<S> r = c.session.tick(c.rest, straight, c.dt);
      REQUIRE(r.command.is_saturated());
      REQUIRE(r.fault == Fault::none);
    }
    const TickResult<S> r = c.session.tick(c.rest, straight, c.dt);
    CHECK(r.fault == Fault::knee_saturation);
    CHECK(r.torque.norm() == S(0));
  }
}

TEST_CASE("The first fault is kept, later ones do not overwrite it", "[safety]") {
  Bench<double> b;
  State<double> x = b.rest;
  x(1) = 100;  // overspeed
  CHECK(b.session.tick(x, b.hold, b.dt).fault == Fault::knee_overspeed);
  x(0) = std::numeric_limits<double>::quiet_NaN();
  CHECK(b.session.tick(x, b.hold, b.dt).fault == Fault::knee_overspeed);
  CHECK(std::string(fault_name(b.session.fault())) == "knee_overspeed");
}

TEST_CASE("Safe damping: after a fault the output is sat(-D qd)", "[safety]") {
  SafetyLimits<double> l;
  l.safe_damping = Vector2<double>(2, 0.5);
  Bench<double> b(l);
  State<double> x = b.rest;
  x(1) = 7;  // 401 deg/s > 360 deg/s: knee overspeed
  x(3) = -3;
  const TickResult<double> r = b.session.tick(x, b.hold, b.dt);
  CHECK(r.fault == Fault::knee_overspeed);
  CHECK(r.torque(0) == Approx(-14.0));
  CHECK(r.torque(1) == Approx(1.5));
  x(1) = 20;  // would be -40 N m: saturated to the 15 N m limit
  CHECK(b.session.tick(x, b.hold, b.dt).torque(0) == Approx(-15.0));
}

TEST_CASE("Reference clipping is reported and is not a fault", "[safety]") {
  SafetyLimits<double> l;
  // The leg is held still here while the reference moves away: no tracking or saturation
  // faults, only the soft limit.
  l.check_tracking = false;
  l.check_saturation = false;
  Bench<double> b(l);
  const Reference<double> beyond = set_point(seated<double>(150, 0));  // > 135 deg flexion
  TickResult<double> r{};
  for (int k = 0; k < 2000; ++k) r = b.session.tick(b.rest, beyond, b.dt);
  CHECK((r.clipped & kKneeRangeClipped) != 0);
  CHECK(r.fault == Fault::none);
  CHECK(r.ref.q(0) == Approx(seated<double>(135, 0)(0)));
}
