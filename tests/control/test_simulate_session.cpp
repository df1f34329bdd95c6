// The session as a library function (control/simulate_session.hpp) and the one closed-loop
// driver under it (control/closed_loop.hpp): validate() names each rejected option; the
// summary is what its rows say; without a patient the driver is the plain loop, bit for bit.
#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "exoleg/control/simulate_session.hpp"
#include "support/failing_plant.hpp"

using namespace exoleg;
using namespace exoleg::control;

namespace {

/// The legs of a session whose real leg is the believed one (a 1.75 m, 70 kg subject).
SessionLegs same_legs() {
  const Subject<double> s{1.75, 70};
  SessionLegs legs;
  legs.believed = make_leg_model(s);
  legs.real = legs.believed;
  const Result<LegModel<double>> p = patient_leg_model(s, ModelOptions<double>{});
  REQUIRE(p.ok());
  legs.believed_patient = p.value();
  legs.real_patient = p.value();
  return legs;
}

std::string field_of(const SessionOptions& o, const SessionReference& r = sine_reference()) {
  const Error e = validate(o, r);
  return e ? std::string(e.field) : std::string("ok");
}

using test::FailingPlant;

/// A patient who never pushes: the patient path of the driver with a zero torque.
struct StillPatient {
  template <class S>
  Vector2<S> torque(const S&, const Reference<S>&, const State<S>&) noexcept {
    return Vector2<S>::Zero();
  }
};

}  // namespace

TEST_CASE("validate(SessionOptions): each bad option is rejected with its own field",
          "[control][session]") {
  const SessionOptions defaults;
  CHECK(field_of(defaults) == "ok");
  const struct {
    std::function<void(SessionOptions&)> set;
    const char* field;
  } cases[] = {
      {[](SessionOptions& o) { o.rate = 5; }, "rate"},
      {[](SessionOptions& o) { o.rate = 2e5; }, "rate"},
      {[](SessionOptions& o) { o.t_end = 0; }, "t_end"},
      {[](SessionOptions& o) { o.t_end = -1; }, "t_end"},
      {[](SessionOptions& o) { o.t_end = 3601; }, "t_end"},
      {[](SessionOptions& o) { o.t_end = std::nan(""); }, "t_end"},
      {[](SessionOptions& o) { o.t_end = 1e-4; }, "samples"},  // less than one sample at 1 kHz
      {[](SessionOptions& o) { o.rate = 1e5, o.t_end = 3600; }, "samples"},
      {[](SessionOptions& o) { o.substeps = 0; }, "substeps"},
      {[](SessionOptions& o) { o.rom.knee_flexion_max = deg_to_rad(200.0); }, "knee_flexion_max"},
      {[](SessionOptions& o) { o.safe_damping = Vector2<double>(101, 0); }, "safe_damping"},
      {[](SessionOptions& o) { o.safe_damping = Vector2<double>(0, -1); }, "safe_damping"},
      {[](SessionOptions& o) { o.initial = State<double>(0, std::nan(""), 0, 0); }, "initial"},
      {[](SessionOptions& o) { o.gains.stiffness = Vector2<double>(1, 10001); }, "stiffness"},
      {[](SessionOptions& o) { o.gains.damping = Vector2<double>(-1, 1); }, "damping"},
      {[](SessionOptions& o) { o.assist.forgetting = 1; }, "forgetting"},
      {[](SessionOptions& o) { o.assist.gain = Vector2<double>(1e5, 1); }, "learning_gain"},
      {[](SessionOptions& o) { o.assist.initial_support = 2.5; }, "initial_support"},
      {[](SessionOptions& o) { o.patient = PatientOptions<double>{}, o.patient->effort = 3; },
       "effort"},
      // 2.047 s of delay line at 1 kHz
      {[](SessionOptions& o) { o.patient = PatientOptions<double>{}, o.patient->delay = 2.1; },
       "delay"},
      {[](SessionOptions& o) { o.patient = PatientOptions<double>{}, o.patient->spasticity = -1; },
       "spasticity"},
  };
  for (const auto& c : cases) {
    SessionOptions o;
    c.set(o);
    INFO(c.field);
    CHECK(field_of(o) == c.field);
  }
  // The same delay fits at a lower rate: the bound is the delay line's.
  SessionOptions slow;
  slow.rate = 500;
  slow.patient = PatientOptions<double>{};
  slow.patient->delay = 2.1;
  CHECK(field_of(slow) == "ok");
  // Assist-as-needed learns per repetition: it needs a periodic reference.
  SessionOptions aan;
  aan.controller = ControllerKind::assist_as_needed;
  CHECK(field_of(aan) == "ok");
  CHECK(field_of(aan, minimum_jerk_reference()) == "reference_period");
  RecordedMotion one;
  one.t = {0.0};
  one.q = {Vector2<double>(-1.5, 1.5)};
  CHECK(field_of(SessionOptions{}, mirror_reference(one)) == "recording");
  // simulate_session rejects the options before any row.
  long rows = 0;
  SessionOptions bad;
  bad.gains.damping = Vector2<double>(2000, 1);
  const Result<SessionSummary> r =
      simulate_session(same_legs(), sine_reference(), bad, [&](const SessionRow&) { ++rows; });
  REQUIRE_FALSE(r.ok());
  CHECK(std::string(r.error().field) == "damping");
  CHECK(r.error().max == 1000);
  CHECK(rows == 0);
}

TEST_CASE("controller_kind reads back every controller_name", "[control][session]") {
  for (const ControllerKind k :
       {ControllerKind::gravity, ControllerKind::pd_gravity, ControllerKind::computed_torque,
        ControllerKind::lqr, ControllerKind::transparent, ControllerKind::impedance,
        ControllerKind::assist_as_needed}) {
    CHECK(controller_kind(controller_name(k)) == k);
  }
  CHECK(controller_kind("assist_as_needed") == ControllerKind::assist_as_needed);
  CHECK_FALSE(controller_kind("pid").has_value());
  CHECK_FALSE(controller_kind("").has_value());
}

TEST_CASE("A session's summary is what its rows say", "[control][session]") {
  const SessionLegs legs = same_legs();
  const auto controller = GENERATE(ControllerKind::pd_gravity, ControllerKind::computed_torque,
                                   ControllerKind::impedance, ControllerKind::assist_as_needed);
  const bool with_patient = GENERATE(false, true);
  INFO(controller_name(controller) << (with_patient ? " with a patient" : ""));
  SessionOptions o;
  o.controller = controller;
  o.t_end = 4.5;  // more than one repetition of the 2 s sine
  o.substeps = 2;
  // A knee reference beyond the range of motion (flexion max 135 deg): clipped ticks.
  const SessionReference ref = sine_reference(120, 25, 0, 10, 2);
  if (with_patient) {
    o.patient = PatientOptions<double>{};
    o.patient->effort = 0.5;
  }
  std::vector<SessionRow> rows;
  const Result<SessionSummary> r =
      simulate_session(legs, ref, o, [&](const SessionRow& row) { rows.push_back(row); });
  REQUIRE(r.ok());
  const SessionSummary& s = r.value();
  REQUIRE_FALSE(s.plant_failed);
  REQUIRE(static_cast<long>(rows.size()) == o.ticks() + 1);
  CHECK(s.rows == o.ticks() + 1);
  // Recompute from the rows: time, tracking error before a fault, peaks, counts, work.
  Vector2<double> sum_sq = Vector2<double>::Zero();
  long tracked = 0;
  Vector2<double> peak = Vector2<double>::Zero();
  long clipped = 0;
  long saturated = 0;
  Fault fault = Fault::none;
  double exo_work = 0;
  double patient_work = 0;
  for (std::size_t k = 0; k < rows.size(); ++k) {
    const SessionRow& row = rows[k];
    CHECK(row.t == Approx(static_cast<double>(k) * o.dt()).margin(1e-12));
    if (fault == Fault::none && row.tick.fault == Fault::none) {
      for (int i = 0; i < 2; ++i) sum_sq(i) += std::pow(row.tick.ref.q(i) - row.x(2 * i), 2);
      ++tracked;
    } else if (fault == Fault::none) {
      fault = row.tick.fault;
    }
    for (int i = 0; i < 2; ++i) peak(i) = std::max(peak(i), std::abs(row.tick.torque(i)));
    clipped += row.tick.clipped != 0;
    saturated += row.tick.command.is_saturated();
    if (!with_patient) CHECK(row.patient_torque.isZero());
    if (k + 1 < rows.size()) {  // the work over the tick k -> k + 1, torques held
      for (int i = 0; i < 2; ++i) {
        const double dq = rows[k + 1].x(2 * i) - row.x(2 * i);
        exo_work += std::max(row.tick.torque(i) * dq, 0.0);
        patient_work += std::max(row.patient_torque(i) * dq, 0.0);
      }
    }
  }
  CHECK(clipped > 0);
  CHECK(s.clipped_ticks == clipped);
  CHECK(s.saturated_ticks == saturated);
  CHECK(s.fault == fault);
  CHECK(s.tracked_rows == tracked);
  const Vector2<double> rms = (sum_sq / static_cast<double>(tracked)).cwiseSqrt();
  CHECK(s.rms_tracking_error()(0) == Approx(rms(0)).epsilon(1e-12));
  CHECK(s.rms_tracking_error()(1) == Approx(rms(1)).epsilon(1e-12));
  CHECK(s.peak_torque == peak);
  CHECK(s.measures.samples == static_cast<long>(rows.size()));
  CHECK(s.measures.exo_positive_work == Approx(exo_work).epsilon(1e-12));
  CHECK(s.measures.patient_positive_work == Approx(patient_work).margin(1e-15));
  if (with_patient) CHECK(patient_work > 0);
  // Repetitions (of the 2 s period) with a patient or assist-as-needed only.
  const bool repeats = with_patient || controller == ControllerKind::assist_as_needed;
  CHECK(s.period == 2);
  CHECK(s.repetitions.size() == (repeats ? 3U : 0U));  // 4.5 s: two whole and a part
  long in_reps = 0;
  for (const auto& m : s.repetitions) in_reps += m.samples;
  if (repeats) CHECK(in_reps == static_cast<long>(rows.size()));
}

TEST_CASE("A fault latched from the start: no tracking error is counted, the fault is timed",
          "[control][session]") {
  SessionOptions o;
  o.t_end = 0.2;
  o.initial = State<double>(0.5, 0, 1.5, 0);  // knee hyperextended far outside the range
  std::vector<SessionRow> rows;
  const Result<SessionSummary> r = simulate_session(
      same_legs(), sine_reference(), o, [&](const SessionRow& row) { rows.push_back(row); });
  REQUIRE(r.ok());
  CHECK(r.value().fault == Fault::knee_out_of_range);
  CHECK(r.value().fault_time == 0);
  CHECK(r.value().tracked_rows == 0);
  CHECK(rows.front().tick.fault == Fault::knee_out_of_range);
}

TEST_CASE("A failing plant stops the session and says when", "[control][session]") {
  const SessionLegs legs = same_legs();
  SessionOptions o;
  o.t_end = 1;
  long rows = 0;
  const FailingPlant plant{Rk4Plant<double>{legs.real, 2}, 100};
  const Result<SessionSummary> r =
      simulate_session(legs, sine_reference(), o, plant, [&](const SessionRow&) { ++rows; });
  REQUIRE(r.ok());
  CHECK(r.value().plant_failed);
  CHECK(rows == 101);  // ticks 0..100 were run; the 101st advance (from t = 0.1 s) failed
  CHECK(r.value().rows == 101);
  CHECK(r.value().plant_failure_time == Approx(0.1));
}

TEST_CASE("The RK4 overload is the session on Rk4Plant{real, substeps}", "[control][session]") {
  const SessionLegs legs = same_legs();
  SessionOptions o;
  o.t_end = 0.5;
  o.substeps = 3;
  std::vector<State<double>> a;
  std::vector<State<double>> b;
  REQUIRE(simulate_session(legs, sine_reference(), o, [&](const SessionRow& r) {
            a.push_back(r.x);
          }).ok());
  REQUIRE(simulate_session(legs, sine_reference(), o, Rk4Plant<double>{legs.real, 3},
                           [&](const SessionRow& r) { b.push_back(r.x); })
              .ok());
  CHECK(a == b);
}

TEMPLATE_TEST_CASE("run_closed_loop without a patient is the plain loop, bit for bit", "[control]",
                   float, double) {
  using S = TestType;
  const LegModel<S> m = make_leg_model<double>(Subject<double>{1.75, 70}).template cast<S>();
  const Vector2<S> rest = from_clinical(ClinicalAngles<S>{deg_to_rad(S(80)), S(0)});
  const Sinusoid<S> sine{rest, Vector2<S>(S(-0.3), S(0.2)), Vector2<S>(S(0.5), S(0.5)),
                         Vector2<S>::Zero()};
  const Rk4Plant<S> plant{m, 2};
  const S dt = S(0.001);
  const long ticks = 1500;
  const State<S> x0 = sine.sample(S(0)).state();
  auto reference = [&](const S& t, const State<S>&) { return sine.sample(t); };
  // The loop written out: tick, then advance under the held torque.
  std::vector<Vector2<S>> plain;
  State<S> x = x0;
  {
    ControlSession<S, ComputedTorque<S>> session(ComputedTorque<S>(m), ReferenceLimits<S>{},
                                                 SafetyLimits<S>{});
    for (long k = 0; k < ticks; ++k) {
      const S t = S(k) * dt;
      const TickResult<S> r = session.tick(x, sine.sample(t), dt);
      plain.push_back(r.torque);
      x = plant.advance(x, r.torque, t, dt);
    }
  }
  // The driver with no patient, and with a patient who never pushes.
  auto drive = [&](auto&&... patient) {
    ControlSession<S, ComputedTorque<S>> session(ComputedTorque<S>(m), ReferenceLimits<S>{},
                                                 SafetyLimits<S>{});
    std::vector<Vector2<S>> seen;
    const ClosedLoopRun<S> run = run_closed_loop(
        session, plant, x0, reference, dt, ticks,
        [&](const S&, const State<S>&, const TickResult<S>& r) { seen.push_back(r.torque); },
        patient...);
    CHECK(run.finite);
    CHECK(run.ticks == ticks);
    CHECK(run.x == x);
    CHECK(seen == plain);
  };
  drive();
  drive(NoPatient{});
  StillPatient still;
  drive(still);
}
