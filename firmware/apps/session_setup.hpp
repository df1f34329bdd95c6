// exoleg firmware: the software-in-the-loop therapy session, portable (no board code).
//
// The same session runs in the SIL image under QEMU (float, FastTrig, virtual leg integrated
// by the float DynamicsKernel) and on the host in double with the library's own dynamics and
// rk4_step (tests/firmware/host_reference.cpp); the two traces must agree within the
// tolerance derived in docs/firmware.md.
//
// Patient: 1.75 m, 75 kg with the paper's exoskeleton hardware, seated (thigh horizontal).
// Therapy: knee flexion-extension between 90 and 60 degrees of flexion at 0.25 Hz, ankle held
// neutral. The virtual patient pushes with a known torque, which the effort estimate must find.
#pragma once

#include <cstdint>
#include <limits>

#include "core/motor_loop.hpp"
#include "core/therapy.hpp"
#include "exoleg/control/controllers.hpp"
#include "exoleg/model/leg_model.hpp"

namespace exoleg::fw::sil {

inline constexpr std::uint32_t kTicks = 10000;       ///< 10 s at 1 kHz
inline constexpr std::uint32_t kTraceEvery = 10;     ///< trace every 10 ms
inline constexpr std::uint32_t kInjectTick = 3000;   ///< faults injected at t = 3 s (knee fastest)
inline constexpr std::uint32_t kSettleTicks = 1000;  ///< effort error measured after 1 s

/// Limits the nominal session must meet to exit 0.
inline constexpr double kMaxRmsKneeError = 0.05;    ///< [rad] (2.9 deg)
inline constexpr double kMaxRmsAnkleError = 0.02;   ///< [rad]
inline constexpr double kMaxRmsEffortError = 0.25;  ///< [N m], after kSettleTicks

/// Exit code of a run that did not meet its limits (faults exit with their FaultCode).
inline constexpr int kExitLimitsNotMet = 100;

enum class Injection : std::uint8_t { none = 0, nan_angle = 1, out_of_range = 2, stuck = 3 };

/// The fault an injection must produce (its code is the image's exit code).
constexpr FaultCode expected_fault(Injection i) noexcept {
  switch (i) {
    case Injection::nan_angle:
      return code(Fault::sensor_not_finite);  // 1
    case Injection::out_of_range:
      return code(Fault::knee_out_of_range);  // 3
    case Injection::stuck:
      return code(FirmwareFault::encoder_stuck);  // 32
    case Injection::none:
      break;
  }
  return 0;
}

/// The SIL board's hardware context: virtual encoders reading the virtual leg (with a fault
/// injected from kInjectTick on) and the torque command the current loop would receive.
template <class Scalar>
struct SilContext {
  Vector2<Scalar> leg_angles = Vector2<Scalar>::Zero();  ///< true angles of the virtual leg
  Vector2<Scalar> torque = Vector2<Scalar>::Zero();      ///< last command [N m]
  Injection injection = Injection::none;
  std::uint32_t reads = 0;
  Vector2<Scalar> frozen = Vector2<Scalar>::Zero();

  Vector2<Scalar> read_joint_angles() noexcept {
    Vector2<Scalar> q = leg_angles;
    if (reads >= kInjectTick) {
      switch (injection) {
        case Injection::nan_angle:
          q(0) = std::numeric_limits<Scalar>::quiet_NaN();
          break;
        case Injection::out_of_range:
          q(0) = Scalar(0.5);  // 29 deg of knee hyperextension
          break;
        case Injection::stuck:  // the knee encoder repeats its last good reading from now on
          q(0) = frozen(0);
          break;
        case Injection::none:
          break;
      }
    }
    if (reads < kInjectTick) frozen = q;
    ++reads;
    return q;
  }
  void command_torque(const Vector2<Scalar>& t) noexcept { torque = t; }
};

template <class Scalar, class Trig>
using SessionLoop = MotorLoop<SilContext<Scalar>, control::PdGravity<Scalar>,
                              KneeSineTherapy<Scalar, Trig>, Scalar, Trig>;

/// The patient's own torque [knee, ankle] [N m] at t [s]: slow pushes the effort estimate
/// must recover.
template <class Scalar, class Trig>
Vector2<Scalar> patient_torque(const Scalar& t) noexcept {
  Scalar s1;
  Scalar c1;
  Scalar s2;
  Scalar c2;
  Trig::sincos(Scalar(2 * kPi * 0.1) * t, s1, c1);
  Trig::sincos(Scalar(2 * kPi * 0.15) * t, s2, c2);
  return Vector2<Scalar>(Scalar(0.8) * s1, Scalar(0.2) * s2);
}

/// A model with every field zero: the default member value of Setup, which make_setup()
/// overwrites whole with the patient's model before the loop starts.
template <class Scalar>
LegModel<Scalar> zero_model() noexcept {
  LegModel<Scalar> m{};
  m.friction.setZero();
  m.torque_limit.setZero();
  return m;
}

/// Everything a session needs, built at start-up: the LegModel in double from the patient's
/// height and mass (non-throwing), then cast to the loop's scalar.
template <class Scalar, class Trig>
struct Setup {
  LegModel<Scalar> model = zero_model<Scalar>();
  LoopConfig<Scalar> config;
  control::PdGravity<Scalar> controller{zero_model<Scalar>()};
  KneeSineTherapy<Scalar, Trig> therapy;
  State<Scalar> x0;
};

/// Builds the session setup into `out`; false only if the built-in patient were invalid.
template <class Scalar, class Trig>
bool make_setup(Setup<Scalar, Trig>& out) noexcept {
  const Result<LegModel<double>> built = try_make_leg_model<double>(Subject<double>{1.75, 75.0});
  if (!built.ok()) return false;
  const LegModel<Scalar> model = built.value().template cast<Scalar>();
  LoopConfig<Scalar> config;
  config.dt = Scalar(1e-3);
  // The control layer's defaults: AAOS range of motion (seated) + 5 deg, speed limits,
  // tracking and saturation timers, zero safe torque; the motor limits of the model.
  config.safety.torque_limit = model.torque_limit;
  control::PdGains<Scalar> gains;
  gains.kp = Vector2<Scalar>(Scalar(200), Scalar(30));  // [N m/rad]
  gains.kd = Vector2<Scalar>(Scalar(15), Scalar(1));    // [N m s/rad]
  const control::PdGravity<Scalar> controller(model, gains);
  const KneeSineTherapy<Scalar, Trig> therapy{Scalar(-kPi / 2), Scalar(kPi / 6), Scalar(0.25),
                                              Scalar(kPi / 2)};
  State<Scalar> x0;
  x0 << Scalar(-kPi / 2), Scalar(0), Scalar(kPi / 2), Scalar(0);
  out = Setup<Scalar, Trig>{model, config, controller, therapy, x0};
  return true;
}

/// One trace sample (every kTraceEvery ticks).
template <class Scalar>
struct Sample {
  std::uint32_t tick;
  Vector2<Scalar> q;        ///< measured [rad]
  Vector2<Scalar> q_ref;    ///< reference [rad]
  Vector2<Scalar> torque;   ///< commanded [N m]
  Vector2<Scalar> effort;   ///< estimated patient torque [N m]
  Vector2<Scalar> patient;  ///< true patient torque [N m]
  FaultCode fault;
};

template <class Scalar>
struct Summary {
  Scalar rms_error[2] = {Scalar(0), Scalar(0)};         ///< tracking [rad]
  Scalar peak_torque[2] = {Scalar(0), Scalar(0)};       ///< |commanded| [N m]
  Scalar rms_effort_error[2] = {Scalar(0), Scalar(0)};  ///< estimate - true [N m]
  FaultCode fault = 0;
  std::uint32_t fault_tick = 0;
  bool zero_torque_after_fault = true;  ///< every command from the fault tick on was zero
  std::uint32_t ticks = 0;
  int exit_code = 0;
};

/// Runs the session. `leg_step(x, tau, dt)` advances the virtual leg one tick; `sink(sample)`
/// receives the trace; `timed_tick(loop)` calls loop.ISR_tick() (the firmware counts its
/// instructions there).
template <class Scalar, class Trig, class LegStep, class Sink, class TimedTick>
Summary<Scalar> run(const Setup<Scalar, Trig>& setup, Injection injection, LegStep&& leg_step,
                    Sink&& sink, TimedTick&& timed_tick) noexcept {
  SilContext<Scalar> ctx;
  ctx.injection = injection;
  SessionLoop<Scalar, Trig> loop(ctx, setup.model, setup.controller, setup.therapy, setup.config);
  State<Scalar> x = setup.x0;
  const Scalar dt = setup.config.dt;
  Summary<Scalar> sum;
  Scalar sq_err[2] = {Scalar(0), Scalar(0)};
  Scalar sq_eff[2] = {Scalar(0), Scalar(0)};
  std::uint32_t effort_samples = 0;
  for (std::uint32_t k = 0; k < kTicks; ++k) {
    const Scalar t = static_cast<Scalar>(k) * dt;
    ctx.leg_angles = Vector2<Scalar>(x(0), x(2));
    timed_tick(loop);
    const TickStatus<Scalar>& st = loop.status();
    const Vector2<Scalar> patient = patient_torque<Scalar, Trig>(t);
    if (st.mode == Mode::fault) {
      if (sum.fault == 0) {
        sum.fault = st.fault;
        sum.fault_tick = st.fault_tick;
      }
      if (!(ctx.torque(0) == Scalar(0) && ctx.torque(1) == Scalar(0))) {
        sum.zero_torque_after_fault = false;
      }
    } else {
      for (int i = 0; i < 2; ++i) {
        const Scalar e = st.reference.q(i) - st.q(i);
        sq_err[i] += e * e;
        const Scalar a = ctx.torque(i) < Scalar(0) ? -ctx.torque(i) : ctx.torque(i);
        if (a > sum.peak_torque[i]) sum.peak_torque[i] = a;
        if (k >= kSettleTicks) {
          const Scalar d = st.effort(i) - patient(i);
          sq_eff[i] += d * d;
        }
      }
      if (k >= kSettleTicks) ++effort_samples;
      ++sum.ticks;
    }
    if (k % kTraceEvery == 0) {
      sink(Sample<Scalar>{k, st.q, st.reference.q, ctx.torque, st.effort, patient, st.fault});
    }
    x = leg_step(x, Vector2<Scalar>(ctx.torque + patient), dt);
  }
  using std::sqrt;
  for (int i = 0; i < 2; ++i) {
    sum.rms_error[i] = sum.ticks > 0 ? sqrt(sq_err[i] / static_cast<Scalar>(sum.ticks)) : Scalar(0);
    sum.rms_effort_error[i] =
        effort_samples > 0 ? sqrt(sq_eff[i] / static_cast<Scalar>(effort_samples)) : Scalar(0);
  }
  if (injection == Injection::none) {
    const bool ok = sum.fault == 0 && sum.rms_error[0] <= Scalar(kMaxRmsKneeError) &&
                    sum.rms_error[1] <= Scalar(kMaxRmsAnkleError) &&
                    sum.peak_torque[0] <= setup.model.torque_limit(0) &&
                    sum.peak_torque[1] <= setup.model.torque_limit(1) &&
                    sum.rms_effort_error[0] <= Scalar(kMaxRmsEffortError) &&
                    sum.rms_effort_error[1] <= Scalar(kMaxRmsEffortError);
    sum.exit_code = ok ? 0 : kExitLimitsNotMet;
  } else {
    const bool ok = sum.fault == expected_fault(injection) && sum.fault_tick == kInjectTick &&
                    sum.zero_torque_after_fault;
    sum.exit_code = ok ? static_cast<int>(sum.fault) : kExitLimitsNotMet;
  }
  return sum;
}

}  // namespace exoleg::fw::sil
