// The normal-gait reference and the 3-link closed loop (control/reference.hpp GaitReference,
// control/simulate_session.hpp): the header's table against the shipped CSV, the Fourier series
// against its samples and its own derivatives, the ranges of normal walking, and PD + gravity
// and computed torque following a stride on the 3-link leg within 2 deg RMS without a fault;
// the 3-link supervisor's hip faults.
#include <catch2/catch.hpp>
#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "exoleg/control/simulate_session.hpp"
#include "exoleg/exoleg.hpp"

using namespace exoleg;
using namespace exoleg::control;

namespace {
/// The CSV's rows of numbers (the header skipped).
std::vector<std::vector<double>> read_csv(const std::string& path) {
  std::ifstream in(path);
  REQUIRE(in.good());
  std::string line;
  std::getline(in, line);
  std::vector<std::vector<double>> rows;
  while (std::getline(in, line)) {
    std::vector<double> row;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) row.push_back(std::stod(cell));
    rows.push_back(row);
  }
  return rows;
}

LegChain<double, 3> gait_leg() {
  ThreeLinkOptions<double> o;
  o.torque_limit << 200, 150, 100;  // high enough for gait (the default 15 N m is not)
  return try_make_leg_chain3(Subject<double>{1.75, 70.0}, o).value();
}
}  // namespace

TEST_CASE("gait_data.hpp holds the means of data/gait/schwartz2008_free.csv", "[control][gait]") {
  const std::vector<std::vector<double>> rows = read_csv(EXOLEG_GAIT_CSV);
  REQUIRE(rows.size() == static_cast<std::size_t>(kGaitSamples));
  for (std::size_t k = 0; k < rows.size(); ++k) {
    REQUIRE(rows[k].size() == 7);
    CHECK(rows[k][0] == Approx(2.0 * static_cast<double>(k)));
    for (int i = 0; i < 3; ++i) {
      CHECK(kGaitMeanDeg[k][i] == rows[k][static_cast<std::size_t>(1 + 2 * i)]);
    }
  }
}

TEST_CASE("The gait reference: its samples, its derivatives, its period and its ranges",
          "[control][gait]") {
  const double T = 1.1;
  const GaitReference<double> g(T);
  const std::vector<std::vector<double>> rows = read_csv(EXOLEG_GAIT_CSV);
  const double d = kPi / 180;
  for (std::size_t k = 0; k + 1 < rows.size(); ++k) {
    const Reference<double, 3> r = g.sample(T * static_cast<double>(k) / 50.0);
    const ClinicalAngles3<double> c = to_clinical(Eigen::Vector3d(r.q));
    INFO(2 * k << " % of the stride");
    CHECK(std::abs(c.hip_flexion / d - rows[k][1]) < 0.25);
    CHECK(std::abs(c.knee_flexion / d - rows[k][3]) < 0.25);
    CHECK(std::abs(c.ankle_dorsiflexion / d - rows[k][5]) < 0.25);
  }
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e9), hi = -lo;
  const double h = 1e-5;
  for (int k = 0; k < 500; ++k) {
    const double t = T * k / 500.0;
    const Reference<double, 3> r = g.sample(t);
    lo = lo.cwiseMin(r.q);
    hi = hi.cwiseMax(r.q);
    // qd and qdd are the series' derivatives: central differences of q and qd.
    const Reference<double, 3> p = g.sample(t + h), m = g.sample(t - h);
    CHECK((r.qd - (p.q - m.q) / (2 * h)).cwiseAbs().maxCoeff() < 1e-5 * (1 + r.qd.norm()));
    CHECK((r.qdd - (p.qd - m.qd) / (2 * h)).cwiseAbs().maxCoeff() < 1e-4 * (1 + r.qdd.norm()));
    // Periodic with the stride time.
    CHECK((g.sample(t + T).q - r.q).cwiseAbs().maxCoeff() < 1e-12);
  }
  // Normal walking's sagittal ranges: hip about 40 deg, knee about 60, ankle 25-30.
  const Eigen::Vector3d motion = (hi - lo) / d;
  INFO("motion [deg] " << motion.transpose());
  CHECK(motion(0) == Approx(42.5).margin(1.0));
  CHECK(motion(1) == Approx(55.1).margin(1.0));
  CHECK(motion(2) == Approx(31.6).margin(1.0));
  // The whole stride inside the AAOS range of motion of the 3-link leg.
  const JointLimits<double, 3> rom = default_joint_limits<double, 3>();
  for (int i = 0; i < 3; ++i) {
    CHECK(lo(i) > rom.lower(i));
    CHECK(hi(i) < rom.upper(i));
  }
}

TEST_CASE("PD + gravity and computed torque follow normal gait on the 3-link leg",
          "[control][gait][chain]") {
  SessionLegs3 legs{gait_leg(), gait_leg()};
  for (const ControllerKind k : {ControllerKind::pd_gravity, ControllerKind::computed_torque}) {
    SessionOptions o;
    o.controller = k;
    o.t_end = 3 * 1.1;  // three strides
    long rows = 0;
    const Result<SessionSummaryOf<3>> r =
        simulate_session(legs, gait_reference(1.1), o, [&](const SessionRowOf<3>& row) {
          ++rows;
          CHECK(row.x.allFinite());
        });
    REQUIRE(r.ok());
    const SessionSummaryOf<3>& s = r.value();
    const Eigen::Vector3d settled_deg = s.rms_tracking_error_settled() / (kPi / 180);
    INFO(controller_name(k) << ": fault " << fault_name(s.fault) << ", RMS after the first "
                            << "stride [deg] " << settled_deg.transpose()
                            << ", peak torque [N m] " << s.peak_torque.transpose());
    CHECK(s.fault == Fault::none);
    CHECK(rows == o.ticks() + 1);
    CHECK(s.settled_rows == o.ticks() + 1 - 1100);
    CHECK(s.clipped_ticks == 0);  // the reference's speed passes the limiter
    for (int i = 0; i < 3; ++i) CHECK(s.rms_tracking_error_settled()(i) < 2 * kPi / 180);
    // The hip carries the whole leg: it needs the largest torque.
    CHECK(s.peak_torque(0) > s.peak_torque(1));
    CHECK(s.peak_torque(1) > s.peak_torque(2));
    CHECK((s.rms_torque().array() < s.peak_torque.array()).all());
  }
}

TEST_CASE("LQR about the mean gait posture follows normal gait on the 3-link leg",
          "[control][gait][lqr]") {
  const LegChain<double, 3> leg = gait_leg();
  const SessionLegs3 legs{leg, leg};
  SessionOptions o;
  o.controller = ControllerKind::lqr;
  o.t_end = 3 * 1.1;
  const Result<SessionSummaryOf<3>> r =
      simulate_session(legs, gait_reference(1.1), o, [](const SessionRowOf<3>&) {});
  REQUIRE(r.ok());
  const SessionSummaryOf<3>& s = r.value();
  const Eigen::Vector3d settled_deg = s.rms_tracking_error_settled() / (kPi / 180);
  INFO("RMS after the first stride [deg] " << settled_deg.transpose());
  // One linearization about the mean posture, the gravity of the reference fed forward: it
  // tracks the stride without a fault, within 5 deg per joint (PD + gravity's 2 deg target
  // is for the tracking controllers; docs/control.md).
  CHECK(s.fault == Fault::none);
  CHECK(s.saturated_ticks == 0);
  for (int i = 0; i < 3; ++i) CHECK(settled_deg(i) < 5.0);
}

TEST_CASE("A 3-link session refuses the 2-link leg's extras, naming them", "[control][gait]") {
  SessionLegs3 legs{gait_leg(), gait_leg()};
  auto none = [](const SessionRowOf<3>&) {};
  SessionOptions o;
  o.t_end = 0.01;
  // The cooperative controllers need the patient's leg alone (SessionLegs3::believed_patient).
  o.controller = ControllerKind::transparent;
  CHECK(std::string(simulate_session(legs, gait_reference(), o, none).error().field) ==
        "length");
  o.controller = ControllerKind::pd_gravity;
  // The 2-link patient (a 3-link session's is patient3) and the 2-link passive moments.
  o.patient = PatientOptions<double>{};
  CHECK(std::string(simulate_session(legs, gait_reference(), o, none).error().field) ==
        "patient");
  o.patient.reset();
  o.patient3 = PatientOptions<double, 3>{};
  o.patient3->passive = true;
  CHECK(std::string(simulate_session(legs, gait_reference(), o, none).error().field) ==
        "passive");
  o.patient3.reset();
  o.gains3.stiffness(0) = -1;
  const Result<SessionSummaryOf<3>> k = simulate_session(legs, gait_reference(), o, none);
  CHECK(std::string(k.error().field) == "stiffness");
  CHECK(k.error().index == 0);
  o.gains3 = ImpedanceGains<double, 3>{};
  o.safe_damping << 1, 1;
  CHECK(std::string(simulate_session(legs, gait_reference(), o, none).error().field) ==
        "safe_damping");
  o.safe_damping.setZero();
  const Result<SessionSummaryOf<3>> fast = simulate_session(legs, gait_reference(0.1), o, none);
  CHECK(fast.error().code == Errc::out_of_range);
  CHECK(std::string(fast.error().field) == "period");
}

TEST_CASE("The 3-link supervisor latches the hip's faults", "[control][safety][chain]") {
  SafetySupervisor<double, 3> sup;
  Reference<double, 3> ref;
  ref.q << -kPi / 2, 0, kPi / 2;
  Command<double, 3> cmd;
  JointState<double, 3> x = make_state(Eigen::Vector3d(ref.q), Eigen::Vector3d::Zero());
  CHECK(sup.evaluate(x, ref, cmd, 0.001).fault == Fault::none);
  x(0) = -kPi / 2 - 40 * kPi / 180;  // 40 deg of hip extension: AAOS allows 30 (+5 margin)
  CHECK(sup.evaluate(x, ref, cmd, 0.001).fault == Fault::hip_out_of_range);
  SafetySupervisor<double, 3> fast;
  x = make_state(Eigen::Vector3d(ref.q), Eigen::Vector3d(0, 0, 0));
  x(3) = 11.0;  // the knee at 630 deg/s
  CHECK(fast.evaluate(x, ref, cmd, 0.001).fault == Fault::knee_overspeed);
  CHECK(joint_fault<3>(0, JointCheck::saturation) == Fault::hip_saturation);
  CHECK(joint_fault<2>(0, JointCheck::saturation) == Fault::knee_saturation);
  CHECK(std::string(fault_name(Fault::hip_tracking)) == "hip_tracking");
}
