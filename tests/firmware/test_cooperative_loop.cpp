// The firmware's loop core (firmware/core/motor_loop.hpp) runs the patient-cooperative
// controllers (control/cooperative.hpp) in float with its own velocity and effort estimators:
// on the host, against the nonlinear leg with a simulated patient (control/patient.hpp).
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <memory>

#include "apps/session_setup.hpp"
#include "exoleg/control/cooperative.hpp"
#include "exoleg/control/patient.hpp"
#include "mock_context.hpp"

using namespace exoleg;
using namespace exoleg::fw;

namespace {

/// The encoders read the simulated leg; the command is held for the plant step.
using LegContext = exoleg::test::MockContext<float>;

struct Outcome {
  double rms_error = 0;         ///< knee [rad]
  double rms_effort_error = 0;  ///< knee: effort estimate - patient torque [N m]
  double rms_patient = 0;       ///< knee patient torque [N m]
  FaultCode fault = 0;
};

template <class Controller>
Outcome run(const Controller& controller, const LegModel<float>& model, const LegModel<float>& leg,
            const control::PatientOptions<float>& po) {
  sil::Setup<float, FastTrig> setup;
  REQUIRE(sil::make_setup(setup));
  LoopConfig<float> config = setup.config;
  config.safety.check_tracking = false;
  LegContext ctx;
  using Loop = MotorLoop<LegContext, Controller, KneeSineTherapy<float, FastTrig>, float, FastTrig>;
  auto loop = std::make_unique<Loop>(ctx, model, controller, setup.therapy, config);
  auto patient = std::make_unique<control::SimulatedPatient<float>>(leg, po, config.dt);
  const Rk4Plant<double> plant{model.cast<double>(), 10};
  State<double> x = setup.x0.cast<double>();
  Outcome o;
  const long ticks = 8000;  // two 4 s cycles
  double se = 0, sf = 0, sp = 0;
  long n = 0;
  for (long k = 0; k < ticks; ++k) {
    ctx.next = angles(x).cast<float>();
    loop->ISR_tick();
    const control::Reference<float> ref =
        setup.therapy.at(static_cast<std::uint32_t>(k), config.dt);
    const Vector2<float> tp =
        patient->torque(static_cast<float>(k) * config.dt, ref, x.cast<float>());
    if (k > 1000) {  // after the effort filter settled
      const double e = static_cast<double>(ref.q(0)) - x(0);
      const double f = static_cast<double>(loop->status().effort(0) - tp(0));
      se += e * e;
      sf += f * f;
      sp += static_cast<double>(tp(0) * tp(0));
      ++n;
    }
    x = plant.advance(x, Vector2<double>((ctx.torque + tp).cast<double>()), 0.0, 1e-3);
  }
  o.rms_error = std::sqrt(se / static_cast<double>(n));
  o.rms_effort_error = std::sqrt(sf / static_cast<double>(n));
  o.rms_patient = std::sqrt(sp / static_cast<double>(n));
  o.fault = loop->status().fault;
  return o;
}

}  // namespace

TEST_CASE(
    "firmware loop: transparent, impedance and assist-as-needed run in float with the "
    "loop's estimators, the effort estimate follows the patient's torque",
    "[firmware][loop][cooperative]") {
  sil::Setup<float, FastTrig> setup;
  REQUIRE(sil::make_setup(setup));
  const Subject<double> subject{1.75, 75.0};  // the SIL patient (apps/session_setup.hpp)
  const LegModel<float> model = setup.model;
  const LegModel<float> leg =
      control::patient_leg_model(subject, ModelOptions<double>{}).value().cast<float>();
  control::PatientOptions<float> po;
  po.effort = 1.0F;
  const Outcome t = run(control::Transparent<float>(model, leg), model, leg, po);
  INFO("transparent: knee error " << t.rms_error << " rad, effort estimate error "
                                  << t.rms_effort_error << " N m of " << t.rms_patient);
  CHECK(t.fault == 0);
  CHECK(t.rms_error < deg_to_rad(1.0));
  // The estimator (one-step RK4 prediction of the whole leg) sees the patient's torque.
  CHECK(t.rms_effort_error < 0.15 * t.rms_patient);

  po.effort = 0.5F;
  const Outcome tw = run(control::Transparent<float>(model, leg), model, leg, po);
  const Outcome im = run(control::Impedance<float>(model, leg), model, leg, po);
  control::AssistOptions<float> ao;
  ao.period = 4.0F;  // the SIL therapy's 0.25 Hz
  const Outcome aan =
      run(control::AssistAsNeeded<float>(model, leg, control::ImpedanceGains<float>{}, ao), model,
          leg, po);
  INFO("effort 0.5: transparent " << tw.rms_error << ", impedance " << im.rms_error
                                  << ", assist-as-needed " << aan.rms_error << " rad");
  CHECK(im.fault == 0);
  CHECK(aan.fault == 0);
  CHECK(im.rms_error < 0.5 * tw.rms_error);
  CHECK(aan.rms_error < im.rms_error);
}
