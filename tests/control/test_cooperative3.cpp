// The cooperative controllers and the simulated patient of three joints (cooperative.hpp,
// patient.hpp with N = 3): the exoskeleton's part of the 3-link closed form against the
// difference of two Newton-Euler inverse dynamics (the leg with the exoskeleton, the patient's
// alone); the transparent mode's command at a known acceleration; the patient's torque against
// the patient leg's Newton-Euler; and sessions of 1.1 s gait strides with patients of effort
// 1, 0.5 and 0 (docs/control.md, "Three links: cooperative control").
#include <catch2/catch.hpp>
#include <cmath>

#include "exoleg/control/control.hpp"
#include "exoleg/control/simulate_session.hpp"
#include "support/test_support.hpp"

using namespace exoleg;
using namespace exoleg::control;

namespace {

ThreeLinkOptions<double> gait_options() {
  ThreeLinkOptions<double> o;
  o.torque_limit << 200, 150, 100;  // high enough for gait
  return o;
}

SessionLegs3 gait_legs() {
  const Subject<double> s{1.75, 70.0};
  SessionLegs3 legs;
  legs.believed = try_make_leg_chain3(s, gait_options()).value();
  legs.real = legs.believed;
  legs.believed_patient = patient_leg_model(s, gait_options()).value();
  legs.real_patient = legs.believed_patient;
  return legs;
}

/// A session of `strides` gait strides with controller `kind` and a patient of `effort`.
SessionSummaryOf<3> session(ControllerKind kind, double effort, double strides) {
  SessionOptions o;
  o.controller = kind;
  o.t_end = 1.1 * strides;
  o.patient3 = PatientOptions<double, 3>{};
  o.patient3->effort = effort;
  const Result<SessionSummaryOf<3>> r =
      simulate_session(gait_legs(), gait_reference(1.1), o, [](const SessionRowOf<3>&) {});
  REQUIRE(r.ok());
  return r.value();
}

double deg(double rad) { return rad * 180 / kPi; }

}  // namespace

TEST_CASE("The 3-link exoskeleton's constants are the difference of two legs' dynamics",
          "[control][cooperative][three_link]") {
  test::Sampler<double> rnd;
  for (int n = 0; n < 300; ++n) {
    // The same links without hardware: the patient's leg (masses, inertias of the segments).
    const double h = rnd.uniform_double(0.5, 2.5), m = rnd.uniform_double(5, 300);
    ThreeLinkOptions<double> o;
    o.exo_mass_thigh = rnd.uniform_double(0, 3);
    o.exo_mass_shank = rnd.uniform_double(0, 2);
    o.exo_mass_foot = rnd.uniform_double(0, 2);
    const LegChain<double, 3> exo_leg = try_make_leg_chain3(Subject<double>{h, m}, o).value();
    const LegChain<double, 3> patient = patient_leg_model(Subject<double>{h, m}, o).value();
    CHECK(patient.friction.isZero());
    const ThreeLinkCoefficients<double> d = exo_coefficients(exo_leg, patient);
    const Eigen::Vector3d q = rnd.vector3(-kPi, kPi), qd = rnd.vector3(-10, 10),
                          qdd = rnd.vector3(-100, 100);
    // Newton-Euler of each chain (dynamics/chain.hpp), not the closed form.
    const Eigen::Vector3d want =
        inverse_dynamics(exo_leg, q, qd, qdd) - inverse_dynamics(patient, q, qd, qdd);
    const Eigen::Vector3d got = inverse_dynamics(d, q, qd, qdd);
    CHECK((got - want).norm() <= 1e-10 * (1 + inverse_dynamics(exo_leg, q, qd, qdd).norm()));
    // Gravity only: the exoskeleton's gravity torques alone.
    ThreeLinkCoefficients<double> g = d;
    keep_gravity_only(g);
    const Eigen::Vector3d want_g = gravity(exo_leg, q) - gravity(patient, q);
    CHECK((inverse_dynamics(g, q, qd, qdd) - want_g).norm() <= 1e-10 * (1 + want_g.norm()));
  }
}

TEST_CASE("3-link transparent mode cancels the exoskeleton at the estimated acceleration",
          "[control][cooperative][three_link]") {
  const SessionLegs3 legs = gait_legs();
  TransparentOptions<double> opt;
  Transparent<double, 3> t(legs.believed, legs.believed_patient, opt);
  // A motion of constant acceleration: the filtered backward difference converges to it.
  const Eigen::Vector3d a(2.0, -3.0, 4.0), q0(-1.6, -0.4, 1.5), w0(0.1, 0.2, -0.3);
  const double dt = 1e-3;
  Eigen::Vector3d tau = Eigen::Vector3d::Zero();
  JointState<double, 3> x;
  for (int k = 0; k <= 1000; ++k) {
    const double s = k * dt;
    x = make_state(Eigen::Vector3d(q0 + w0 * s + 0.5 * a * s * s), Eigen::Vector3d(w0 + a * s));
    tau = t.update(x, Reference<double, 3>{}, dt).torque;
  }
  CHECK((t.acceleration_estimate() - a).norm() < 1e-6 * a.norm());
  const Eigen::Vector3d want = inverse_dynamics(legs.believed, angles(x), velocities(x), a) -
                               inverse_dynamics(legs.believed_patient, angles(x), velocities(x), a);
  CHECK((tau - want).norm() < 1e-5 * (1 + want.norm()));
}

TEST_CASE("The 3-link patient's torque is its leg's inverse dynamics of the intention",
          "[control][patient][three_link]") {
  const SessionLegs3 legs = gait_legs();
  PatientOptions<double, 3> p;
  p.effort = 0.7;
  p.stiffness.setZero();
  p.damping.setZero();
  SimulatedPatient<double, 3> patient(legs.real_patient, p, 1e-3);
  const GaitReference<double> gait(1.1);
  for (int k = 0; k < 200; ++k) {
    const double t = k * 1e-3;
    const Reference<double, 3> r = gait.sample(t);
    const JointState<double, 3> x = make_state(Eigen::Vector3d(r.q), Eigen::Vector3d(r.qd));
    const Eigen::Vector3d want = 0.7 * inverse_dynamics(legs.real_patient, r.q, r.qd, r.qdd);
    CHECK((patient.torque(t, r, x) - want).norm() <= 1e-10 * (1 + want.norm()));
  }
  // Spasticity resists each joint above the threshold speed, in each direction.
  const Eigen::Vector3d qd(2.0, -2.0, 0.1);
  const Eigen::Vector3d sp = spastic_torque<double, 3>(qd, 5.0, 0.5);
  CHECK(sp(0) == Approx(-7.5));
  CHECK(sp(1) == Approx(7.5));
  CHECK(sp(2) == 0.0);
}

TEST_CASE("3-link cooperative sessions of gait: who does the work, and who tracks",
          "[control][cooperative][three_link]") {
  // Transparent with a patient who can walk (effort 1): the patient does most of the positive
  // work and tracks within 2 deg RMS at every joint.
  const SessionSummaryOf<3> t1 = session(ControllerKind::transparent, 1.0, 10);
  CHECK(t1.fault == Fault::none);
  CHECK(t1.measures.patient_work_share() > 0.6);
  for (int i = 0; i < 3; ++i) CHECK(deg(t1.measures.rms_error()(i)) < 2.0);
  // Transparent cannot make a half-strength patient walk: the leg leaves the range.
  const SessionSummaryOf<3> t05 = session(ControllerKind::transparent, 0.5, 10);
  CHECK(t05.fault != Fault::none);
  // Impedance carries the half-strength patient without a fault, doing most of the work.
  const SessionSummaryOf<3> i05 = session(ControllerKind::impedance, 0.5, 10);
  CHECK(i05.fault == Fault::none);
  CHECK(i05.measures.patient_work_share() < 0.5);
  for (int i = 0; i < 3; ++i) CHECK(deg(i05.measures.rms_error()(i)) < 6.0);
  // Assist-as-needed guides the passive leg through the first stride and then learns a support
  // over 20 strides without a fault (the patient does no work).
  const SessionSummaryOf<3> a0 = session(ControllerKind::assist_as_needed, 0.0, 20);
  CHECK(a0.fault == Fault::none);
  REQUIRE(a0.repetitions.size() >= 20);
  for (int i = 0; i < 3; ++i) CHECK(deg(a0.repetitions.front().rms_error()(i)) < 1.0);
  CHECK(a0.repetitions.back().rms_support()(0) > 5.0);
  for (int i = 0; i < 3; ++i) CHECK(deg(a0.repetitions.back().rms_error()(i)) < 10.0);
  CHECK(a0.measures.patient_work_share() == 0.0);
}
