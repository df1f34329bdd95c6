// Long and unattended runs (docs/inputs.md, "Long runs"): the library's session loop
// (control/session.hpp, run_closed_loop of control/closed_loop.hpp, the RK4 plant of
// sim/plant.hpp) for one hour at 1 kHz, 3.6e6 ticks, with every controller (the cooperative
// ones with the simulated patient in the loop), run as fast as it goes. It must finish, stay finite, latch no fault on the default therapy (the sine of
// `exoleg control`), allocate nothing in the loop (memory flat: the replaced operator new of
// support/counting_allocator.cpp counts every allocation), and track as well in the last
// minute as in the second (no drift of the controller's or the limiter's state over an hour).
//
// Compiled at -O2 in every build type (tests/CMakeLists.txt): the question is the loop over
// an hour's ticks, and Debug's unoptimized Eigen would take minutes for it.
#include <algorithm>
#include <atomic>
#include <catch2/catch.hpp>
#include <cmath>
#include <string>

#include "exoleg/control/control.hpp"
#include "exoleg/control/cooperative.hpp"
#include "exoleg/control/patient.hpp"
#include "support/counting_allocator.hpp"

using namespace exoleg;
using namespace exoleg::control;

namespace {

constexpr long kTicks = 3600L * 1000L;  // one hour at 1 kHz
constexpr double kDt = 1e-3;            // [s]

/// What the observer sees over the run, without allocating.
struct Watch {
  long faults = 0;
  double worst_error_min2 = 0;  // largest |tracking error| in minute 2 [rad]
  double worst_error_last = 0;  // ... in the last minute [rad]
  double max_speed = 0;         // [rad/s]
};

/// The default session of `exoleg control --reference sine` (commands/control_reference.cpp):
/// knee flexion 75 +- 15 deg, ankle 0 +- 10 deg, 4 s cycles.
Sinusoid<double> default_sine() {
  Sinusoid<double> sine;
  sine.center = from_clinical(ClinicalAngles<double>{deg_to_rad(75.0), 0.0});
  sine.amplitude = Eigen::Vector2d(-deg_to_rad(15.0), deg_to_rad(10.0));
  sine.frequency = Eigen::Vector2d::Constant(0.25);
  sine.phase = Eigen::Vector2d::Constant(kHalfPi);
  return sine;
}

template <class Controller>
void one_hour(const char* name, const Controller& c, SafetyLimits<double> safety) {
  INFO(name);
  const LegModeld leg = make_leg_model(Subject<double>{1.75, 70.0});
  const Sinusoid<double> sine = default_sine();
  const ReferenceLimits<double> limits;
  safety.torque_limit = leg.torque_limit;
  ControlSession<double, Controller> session(c, limits, safety);
  const Rk4Plant<double> plant{leg, 4};
  ReferenceLimiter<double> first(limits);
  const State<double> x0 = first.limit(sine.sample(0), kDt).ref.state();
  Watch w;
  auto reference = [&sine](double t, const State<double>&) { return sine.sample(t); };
  auto observe = [&w](double t, const State<double>& x, const TickResult<double>& r) {
    if (r.fault != Fault::none) ++w.faults;
    const double e = (angles(x) - r.ref.q).cwiseAbs().maxCoeff();
    if (t >= 60 && t < 120) w.worst_error_min2 = std::max(w.worst_error_min2, e);
    if (t >= 3540) w.worst_error_last = std::max(w.worst_error_last, e);
    w.max_speed = std::max(w.max_speed, velocities(x).cwiseAbs().maxCoeff());
  };

  const long before = g_allocations.load();
  const ClosedLoopRun<double> run =
      run_closed_loop(session, plant, x0, reference, kDt, kTicks, observe);
  const long allocations = g_allocations.load() - before;

  CHECK(run.ticks == kTicks);  // finished
  CHECK(run.finite);
  CHECK(all_finite(run.x));
  CHECK(allocations == 0);  // memory flat: nothing allocated in 3.6e6 ticks
  CHECK(w.faults == 0);
  CHECK(session.fault() == Fault::none);
  CHECK(w.max_speed < deg_to_rad(360.0));  // the supervisor's overspeed limit, never near
  if (safety.check_tracking) {
    // A periodic reference and a time-invariant loop: the last minute tracks as minute 2 did
    // (2 % slack for the sampling of the worst case), and within the supervisor's 15 deg.
    CHECK(w.worst_error_last <= 1.02 * w.worst_error_min2 + 1e-9);
    CHECK(w.worst_error_last < deg_to_rad(15.0));
  }
}

/// The same hour for a patient-cooperative controller (control/cooperative.hpp) with the
/// simulated patient of `exoleg control --patient effort=F` in the loop (control/patient.hpp,
/// run_closed_loop with it): the plant is the real leg, the patient's torque adds to the motors'.
/// The tracking-error fault is off, as for these modes in `exoleg control` (transparent mode
/// follows the patient, not the reference). Drift: the last minute's worst error is at most
/// `growth` times the worst of minutes 2 to 59 (1: no drift at all).
template <class Controller>
void one_hour_with_patient(const char* name, const Controller& c, const LegModeld& patient_leg,
                           double effort, double growth) {
  INFO(name << ", effort " << effort);
  const LegModeld leg = make_leg_model(Subject<double>{1.75, 70.0});
  const Sinusoid<double> sine = default_sine();
  const ReferenceLimits<double> limits;
  SafetyLimits<double> safety;
  safety.torque_limit = leg.torque_limit;
  safety.check_tracking = false;
  ControlSession<double, Controller> session(c, limits, safety);
  PatientOptions<double> po;
  po.effort = effort;
  SimulatedPatient<double> patient(patient_leg, po, kDt);
  const Rk4Plant<double> plant{leg, 2};
  ReferenceLimiter<double> first(limits);
  const State<double> x0 = first.limit(sine.sample(0), kDt).ref.state();
  long faults = 0;
  double worst_before = 0, worst_last = 0, max_speed = 0;
  auto reference = [&sine](double t, const State<double>&) { return sine.sample(t); };
  auto observe = [&](double t, const State<double>& x, const TickResult<double>& r,
                     const Eigen::Vector2d&) {
    if (r.fault != Fault::none) ++faults;
    const double e = (angles(x) - r.ref.q).cwiseAbs().maxCoeff();
    if (t >= 60 && t < 3540) worst_before = std::max(worst_before, e);
    if (t >= 3540) worst_last = std::max(worst_last, e);
    max_speed = std::max(max_speed, velocities(x).cwiseAbs().maxCoeff());
  };
  const long before = g_allocations.load();
  const ClosedLoopRun<double> run =
      run_closed_loop(session, plant, x0, reference, kDt, kTicks, observe, patient);
  const long allocations = g_allocations.load() - before;
  CHECK(run.finite);
  CHECK(all_finite(run.x));
  CHECK(allocations == 0);  // memory flat
  CHECK(faults == 0);
  CHECK(session.fault() == Fault::none);
  CHECK(max_speed < deg_to_rad(360.0));
  INFO("worst |error| in minutes 2-59 " << worst_before << " rad, in the last " << worst_last);
  CHECK(worst_last <= growth * worst_before + 1e-9);
  CHECK(worst_last < deg_to_rad(15.0));
}

LegModeld patient_leg() {
  const Result<LegModeld> p =
      patient_leg_model(Subject<double>{1.75, 70.0}, ModelOptions<double>{});
  REQUIRE(p.ok());
  return p.value();
}

}  // namespace

TEST_CASE("One hour at 1 kHz with a patient: transparent, impedance, assist-as-needed",
          "[longrun][slow]") {
  const LegModeld leg = make_leg_model(Subject<double>{1.75, 70.0});
  const LegModeld pl = patient_leg();
  one_hour_with_patient("transparent", Transparent<double>(leg, pl), pl, 1.0, 1.0);
  one_hour_with_patient("impedance", Impedance<double>(leg, pl), pl, 0.5, 1.0);
  AssistOptions<double> ao;
  ao.period = 4;  // the sine's
  // Assist-as-needed drifts slowly: its worst knee error was 0.0580 rad in minutes 2-59 and
  // 0.0686 rad (+18 %) in the last minute (docs/control.md: the repetition-to-repetition
  // learning has no low-pass filter). Bounded at +50 %, so that a faster growth fails.
  one_hour_with_patient("assist-as-needed",
                        AssistAsNeeded<double>(leg, pl, ImpedanceGains<double>{}, ao), pl, 0.8,
                        1.5);
}

TEST_CASE("One hour at 1 kHz: gravity compensation", "[longrun][slow]") {
  SafetyLimits<double> s;
  s.check_tracking = false;  // it does not track (as `exoleg control --controller gravity`)
  one_hour("gravity", GravityCompensation<double>(make_leg_model(Subject<double>{1.75, 70.0})), s);
}

TEST_CASE("One hour at 1 kHz: PD + gravity", "[longrun][slow]") {
  one_hour("pd-gravity", PdGravity<double>(make_leg_model(Subject<double>{1.75, 70.0})),
           SafetyLimits<double>{});
}

TEST_CASE("One hour at 1 kHz: computed torque", "[longrun][slow]") {
  one_hour("computed-torque", ComputedTorque<double>(make_leg_model(Subject<double>{1.75, 70.0})),
           SafetyLimits<double>{});
}

TEST_CASE("One hour at 1 kHz: LQR", "[longrun][slow]") {
  const LegModeld leg = make_leg_model(Subject<double>{1.75, 70.0});
  const Eigen::Vector2d q0 = from_clinical(ClinicalAngles<double>{deg_to_rad(75.0), 0.0});
  const Result<LqrDesign<double>> d = design_lqr(leg, q0);
  REQUIRE(d.ok());
  one_hour("lqr", Lqr<double>(leg, d.value().K), SafetyLimits<double>{});
}
