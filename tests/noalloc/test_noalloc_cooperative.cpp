// No heap allocation in the patient-cooperative loop: the simulated patient (its delay line
// lives in the object), transparent, impedance and assist-as-needed controllers, the measures
// and control::run_closed_loop with the patient (Eigen's check and the replaced global operator new).
#define EIGEN_RUNTIME_NO_MALLOC
#include <catch2/catch.hpp>
#include <cmath>
#include <memory>

#include "exoleg/control/control.hpp"
#include "exoleg/control/cooperative.hpp"
#include "exoleg/control/patient.hpp"

#include "support/counting_allocator.hpp"

using namespace exoleg;
using namespace exoleg::control;

TEMPLATE_TEST_CASE("The cooperative controllers, the patient and their loop do not allocate",
                   "[noalloc]", float, double) {
  using S = TestType;
  const Subject<double> subject{1.75, 70};
  const LegModel<S> m = make_leg_model<double>(subject).template cast<S>();
  const LegModel<S> leg =
      patient_leg_model(subject, ModelOptions<double>{}).value().template cast<S>();
  const Vector2<S> rest = from_clinical(ClinicalAngles<S>{deg_to_rad(S(75)), S(0)});
  Sinusoid<S> sine{rest, Vector2<S>(S(0.2), S(0.1)), Vector2<S>(S(0.5), S(0.5)),
                   Vector2<S>::Zero()};
  PatientOptions<S> po;
  po.effort = S(0.8);
  po.delay = S(0.02);
  po.spasticity = S(1);
  po.passive = true;
  po.effort_after = S(0.3);
  po.effort_switch_time = S(0.1);
  AssistOptions<S> ao;
  ao.period = S(0.05);
  ao.bins = 10;
  // Constructed before the check (the patient's delay line is large: heap-held here).
  auto patient = std::make_unique<SimulatedPatient<S>>(leg, po, S(0.001));
  auto session = std::make_unique<ControlSession<S, AssistAsNeeded<S>>>(
      AssistAsNeeded<S>(m, leg, ImpedanceGains<S>{}, ao), ReferenceLimits<S>{}, SafetyLimits<S>{});
  S sink = S(0);
  const long before = g_allocations.load();
  Eigen::internal::set_is_malloc_allowed(false);
  {
    Transparent<S> tr(m, leg);
    Impedance<S> imp(m, leg);
    CooperativeMeasures<S> measures;
    const Rk4Plant<S> plant{m, 4};
    const ClosedLoopRun<S> run = run_closed_loop(
        *session, plant, sine.sample(S(0)).state(),
        [&](const S& t, const State<S>&) noexcept { return sine.sample(t); }, S(0.001), 200L,
        [&](const S&, const State<S>& x, const TickResult<S>& r, const Vector2<S>& tp) noexcept {
          measures.add(x, r.ref.q, r.torque, tp, session->controller().support());
          sink += tr.update(x, r.ref, S(0.001)).torque.sum() +
                  imp.update(x, r.ref, S(0.001)).torque.sum();
        },
        *patient);
    sink += run.x.sum() + measures.rms_error().sum() + measures.patient_work_share();
  }
  Eigen::internal::set_is_malloc_allowed(true);
  const long after = g_allocations.load();
  CHECK(after == before);
  CHECK(std::isfinite(static_cast<double>(sink)));
}
