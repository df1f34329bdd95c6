// Therapy references, the limiter, mirroring and the clinical angles, checked against
// independent computations (finite differences, the closed-form minimum-jerk peak speed,
// anatomy of the seated posture) and against their limits.
#include <catch2/catch.hpp>
#include <cmath>
#include <random>
#include <vector>

#include "exoleg/control/control.hpp"
#include "support/test_support.hpp"

using namespace exoleg;
using namespace exoleg::control;

TEMPLATE_TEST_CASE("Clinical angles of the seated posture (docs/model.md)", "[clinical]", float,
                   double) {
  using S = TestType;
  const S pi = S(kPi);
  // The hanging shank is 90 deg of knee flexion; the foot aligned with it (the paper's passive
  // rest, theta2 = 0) is 90 deg of plantarflexion.
  const ClinicalAngles<S> hang = to_clinical(Vector2<S>(-pi / S(2), S(0)));
  CHECK(hang.knee_flexion == Approx(pi / S(2)));
  CHECK(hang.ankle_dorsiflexion == Approx(-pi / S(2)));
  // Shank along +x: straight knee. Foot at right angles: neutral ankle.
  const ClinicalAngles<S> straight = to_clinical(Vector2<S>(S(0), pi / S(2)));
  CHECK(straight.knee_flexion == Approx(0).margin(1e-7));
  CHECK(straight.ankle_dorsiflexion == Approx(0).margin(1e-7));
  // Standing (thigh vertical, hip above the knee): the hanging shank is a straight knee.
  const Posture<S> standing{-pi / S(2)};
  CHECK(to_clinical(Vector2<S>(-pi / S(2), S(0)), standing).knee_flexion == Approx(0).margin(1e-7));
  // Round trip.
  test::Sampler<S> rnd;
  for (int i = 0; i < 100; ++i) {
    const Vector2<S> q = rnd.angles();
    const Vector2<S> back = from_clinical(to_clinical(q, standing), standing);
    CHECK(back(0) == Approx(q(0)).margin(test::tol<S>()));
    CHECK(back(1) == Approx(q(1)).margin(test::tol<S>()));
  }
}

TEST_CASE("AAOS range of motion: theta1 in [-135, 0] deg, theta2 in [40, 110] deg", "[clinical]") {
  const JointLimits<double> l = joint_limits(RangeOfMotion<double>{});
  CHECK(rad_to_deg(l.lower(0)) == Approx(-135));
  CHECK(rad_to_deg(l.upper(0)) == Approx(0).margin(1e-12));
  CHECK(rad_to_deg(l.lower(1)) == Approx(40));
  CHECK(rad_to_deg(l.upper(1)) == Approx(110));
  CHECK(!validate(RangeOfMotion<double>{}));
  RangeOfMotion<double> bad;
  bad.knee_flexion_max = bad.knee_flexion_min;  // empty
  CHECK(validate(bad).code == Errc::out_of_range);
  bad = RangeOfMotion<double>{};
  bad.ankle_dorsiflexion_max = std::nan("");
  CHECK(validate(bad).code == Errc::not_finite);
  // A patient's own, smaller range (e.g. after knee surgery: 10..90 deg).
  RangeOfMotion<double> patient;
  patient.knee_flexion_min = deg_to_rad(10.0);
  patient.knee_flexion_max = deg_to_rad(90.0);
  const JointLimits<double> p = joint_limits(patient);
  CHECK(p.contains(from_clinical(ClinicalAngles<double>{deg_to_rad(45.0), 0.0})));
  CHECK(!p.contains(from_clinical(ClinicalAngles<double>{deg_to_rad(100.0), 0.0})));
}

TEMPLATE_TEST_CASE("Minimum jerk: end points, derivatives, peak speed 15/8 D/T", "[reference]",
                   float, double) {
  using S = TestType;
  MinimumJerk<S> mj{Vector2<S>(S(-1.5), S(1.2)), Vector2<S>(S(-0.8), S(1.7)), S(0.5), S(2)};
  CHECK(mj.sample(S(0)).q == mj.from);
  CHECK(mj.sample(S(3)).q == mj.to);
  CHECK(mj.sample(S(2.5)).qd.norm() == Approx(0).margin(1e-6));
  // Flash & Hogan 1985: the peak speed, at mid-time, is 15/8 of the mean speed.
  const Reference<S> mid = mj.sample(S(1.5));
  CHECK(mid.qd(0) == Approx(S(15) / S(8) * S(0.7) / S(2)).epsilon(1e-5));
  CHECK(mid.qdd.norm() == Approx(0).margin(1e-4));
  CHECK(mid.q(0) == Approx(S(-1.15)).epsilon(1e-6));  // symmetric: halfway at mid-time
  const S h = S(1e-3);
  for (const S t : {S(0.7), S(1.1), S(2.2)}) {
    const Vector2<S> fd = (mj.sample(t + h).q - mj.sample(t - h).q) / (S(2) * h);
    const Vector2<S> fdd = (mj.sample(t + h).qd - mj.sample(t - h).qd) / (S(2) * h);
    const S tol = std::is_same_v<S, float> ? S(5e-3) : S(1e-5);
    CHECK(std::abs(fd(0) - mj.sample(t).qd(0)) <= tol);
    CHECK(std::abs(fdd(1) - mj.sample(t).qdd(1)) <= tol * S(10));
  }
}

TEST_CASE("Sinusoid: derivatives against finite differences", "[reference]") {
  Sinusoid<double> s{Vector2<double>(-1.3, 1.6), Vector2<double>(0.3, 0.2),
                     Vector2<double>(0.25, 0.5), Vector2<double>(-kHalfPi, 0.3)};
  const double h = 1e-5;
  for (const double t : {0.0, 0.37, 1.9, 3.3}) {
    const Vector2<double> fd = (s.sample(t + h).q - s.sample(t - h).q) / (2 * h);
    const Vector2<double> fdd = (s.sample(t + h).qd - s.sample(t - h).qd) / (2 * h);
    CHECK((fd - s.sample(t).qd).norm() <= 1e-7);
    CHECK((fdd - s.sample(t).qdd).norm() <= 1e-6);
  }
  CHECK(s.sample(0).qd(0) == Approx(0).margin(1e-6));  // phase -pi/2: starts at rest
}

TEST_CASE("Limiter: range and rate clipping, each reported", "[reference]") {
  ReferenceLimiter<double> lim;
  const JointLimits<double> box = lim.limits().range;
  const double dt = 0.001;
  const double vmax = lim.limits().max_velocity(0);
  // Inside everything: untouched.
  Reference<double> r = set_point(Vector2<double>(-1.2, 1.5));
  LimitedReference<double> out = lim.limit(r, dt);
  CHECK(out.clipped == 0);
  CHECK(out.ref.q == r.q);
  // A jump of 0.3 rad: rate-limited to vmax dt per tick, flagged.
  r.q(0) = -0.9;
  out = lim.limit(r, dt);
  CHECK((out.clipped & kKneeVelocityClipped) != 0);
  CHECK((out.clipped & kAnkleVelocityClipped) == 0);
  CHECK(out.ref.q(0) == Approx(-1.2 + vmax * dt));
  CHECK(out.ref.qd(0) == Approx(vmax));
  // Beyond the ROM: after the ramp it sits on the bound, flagged as a range clip.
  r.q(0) = 0.5;  // hyperextension
  for (int k = 0; k < 2000; ++k) out = lim.limit(r, dt);
  CHECK(out.ref.q(0) == Approx(box.upper(0)));
  CHECK((out.clipped & kKneeRangeClipped) != 0);
  // A fast but in-range velocity request: speed clipped, reported.
  lim.reset();
  Reference<double> fast = set_point(Vector2<double>(-1.2, 1.5));
  fast.qd(1) = 10;
  out = lim.limit(fast, dt);
  CHECK(out.ref.qd(1) == Approx(lim.limits().max_velocity(1)));
  CHECK((out.clipped & kAnkleVelocityClipped) != 0);
}

TEST_CASE("Mirroring follows a recorded master trajectory within its limits", "[reference]") {
  // A recorded healthy-leg trajectory (synthetic recording): knee 40..100 deg flexion and ankle
  // -20..15 deg at 0.3 Hz, 1 deg of sensor noise, a hyperextension to -10 deg flexion between
  // 4 and 6.5 s (outside the ROM) and a 30 deg step at 8.5 s (faster than the rate limit).
  const double dt = 0.001;
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, deg_to_rad(1.0));
  std::vector<Vector2<double>> master;
  for (int k = 0; k < 10000; ++k) {
    const double t = static_cast<double>(k) * dt;
    double knee = 70 + 30 * std::sin(2 * kPi * 0.3 * t);
    const double ankle = -2.5 + 17.5 * std::sin(2 * kPi * 0.3 * t + 1.0);
    if (t >= 4 && t < 6.5) knee = -10;
    if (t >= 8.5) knee += 30;
    master.push_back(from_clinical(ClinicalAngles<double>{deg_to_rad(knee), deg_to_rad(ankle)}) +
                     Vector2<double>(noise(rng), noise(rng)));
  }
  MirrorOptions<double> o;
  MirrorReference<double> mirror(o);
  const JointLimits<double> box = o.limits.range;
  // An independent first-order filter (forward Euler at a 10x finer step) of the master.
  Vector2<double> slow = master[0];
  Vector2<double> previous = master[0];
  int range_clips = 0;
  int rate_clips = 0;
  double worst_follow = 0;
  for (std::size_t k = 0; k < master.size(); ++k) {
    const LimitedReference<double> r = mirror.update(master[k], dt);
    for (int s = 0; s < 10; ++s) slow += (dt / 10) * 2 * kPi * o.cutoff * (master[k] - slow);
    CHECK(box.contains(r.ref.q, 1e-12));
    if (k > 0) {
      CHECK(std::abs(r.ref.q(0) - previous(0)) <= o.limits.max_velocity(0) * dt * (1 + 1e-12));
      CHECK(std::abs(r.ref.q(1) - previous(1)) <= o.limits.max_velocity(1) * dt * (1 + 1e-12));
    }
    previous = r.ref.q;
    range_clips += (r.clipped & kKneeRangeClipped) != 0 ? 1 : 0;
    rate_clips += (r.clipped & kKneeVelocityClipped) != 0 ? 1 : 0;
    const double t = static_cast<double>(k) * dt;
    const bool free = (t > 0.5 && t < 3.9) || (t > 7.6 && t < 8.4) || t > 9.3;
    if (free && r.clipped == 0)
      worst_follow = std::max(worst_follow, (r.ref.q - slow).cwiseAbs().maxCoeff());
  }
  // The excursion is clipped into the ROM and the step is rate-limited, both reported.
  CHECK(range_clips > 500);
  CHECK(rate_clips > 10);
  // Away from the clipped segments the reference is the filtered master (the two filters differ
  // by their discretization only, well under 0.5 deg).
  CHECK(worst_follow <= deg_to_rad(0.5));
}

TEST_CASE("A slave leg under computed torque follows the mirrored master", "[reference]") {
  const LegModeld m = make_leg_model<double>(Subject<double>{1.75, 70});
  MirrorReference<double> mirror;
  ControlSession<double, ComputedTorque<double>> session(
      ComputedTorque<double>(m), ReferenceLimits<double>{}, SafetyLimits<double>{});
  const Rk4Plant<double> plant{m, 4};
  auto master = [](double t) {
    return from_clinical(ClinicalAngles<double>{deg_to_rad(75 + 20 * std::sin(1.5 * t)),
                                                deg_to_rad(10 * std::sin(1.5 * t))});
  };
  State<double> x = make_state(master(0), Vector2<double>(Vector2<double>::Zero()));
  double worst = 0;
  for (int k = 0; k < 5000; ++k) {
    const double t = k * 0.001;
    const LimitedReference<double> r = mirror.update(master(t), 0.001);
    const TickResult<double> tick = session.tick(x, r.ref, 0.001);
    REQUIRE(tick.fault == Fault::none);
    if (t > 1) worst = std::max(worst, (tick.ref.q - angles(x)).cwiseAbs().maxCoeff());
    x = plant.advance(x, tick.torque, t, 0.001);
  }
  CHECK(worst <= deg_to_rad(0.5));
}

TEST_CASE("A 3-joint mirror filters, scales about the standing rest and limits", "[reference]") {
  MirrorOptions<double, 3> o;
  o.cutoff = 5;
  o.scale = Eigen::Vector3d(0.5, 1.0, 2.0);
  // The pivot is the standing rest: hip, knee and ankle neutral.
  CHECK(to_clinical(o.pivot).hip_flexion == Approx(0).margin(1e-15));
  CHECK(to_clinical(o.pivot).knee_flexion == 0.0);
  CHECK(to_clinical(o.pivot).ankle_dorsiflexion == Approx(0).margin(1e-15));
  MirrorReference<double, 3> mirror(o);
  const double dt = 0.001;
  // A master held at one pose: the filter settles there (exactly, an exponential approach),
  // and the output is that pose scaled about the pivot.
  const Eigen::Vector3d pose = from_clinical(ClinicalAngles3<double>{
      deg_to_rad(20.0), deg_to_rad(30.0), deg_to_rad(5.0)});
  LimitedReference<double, 3> r;
  for (int k = 0; k < 4000; ++k) r = mirror.update(pose, dt);
  const Eigen::Vector3d want = o.pivot + o.scale.cwiseProduct(pose - o.pivot);
  CHECK((r.ref.q - want).cwiseAbs().maxCoeff() < 1e-9);
  CHECK(r.ref.qd.cwiseAbs().maxCoeff() < 1e-6);
  CHECK(r.clipped == 0);
  // A master beyond the hip's range is clipped into it and reported.
  const Eigen::Vector3d far = from_clinical(ClinicalAngles3<double>{
      deg_to_rad(-80.0), deg_to_rad(30.0), deg_to_rad(5.0)});
  MirrorReference<double, 3> fresh(MirrorOptions<double, 3>{});
  for (int k = 0; k < 4000; ++k) r = fresh.update(far, dt);
  CHECK(r.ref.q(0) == o.limits.range.lower(0));
  CHECK((r.clipped & range_clip_bit<3>(0)) != 0);
  // A non-finite master passes through for the supervisor to fault on.
  const LimitedReference<double, 3> bad =
      fresh.update(Eigen::Vector3d(std::nan(""), 0, 0), dt);
  CHECK(std::isnan(bad.ref.q(0)));
}
