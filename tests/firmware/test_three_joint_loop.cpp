// The three-joint build of the loop core (N = 3: the hip-knee-ankle device; firmware/core with
// ThreeLinkKernel, PD + gravity of three joints, GaitTherapy) on the host: the SIL gait session
// (apps/session_setup.hpp) against a virtual leg integrated by the library's generic chain
// (composite-rigid-body M, recursive Newton-Euler bias: not the kernel the loop predicts with),
// in double with std::sin/std::cos and in float with the firmware's FastTrig.
#include <catch2/catch.hpp>

#include "apps/session_setup.hpp"
#include "exoleg/sim/rk4.hpp"
#include "support/test_support.hpp"

using namespace exoleg;
using namespace exoleg::fw;

namespace {

template <class Scalar, class Trig>
sil::Summary<Scalar, 3> gait_session(sil::Injection injection,
                                     std::vector<sil::Sample<Scalar, 3>>* trace = nullptr) {
  sil::Setup<Scalar, Trig, 3> setup;
  REQUIRE(sil::make_setup(setup));
  // The plant in double from the same subject, by the generic chain.
  ThreeLinkOptions<double> o;
  o.torque_limit = JointVector<double, 3>(200, 150, 100);
  const LegChain<double, 3> leg = try_make_leg_chain3(Subject<double>{1.75, 75.0}, o).value();
  auto plant = [&leg](const JointState<Scalar, 3>& x, const JointVector<Scalar, 3>& tau,
                      Scalar dt) {
    auto f = [&leg](double, const JointState<double, 3>& xs, const JointVector<double, 3>& us) {
      return state_derivative(leg, xs, us);
    };
    const JointState<double, 3> xd = x.template cast<double>();
    const JointVector<double, 3> ud = tau.template cast<double>();
    const JointState<double, 3> y = rk4_step(f, 0.0, xd, ud, static_cast<double>(dt));
    return JointState<Scalar, 3>(y.template cast<Scalar>());
  };
  return sil::run<Scalar, Trig, 3>(
      setup, injection, plant,
      [trace](const sil::Sample<Scalar, 3>& s) {
        if (trace != nullptr) trace->push_back(s);
      },
      [](sil::SessionLoop<Scalar, Trig, 3>& loop) { loop.ISR_tick(); });
}

}  // namespace

TEMPLATE_TEST_CASE("The three-joint loop follows normal gait on the generic chain's leg and "
                   "finds the patient's torque",
                   "[firmware][loop][chain]", double, float) {
  using S = TestType;
  using Trig = std::conditional_t<std::is_same_v<S, float>, FastTrig, StdTrig>;
  const sil::Summary<S, 3> sum = gait_session<S, Trig>(sil::Injection::none);
  INFO("RMS error " << sum.rms_error[0] << " " << sum.rms_error[1] << " " << sum.rms_error[2]
                    << " rad; effort error " << sum.rms_effort_error[0] << " "
                    << sum.rms_effort_error[1] << " " << sum.rms_effort_error[2] << " N m");
  REQUIRE(sum.fault == 0);
  REQUIRE(sum.ticks == sil::kTicks);
  REQUIRE(sum.exit_code == 0);  // every joint within 2 deg RMS, the effort within its limits
  for (int i = 0; i < 3; ++i) {
    REQUIRE(static_cast<double>(sum.rms_error[i]) <= sil::kMaxRmsGaitError);
    REQUIRE(static_cast<double>(sum.rms_effort_error[i]) <= sil::kMaxRmsGaitEffortError[i]);
    REQUIRE(sum.peak_torque[i] > S(0));
  }
  // Gait needs the hip most and the ankle least (docs/control.md, "Three links").
  REQUIRE(sum.peak_torque[0] > sum.peak_torque[1]);
  REQUIRE(sum.peak_torque[1] > sum.peak_torque[2]);
}

TEST_CASE("The three-joint float loop with FastTrig follows the double loop",
          "[firmware][loop][chain]") {
  std::vector<sil::Sample<double, 3>> d;
  std::vector<sil::Sample<float, 3>> f;
  gait_session<double, StdTrig>(sil::Injection::none, &d);
  gait_session<float, FastTrig>(sil::Injection::none, &f);
  REQUIRE(d.size() == f.size());
  double worst_q = 0, worst_tau = 0;
  for (std::size_t k = 0; k < d.size(); ++k) {
    for (int i = 0; i < 3; ++i) {
      worst_q = std::max(worst_q, std::abs(static_cast<double>(f[k].q(i)) - d[k].q(i)));
      worst_tau =
          std::max(worst_tau, std::abs(static_cast<double>(f[k].torque(i)) - d[k].torque(i)));
    }
  }
  INFO("largest differences: " << worst_q << " rad, " << worst_tau << " N m");
  // Float rounding of the loop over 10 s of a stable closed loop, measured 1.4e-6 rad and
  // 0.005 N m: small against the 2 deg tracking (0.035 rad) and the 95 N m peak torque.
  REQUIRE(worst_q < 1e-4);
  REQUIRE(worst_tau < 0.1);
}

TEST_CASE("The three-joint loop latches each injected sensor fault in its tick, the hip's "
          "range as the hip's",
          "[firmware][loop][chain]") {
  for (const sil::Injection injection :
       {sil::Injection::nan_angle, sil::Injection::out_of_range, sil::Injection::stuck}) {
    const sil::Summary<float, 3> sum = gait_session<float, FastTrig>(injection);
    INFO("injection " << static_cast<int>(injection) << ": fault " << int(sum.fault));
    REQUIRE(sum.fault == sil::expected_fault<3>(injection));
    REQUIRE(sum.fault_tick == sil::kInjectTick);
    REQUIRE(sum.zero_torque_after_fault);
    REQUIRE(sum.exit_code == static_cast<int>(sum.fault));
  }
  REQUIRE(sil::expected_fault<3>(sil::Injection::out_of_range) ==
          code(control::Fault::hip_out_of_range));
}
