// Compiles the whole control and safety layer in float as the firmware does (-fno-exceptions
// -fno-rtti -Wdouble-promotion -Werror, see scripts/ci/ctl.sh): any double literal, exception,
// RTTI use or implicit promotion in a templated control header fails this translation unit.
#include "exoleg/control/control.hpp"

namespace {

using namespace exoleg;
using namespace exoleg::control;

template <class S, class C>
S run_session(const C& controller, const LegModel<S>& m) noexcept {
  ControlSession<S, C> session(controller, ReferenceLimits<S>{}, SafetyLimits<S>{});
  const Vector2<S> rest = from_clinical(ClinicalAngles<S>{deg_to_rad(S(80)), S(0)});
  Sinusoid<S> sine{rest, Vector2<S>(S(0.2), S(0.1)), Vector2<S>(S(0.25), S(0.25)),
                   Vector2<S>::Zero()};
  MinimumJerk<S> mj{rest, rest, S(0), S(1)};
  MirrorReference<S> mirror;
  const Rk4Plant<S> plant{m, 2};
  S sum = S(0);
  const State<S> x = run_closed_loop(
      session, plant, make_state(rest, Vector2<S>(Vector2<S>::Zero())),
      [&](const S& t, const State<S>& xm) noexcept {
        return t < S(0.5) ? sine.sample(t) : mirror.update(angles(xm), S(0.001)).ref;
      },
      S(0.001), 10L,
      [&](const S&, const State<S>&, const TickResult<S>& r) noexcept {
        sum += r.torque.sum() + S(static_cast<int>(r.fault)) + S(r.clipped);
      }).x;
  session.reset();
  sum += mj.sample(S(0.5)).q.sum() + x.sum() + S(fault_name(Fault::knee_tracking)[0]);
  return sum;
}

template <class S>
S all(const LegModel<S>& m) noexcept {
  const Result<LqrDesign<S>> design = design_lqr(coefficients(m), Vector2<S>(-S(1.5), S(1.5)));
  const LqrDesign<S>& d = design.value();
  const Result<CareSolution<S, 4>> k =
      solve_care_kleinman<S, 4, 2>(d.A, d.B, LqrWeights<S>{}.Q, LqrWeights<S>{}.R, d.K);
  const S failed = (design.ok() ? S(0) : S(1)) + (k.ok() ? S(0) : S(1));
  return run_session(GravityCompensation<S>(m, true), m) + run_session(PdGravity<S>(m), m) +
         run_session(ComputedTorque<S>(m), m) + run_session(Lqr<S>(m, d.K), m) + k.value().P.sum() +
         failed + S(validate(RangeOfMotion<S>{}) ? 1 : 0) + to_clinical(angles(d.x0)).knee_flexion;
}

}  // namespace

float exoleg_ctl_firmware_float(const exoleg::LegModel<float>& m) noexcept { return all(m); }
