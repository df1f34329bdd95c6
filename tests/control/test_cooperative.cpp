// Patient-cooperative control (control/patient.hpp, control/cooperative.hpp): the simulated
// patient, transparent mode, impedance (passivity) and assist-as-needed, and the targets of
// docs/control.md ("Patient-cooperative control") on the nonlinear leg (RK4 plant).
#include <catch2/catch.hpp>
#include <cmath>
#include <random>
#include <vector>

#include "exoleg/control/control.hpp"
#include "exoleg/control/cooperative.hpp"
#include "exoleg/control/patient.hpp"

using namespace exoleg;
using namespace exoleg::control;

namespace {

template <class S>
struct Legs {
  LegModel<S> with_exo;  ///< the real leg: segments, hardware, friction
  LegModel<S> patient;   ///< the same subject's leg alone
};

template <class S>
Legs<S> legs(double height = 1.75, double mass = 70) {
  const Subject<double> s{height, mass};
  const LegModeld full = make_leg_model(s);
  const Result<LegModeld> p = patient_leg_model(s, ModelOptions<double>{});
  REQUIRE(p.ok());
  return Legs<S>{full.cast<S>(), p.value().cast<S>()};
}

/// Seated model angles of knee flexion / ankle dorsiflexion [deg] (clinical.hpp).
template <class S>
Vector2<S> seated(double knee_deg, double ankle_deg) {
  return from_clinical(ClinicalAngles<S>{deg_to_rad(S(knee_deg)), deg_to_rad(S(ankle_deg))});
}

/// A session with a patient on the RK4 plant of the real leg at 1 kHz; measures over the
/// whole run and per repetition of `period` [s] (0: none).
template <class S, class Controller, class RefFn>
CooperativeMeasures<S> run(const Controller& c, const Legs<S>& l, const PatientOptions<S>& po,
                           RefFn ref, double t_end, double period = 0,
                           std::vector<CooperativeMeasures<S>>* reps = nullptr,
                           long* saturated = nullptr, Fault* fault = nullptr) {
  const S dt = S(1e-3);
  SafetyLimits<S> safety;
  safety.check_tracking = false;  // the targets measure the error; no fault on it
  ControlSession<S, Controller> session(c, ReferenceLimits<S>{}, safety);
  SimulatedPatient<S> patient(l.patient, po, dt);
  // 0.5 ms RK4 steps: the measures agree with 10 sub-steps to four digits (and run in CI time)
  const Rk4Plant<S> plant{l.with_exo, 2};
  const long ticks = std::lround(t_end / 1e-3);
  const long per = period > 0 ? std::lround(period / 1e-3) : 0;
  CooperativeMeasures<S> m;
  long k = 0;
  long sat = 0;
  auto observe = [&](S, const State<S>& x, const TickResult<S>& r, const Vector2<S>& tp) {
    Vector2<S> support = Vector2<S>::Zero();
    if constexpr (std::is_same_v<Controller, AssistAsNeeded<S>>) {
      support = session.controller().support();
    }
    m.add(x, r.ref.q, r.torque, tp, support);
    if (reps != nullptr && per > 0) {
      if (k % per == 0) reps->emplace_back();
      reps->back().add(x, r.ref.q, r.torque, tp, support);
    }
    sat += r.command.is_saturated() ? 1 : 0;
    ++k;
  };
  const State<S> x0 = ref(S(0), State<S>::Zero()).state();
  const ClosedLoopRun<S> out =
      run_closed_loop(session, plant, x0, ref, dt, ticks, observe, patient);
  REQUIRE(out.finite);
  if (saturated != nullptr) *saturated = sat;
  if (fault != nullptr) *fault = session.fault();
  return m;
}

/// The seated knee rise of the effort tests: the legs, the minimum-jerk motion from 90 to 60 deg
/// of knee flexion (0.5 s to 3 s) as the reference, and a patient of the given effort.
template <class S>
struct KneeRise {
  Legs<S> l = legs<S>();
  MinimumJerk<S> mj{seated<S>(90, 0), seated<S>(60, 0), S(0.5), S(3)};
  PatientOptions<S> po;
  explicit KneeRise(S effort) { po.effort = effort; }
  /// run() of controller c on the rise for 5 s (the ticks it saturated into *saturated).
  template <class Controller>
  CooperativeMeasures<S> measure(const Controller& c, long* saturated = nullptr) const {
    auto ref = [this](const S& t, const State<S>&) { return mj.sample(t); };
    return run<S>(c, l, po, ref, 5.0, 0, nullptr, saturated);
  }
};

template <class S>
double deg(const Vector2<S>& v, int i) {
  return static_cast<double>(rad_to_deg(v(i)));
}

}  // namespace

TEMPLATE_TEST_CASE(
    "exo_coefficients: the leg's inverse dynamics is the patient's plus the "
    "exoskeleton's",
    "[cooperative]", float, double) {
  using S = TestType;
  const Legs<S> l = legs<S>(1.9, 90);
  const DynamicsCoefficients<S> full = coefficients(l.with_exo);
  const DynamicsCoefficients<S> pat = coefficients(l.patient);
  const DynamicsCoefficients<S> exo = exo_coefficients(l.with_exo, l.patient);
  // The hardware adds mass (positive gravity and inertia terms), the friction is all exo's.
  CHECK(exo.g1 > S(0));
  CHECK(exo.g2 > S(0));
  CHECK(exo.k1 > S(0));
  CHECK(exo.b1 == full.b1);
  CHECK(pat.b1 == S(0));
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-2, 2);
  for (int n = 0; n < 50; ++n) {
    const Vector2<S> q(S(u(rng)), S(u(rng))), qd(S(u(rng)), S(u(rng))), qdd(S(u(rng)), S(u(rng)));
    const Vector2<S> a = inverse_dynamics(full, q, qd, qdd);
    const Vector2<S> b = inverse_dynamics(pat, q, qd, qdd) + inverse_dynamics(exo, q, qd, qdd);
    const S tol = std::is_same_v<S, float> ? S(1e-4) : S(1e-11);
    CHECK((a - b).norm() <= tol * (S(1) + a.norm()));
  }
}

TEMPLATE_TEST_CASE(
    "passive moments (Riener & Edrich 1999): restoring, and bi-articular "
    "coupling with the physiological signs",
    "[cooperative]", float, double) {
  using S = TestType;
  const Posture<S> seat{};
  const S hip = deg_to_rad(S(90));
  const S h = S(1e-3);
  for (double knee = 0; knee <= 130; knee += 10) {
    for (double ankle = -40; ankle <= 20; ankle += 10) {
      const Vector2<S> q = seated<S>(knee, ankle);
      const Vector2<S> t = passive_moments(q, seat, hip);
      // Restoring: each model torque falls as its own angle rises (a positive stiffness).
      const Vector2<S> t1 = passive_moments(Vector2<S>(q + Vector2<S>(h, 0)), seat, hip);
      const Vector2<S> t2 = passive_moments(Vector2<S>(q + Vector2<S>(0, h)), seat, hip);
      CHECK(t1(0) < t(0));
      CHECK(t2(1) < t(1));
    }
  }
  // Dorsiflexion stretches gastrocnemius, a knee flexor: more flexing knee moment. A flexing
  // moment is a negative tau1 (flexion = thigh_angle - theta1).
  const Vector2<S> neutral = passive_moments(seated<S>(30, 0), seat, hip);
  const Vector2<S> dorsi = passive_moments(seated<S>(30, 15), seat, hip);
  CHECK(dorsi(0) < neutral(0));
  // Knee flexion slackens gastrocnemius: less plantarflexing ankle moment. Plantarflexing is
  // a negative tau2 (dorsiflexion = theta2 - pi/2), so tau2 rises.
  const Vector2<S> straight = passive_moments(seated<S>(0, 0), seat, hip);
  const Vector2<S> bent = passive_moments(seated<S>(90, 0), seat, hip);
  CHECK(bent(1) > straight(1));
  // The passive knee has a rest angle inside the range of motion (the moment changes sign).
  CHECK(passive_moments(seated<S>(0, 0), seat, hip)(0) *
            passive_moments(seated<S>(130, 0), seat, hip)(0) <
        S(0));
}

TEST_CASE("spasticity: zero below the threshold speed, opposing and linear above it",
          "[cooperative]") {
  const double k = 2, th = 0.5;
  CHECK(spastic_torque(Eigen::Vector2d(0.4, -0.4), k, th).isZero());
  const Eigen::Vector2d t = spastic_torque(Eigen::Vector2d(1.5, -2.5), k, th);
  CHECK(t(0) == Approx(-2.0));
  CHECK(t(1) == Approx(4.0));
}

TEST_CASE("patient: the delay line delays the intended torque by S / dt ticks", "[cooperative]") {
  const Legs<double> l = legs<double>();
  PatientOptions<double> now;
  now.stiffness.setZero();  // the intrinsic terms use the current state: off here
  now.damping.setZero();
  PatientOptions<double> late = now;
  late.delay = 0.05;
  const double dt = 1e-3;
  SimulatedPatient<double> a(l.patient, now, dt);
  SimulatedPatient<double> b(l.patient, late, dt);
  REQUIRE(b.delay_ticks() == 50);
  Sinusoid<double> s{seated<double>(75, 0), Eigen::Vector2d(-0.3, 0.2), Eigen::Vector2d(0.5, 0.5),
                     Eigen::Vector2d::Zero()};
  std::vector<Eigen::Vector2d> undelayed;
  for (int k = 0; k < 300; ++k) {
    const double t = k * dt;
    const State<double> x = s.sample(t).state();
    undelayed.push_back(a.torque(t, s.sample(t), x));
    const Eigen::Vector2d d = b.torque(t, s.sample(t), x);
    const Eigen::Vector2d expect = undelayed[static_cast<std::size_t>(k < 50 ? 0 : k - 50)];
    CHECK((d - expect).norm() <= 1e-12 * (1 + expect.norm()));
  }
  CHECK_FALSE(patient_delay_fits(3.0, 1e-3));
  CHECK(patient_delay_fits(1.0, 1e-3));
}

TEMPLATE_TEST_CASE(
    "transparent + effort=1: the leg follows the minimum-jerk knee motion within "
    "0.5 deg RMS at 1 kHz, gravity compensation alone is worse",
    "[cooperative]", float, double) {
  using S = TestType;
  const KneeRise<S> rise(S(1));
  const Legs<S>& l = rise.l;
  const CooperativeMeasures<S> tr = rise.measure(Transparent<S>(l.with_exo, l.patient));
  TransparentOptions<S> g;
  g.compensation = Compensation::gravity_only;
  const CooperativeMeasures<S> gr = rise.measure(Transparent<S>(l.with_exo, l.patient, g));
  INFO("transparent knee " << deg(tr.rms_error(), 0) << " deg, gravity-only knee "
                           << deg(gr.rms_error(), 0) << " deg");
  CHECK(deg(tr.rms_error(), 0) < 0.5);
  CHECK(deg(tr.rms_error(), 1) < 0.5);
  CHECK(deg(gr.rms_error(), 0) > 2 * deg(tr.rms_error(), 0));
  // The knee only rises (gravity torques do positive work all along), so the patient's share
  // of the positive work is their share of the potential energy gained, up to the friction
  // the exoskeleton overcomes (0.3 N m s/rad at < 0.4 rad/s: about 1 % of the work).
  const Vector2<S> a = rise.mj.from;
  const Vector2<S> b = rise.mj.to;
  const S dv_patient =
      potential_energy(coefficients(l.patient), b) - potential_energy(coefficients(l.patient), a);
  const S dv_all = potential_energy(l.with_exo, b) - potential_energy(l.with_exo, a);
  CHECK(tr.patient_work_share() == Approx(dv_patient / dv_all).epsilon(0.03));
}

TEMPLATE_TEST_CASE(
    "effort=0.5: impedance tracks better than transparent, within the torque "
    "limits",
    "[cooperative]", float, double) {
  using S = TestType;
  const KneeRise<S> rise(S(0.5));
  long sat_t = 0;
  long sat_i = 0;
  const Legs<S>& l = rise.l;
  const CooperativeMeasures<S> tr = rise.measure(Transparent<S>(l.with_exo, l.patient), &sat_t);
  const CooperativeMeasures<S> im = rise.measure(Impedance<S>(l.with_exo, l.patient), &sat_i);
  INFO("transparent knee " << deg(tr.rms_error(), 0) << " deg, impedance knee "
                           << deg(im.rms_error(), 0) << " deg");
  CHECK(deg(im.rms_error(), 0) < 0.5 * deg(tr.rms_error(), 0));
  CHECK(sat_i == 0);
  CHECK(im.rms_exo()(0) < l.with_exo.torque_limit(0));
  // The weaker the patient, the smaller their share of the work.
  CHECK(im.patient_work_share() < S(0.8));
}

TEMPLATE_TEST_CASE(
    "impedance: the sampled spring-damper never delivers more energy than its "
    "spring stored (passivity, D > K dt / 2)",
    "[cooperative]", float, double) {
  using S = TestType;
  const Legs<S> l = legs<S>();
  const S dt = S(1e-3);
  // The leg is moved along a prescribed random smooth path around a fixed set point.
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> amp(0.05, 0.5), freq(0.2, 3.0), ph(0, 6.28);
  for (int trial = 0; trial < 10; ++trial) {
    double a[2][3], f[2][3], p[2][3];
    for (int j = 0; j < 2; ++j) {
      for (int m = 0; m < 3; ++m) {
        a[j][m] = amp(rng);
        f[j][m] = freq(rng);
        p[j][m] = ph(rng);
      }
    }
    const Vector2<S> q0 = seated<S>(70, 0);
    auto path = [&](double t) {
      State<S> x;
      for (int j = 0; j < 2; ++j) {
        double q = static_cast<double>(q0(j));
        double w = 0;
        for (int m = 0; m < 3; ++m) {
          const double om = 2 * kPi * f[j][m];
          q += a[j][m] * (std::sin(om * t + p[j][m]) - std::sin(p[j][m]));
          w += a[j][m] * om * std::cos(om * t + p[j][m]);
        }
        x(2 * j) = S(q);
        x(2 * j + 1) = S(w);
      }
      return x;
    };
    const Reference<S> target = set_point(seated<S>(75, 5));
    for (int damped = 0; damped < 2; ++damped) {
      ImpedanceGains<S> g;
      if (damped == 0) g.damping.setZero();  // D = 0 < K dt / 2: not passive
      REQUIRE(impedance_passive(g, dt) == (damped == 1));
      Impedance<S> imp(l.with_exo, l.patient, g);
      double delivered = 0;
      double worst = -1e9;  // max over time of delivered - (V(0) - V(t))
      auto spring_energy = [&](const State<S>& x) {
        const Vector2<S> e = target.q - angles(x);
        return 0.5 * static_cast<double>(e.dot(g.stiffness.cwiseProduct(e)));
      };
      const double v0 = spring_energy(path(0));
      State<S> x = path(0);
      for (int k = 0; k < 5000; ++k) {
        imp.update(x, target, dt);
        const Vector2<S> tau = imp.spring_torque();
        const State<S> next = path((k + 1) * 1e-3);
        // The held torque's work over the period: tau . (q_{k+1} - q_k).
        delivered += static_cast<double>(tau.dot(Vector2<S>(angles(next) - angles(x))));
        worst = std::max(worst, delivered - (v0 - spring_energy(next)));
        x = next;
      }
      const double tol = std::is_same_v<S, float> ? 2e-3 : 1e-9;
      if (damped == 1) {
        CHECK(worst <= tol);
      } else {
        CHECK(worst > tol);  // without damping the sampled spring injects energy
      }
    }
  }
}

TEMPLATE_TEST_CASE(
    "assist-as-needed: support fades over 20 repetitions at effort 0.8 with the "
    "error bounded, and returns within 5 repetitions when effort drops to 0.3",
    "[cooperative][slow]", float, double) {
  using S = TestType;
  const Legs<S> l = legs<S>();
  const double period = 2;
  Sinusoid<S> sine{seated<S>(75, 0), Vector2<S>(-deg_to_rad(S(15)), deg_to_rad(S(10))),
                   Vector2<S>::Constant(S(1 / period)), Vector2<S>::Constant(S(kPi / 2))};
  auto ref = [&](const S& t, const State<S>&) { return sine.sample(t); };
  PatientOptions<S> po;
  po.effort = S(0.8);
  po.effort_after = S(0.3);
  po.effort_switch_time = S(20 * period);
  AssistOptions<S> ao;
  ao.period = S(period);
  std::vector<CooperativeMeasures<S>> reps;
  long sat = 0;
  Fault fault = Fault::none;
  run<S>(AssistAsNeeded<S>(l.with_exo, l.patient, ImpedanceGains<S>{}, ao), l, po, ref, 30 * period,
         period, &reps, &sat, &fault);
  REQUIRE(reps.size() == 30);
  for (std::size_t i = 0; i < reps.size(); ++i) {
    INFO("rep " << i + 1 << ": support " << reps[i].rms_support()(0) << " N m, exo "
                << reps[i].rms_exo()(0) << " N m, error " << deg(reps[i].rms_error(), 0) << " deg");
    CHECK(true);
  }
  const auto& first = reps[0];
  const auto& last = reps[19];
  CHECK(last.rms_exo()(0) < first.rms_exo()(0));
  CHECK(static_cast<double>(last.rms_support()(0)) <
        0.5 * static_cast<double>(first.rms_support()(0)));
  for (std::size_t i = 0; i < 20; ++i) CHECK(deg(reps[i].rms_error(), 0) < 3.0);
  // Effort drops to 0.3 at the start of repetition 21: support rises within 5 repetitions.
  bool rose = false;
  for (std::size_t i = 20; i < 25; ++i) {
    rose = rose || static_cast<double>(reps[i].rms_support()(0)) >
                       1.5 * static_cast<double>(last.rms_support()(0));
  }
  CHECK(rose);
  CHECK(fault == Fault::none);
}
