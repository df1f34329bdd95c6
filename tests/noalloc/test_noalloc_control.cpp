// No heap allocation in anything the control loop calls (every controller, the limiter, the
// references, mirroring, the supervisor, the session tick, the closed-loop driver, the RK4 plant) nor in the LQR
// design: Eigen's own check (EIGEN_RUNTIME_NO_MALLOC) and a replaced global operator new.
#define EIGEN_RUNTIME_NO_MALLOC
#include <atomic>
#include <catch2/catch.hpp>
#include <cstdlib>
#include <limits>
#include <memory>
#include <new>

#include "exoleg/control/control.hpp"
#include "exoleg/control/patient.hpp"

#include "support/counting_allocator.hpp"

using namespace exoleg;
using namespace exoleg::control;

TEMPLATE_TEST_CASE("Controllers, references, supervisor and session do not allocate", "[noalloc]",
                   float, double) {
  using S = TestType;
  const LegModel<S> m = make_leg_model<double>(Subject<double>{1.9, 90}).template cast<S>();
  const Vector2<S> rest = from_clinical(ClinicalAngles<S>{deg_to_rad(S(80)), S(0)});
  S sink = S(0);

  const long before = g_allocations.load();
  Eigen::internal::set_is_malloc_allowed(false);
  {
    // Includes the CARE (matrix sign function); from the coefficients, as the firmware would.
    const Result<LqrDesign<S>> design = design_lqr(coefficients(m), rest);
    const LqrDesign<S>& d = design.value();
    if (!design.ok()) sink = std::numeric_limits<S>::quiet_NaN();  // fails the check below
    GravityCompensation<S> g(m, true);
    PdGains<S> gains;
    gains.ki = Vector2<S>(S(10), S(1));
    PdGravity<S> pd(m, gains);
    ComputedTorque<S> ct(m);
    Lqr<S> lqr(m, d.K);
    Sinusoid<S> sine{rest, Vector2<S>(S(0.2), S(0.1)), Vector2<S>(S(0.3), S(0.3)),
                     Vector2<S>::Zero()};
    MinimumJerk<S> mj{rest, Vector2<S>(rest + Vector2<S>(S(0.3), S(0.1))), S(0), S(1)};
    MirrorReference<S> mirror;
    ControlSession<S, PdGravity<S>> session(pd, ReferenceLimits<S>{}, SafetyLimits<S>{});
    const Rk4Plant<S> plant{m, 4};
    State<S> x = make_state(rest, Vector2<S>(Vector2<S>::Zero()));
    for (int k = 0; k < 200; ++k) {
      const S t = S(k) * S(0.001);
      const Reference<S> r = sine.sample(t);
      sink += g.update(x, r, S(0.001)).torque.sum() + pd.update(x, r, S(0.001)).torque.sum() +
              ct.update(x, mj.sample(t), S(0.001)).torque.sum() +
              lqr.update(x, r, S(0.001)).torque.sum();
      sink += mirror.update(angles(x), S(0.001)).ref.q.sum();
      const TickResult<S> tick = session.tick(x, r, S(0.001));
      x = plant.advance(x, tick.torque, t, S(0.001));
    }
    // The closed-loop driver without a patient (control/closed_loop.hpp).
    const ClosedLoopRun<S> run = run_closed_loop(
        session, plant, x, [&](const S& t, const State<S>&) noexcept { return sine.sample(t); },
        S(0.001), 200L,
        [&](const S&, const State<S>&, const TickResult<S>& r) noexcept { sink += r.torque.sum(); });
    sink += x.sum() + run.x.sum() + d.P.sum();
  }
  Eigen::internal::set_is_malloc_allowed(true);
  const long after = g_allocations.load();
  CHECK(after == before);
  CHECK(std::isfinite(static_cast<double>(sink)));
}

TEMPLATE_TEST_CASE("The 3-link LQR design and tick do not allocate", "[noalloc][three_link]",
                   float, double) {
  using S = TestType;
  const LegChain<S, 3> m =
      try_make_leg_chain3(Subject<double>{1.75, 70}).value().template cast<S>();
  const JointVector<S, 3> q0(-S(kPi / 2) + S(0.3), -S(0.4), S(0.1));
  S sink = S(0);
  const long before = g_allocations.load();
  Eigen::internal::set_is_malloc_allowed(false);
  {
    // The AutoDiff Jacobians (fixed-size derivative vectors) and the 6 x 6 CARE.
    const Result<LqrDesign<S, 3>> design = design_lqr(m, q0);
    if (!design.ok()) sink = std::numeric_limits<S>::quiet_NaN();  // fails the check below
    Lqr<S, 3> lqr(m, design.value().K);
    JointState<S, 3> x = make_state(q0, JointVector<S, 3>::Zero());
    x(0) += S(0.05);
    for (int k = 0; k < 100; ++k) {
      sink += lqr.update(x, set_point(q0), S(0.001)).torque.sum();
      x(1) += S(0.001);
    }
    sink += design.value().P.sum();
  }
  Eigen::internal::set_is_malloc_allowed(true);
  const long after = g_allocations.load();
  CHECK(after == before);
  CHECK(std::isfinite(static_cast<double>(sink)));
}

TEMPLATE_TEST_CASE("The 3-link cooperative controllers and patient do not allocate",
                   "[noalloc][three_link]", float, double) {
  using S = TestType;
  const Subject<double> s{1.75, 70};
  const LegChain<S, 3> m = try_make_leg_chain3(s).value().template cast<S>();
  const LegChain<S, 3> p =
      patient_leg_model(s, ThreeLinkOptions<double>{}).value().template cast<S>();
  const GaitReference<S> gait{S(1.1)};
  // The patient holds its delay line inside (kPatientDelayCapacity references): on the heap,
  // once, before the loop, as the session builds it.
  auto patient = std::make_unique<SimulatedPatient<S, 3>>(p, PatientOptions<S, 3>{}, S(0.001));
  S sink = S(0);
  const long before = g_allocations.load();
  Eigen::internal::set_is_malloc_allowed(false);
  {
    Transparent<S, 3> t(m, p);
    Impedance<S, 3> imp(m, p);
    AssistAsNeeded<S, 3> aan(m, p, ImpedanceGains<S, 3>{}, AssistOptions<S, 3>{S(1.1)});
    const Rk4Plant<S, 3> plant{m, 4};
    JointState<S, 3> x = gait.sample(S(0)).state();
    for (int k = 0; k < 300; ++k) {
      const S time = S(k) * S(0.001);
      const Reference<S, 3> r = gait.sample(time);
      const JointVector<S, 3> tp = patient->torque(time, r, x);
      const Command<S, 3> c = aan.update(x, r, S(0.001));
      sink += t.update(x, r, S(0.001)).torque.sum() + imp.update(x, r, S(0.001)).torque.sum();
      x = plant.advance(x, JointVector<S, 3>(c.torque + tp), time, S(0.001));
    }
    sink += x.sum();
  }
  Eigen::internal::set_is_malloc_allowed(true);
  const long after = g_allocations.load();
  CHECK(after == before);
  CHECK(std::isfinite(static_cast<double>(sink)));
}

TEST_CASE("The allocation counter sees the array, nothrow and over-aligned forms of new",
          "[noalloc]") {
  // The plain form: test_noalloc_dynamics.cpp. Eigen's fixed-size types with 32-byte
  // alignment (AVX) would come through the over-aligned one.
  struct alignas(64) Wide {
    double d[8];
  };
  const long before = g_allocations.load();
  auto* a = new int[4];
  auto* b = new (std::nothrow) int(3);
  auto* c = new Wide;
  const long after = g_allocations.load();
  delete[] a;
  delete b;
  delete c;
  CHECK(after == before + 3);
}
