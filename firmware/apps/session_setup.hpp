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
//
// The hip-knee-ankle device (N = 3, the three-joint build): the same patient's 3-link leg
// (Table 1's thigh, shank and foot with the default exoskeleton masses), the pelvis held;
// therapy: normal gait (GaitTherapy) at a stride of 1.1 s from heel strike, PD + gravity with
// the gait gains of docs/control.md ("Three links") and motors of 200, 150, 100 N m; the
// patient pushes weakly at each joint (the Lokomat case is a passive leg), and the effort
// estimate must find it.
#pragma once

#include <cstdint>
#include <limits>
#include <type_traits>

#include "core/motor_loop.hpp"
#include "core/therapy.hpp"
#include "exoleg/control/controllers.hpp"
#include "exoleg/model/chain.hpp"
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
/// The gait session's (N = 3): 2 deg RMS per joint, the desktop's gait target
/// (docs/control.md, "Three links"), and the effort estimate's error per joint [N m].
inline constexpr double kMaxRmsGaitError = 0.0349;  ///< [rad] (2 deg)
inline constexpr double kMaxRmsGaitEffortError[3] = {3.0, 1.5, 0.5};  ///< hip, knee, ankle

/// The session's per-joint limits of a leg of N joints [rad], [N m].
template <int N>
constexpr double max_rms_error(int joint) noexcept {
  if constexpr (N == 2) {
    return joint == 0 ? kMaxRmsKneeError : kMaxRmsAnkleError;
  } else {
    return kMaxRmsGaitError;
  }
}
template <int N>
constexpr double max_rms_effort_error(int joint) noexcept {
  if constexpr (N == 2) {
    return kMaxRmsEffortError;
  } else {
    return kMaxRmsGaitEffortError[joint];
  }
}

/// Exit code of a run that did not meet its limits (faults exit with their FaultCode).
inline constexpr int kExitLimitsNotMet = 100;

enum class Injection : std::uint8_t { none = 0, nan_angle = 1, out_of_range = 2, stuck = 3 };

/// The fault an injection must produce (its code is the image's exit code); the injections
/// act on the first joint (the knee of 2, the hip of 3).
template <int N = 2>
constexpr FaultCode expected_fault(Injection i) noexcept {
  switch (i) {
    case Injection::nan_angle:
      return code(Fault::sensor_not_finite);  // 1
    case Injection::out_of_range:
      return code(control::joint_fault<N>(0, control::JointCheck::range));  // 3 (knee)
    case Injection::stuck:
      return code(FirmwareFault::encoder_stuck);  // 32
    case Injection::none:
      break;
  }
  return 0;
}

/// The SIL board's hardware context: virtual encoders reading the virtual leg (with a fault
/// injected from kInjectTick on) and the torque command the current loop would receive.
template <class Scalar, int N = 2>
struct SilContext {
  using VectorN = JointVector<Scalar, N>;
  VectorN leg_angles = VectorN::Zero();  ///< true angles of the virtual leg
  VectorN torque = VectorN::Zero();      ///< last command [N m]
  Injection injection = Injection::none;
  std::uint32_t reads = 0;
  VectorN frozen = VectorN::Zero();

  VectorN read_joint_angles() noexcept {
    VectorN q = leg_angles;
    if (reads >= kInjectTick) {
      switch (injection) {
        case Injection::nan_angle:
          q(0) = std::numeric_limits<Scalar>::quiet_NaN();
          break;
        case Injection::out_of_range:
          // 29 deg of knee hyperextension; for 3 joints 147 deg of hip flexion
          q(0) = Scalar(N == 2 ? 0.5 : 1.0);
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
  void command_torque(const VectorN& t) noexcept { torque = t; }
};

/// The therapy of a device of N joints: knee flexion-extension (2), gait (3).
template <class Scalar, class Trig, int N>
using TherapyOf =
    std::conditional_t<N == 2, KneeSineTherapy<Scalar, Trig>, GaitTherapy<Scalar, Trig>>;

template <class Scalar, class Trig, int N = 2>
using SessionLoop = MotorLoop<SilContext<Scalar, N>, control::PdGravity<Scalar, N>,
                              TherapyOf<Scalar, Trig, N>, Scalar, Trig>;

/// The patient's own torque [N m] at t [s] ([knee, ankle]; [hip, knee, ankle]): slow pushes
/// the effort estimate must recover.
template <class Scalar, class Trig, int N = 2>
JointVector<Scalar, N> patient_torque(const Scalar& t) noexcept {
  Scalar s1;
  Scalar c1;
  Scalar s2;
  Scalar c2;
  Trig::sincos(Scalar(2 * kPi * 0.1) * t, s1, c1);
  Trig::sincos(Scalar(2 * kPi * 0.15) * t, s2, c2);
  if constexpr (N == 2) {
    return Vector2<Scalar>(Scalar(0.8) * s1, Scalar(0.2) * s2);
  } else {
    return JointVector<Scalar, 3>(Scalar(1.5) * s2, Scalar(0.8) * s1, Scalar(0.2) * s2);
  }
}

/// A model with every field zero: the default member value of Setup, which make_setup()
/// overwrites whole with the patient's model before the loop starts.
template <class Scalar, int N = 2>
LegOf<Scalar, N> zero_model() noexcept {
  LegOf<Scalar, N> m{};
  m.friction.setZero();
  m.torque_limit.setZero();
  return m;
}

/// Everything a session needs, built at start-up: the leg in double from the patient's
/// height and mass (non-throwing), then cast to the loop's scalar.
template <class Scalar, class Trig, int N = 2>
struct Setup {
  LegOf<Scalar, N> model = zero_model<Scalar, N>();
  LoopConfig<Scalar, N> config;
  control::PdGravity<Scalar, N> controller{zero_model<Scalar, N>()};
  TherapyOf<Scalar, Trig, N> therapy;
  JointState<Scalar, N> x0;
};

/// Builds the gait session's setup (N = 3) into `out`; false only if the built-in patient
/// were invalid.
template <class Scalar, class Trig>
bool make_setup(Setup<Scalar, Trig, 3>& out) noexcept {
  ThreeLinkOptions<double> options;
  options.torque_limit = JointVector<double, 3>(200.0, 150.0, 100.0);  // [N m]
  const Result<LegChain<double, 3>> built =
      try_make_leg_chain3(Subject<double>{1.75, 75.0}, options);
  if (!built.ok()) return false;
  const LegChain<Scalar, 3> model = built.value().template cast<Scalar>();
  LoopConfig<Scalar, 3> config;
  config.dt = Scalar(1e-3);
  // The control layer's defaults for 3 joints: the AAOS ranges with the hip's, the speed
  // limits of normal gait, tracking and saturation timers; the motor limits of the model.
  config.safety.torque_limit = model.torque_limit;
  config.reference_limits.range = config.safety.range;
  config.reference_limits.max_velocity = config.safety.max_velocity;
  const control::PdGravity<Scalar, 3> controller(model);  // the gait gains (PdGains<., 3>)
  const GaitTherapy<Scalar, Trig> therapy =
      GaitTherapy<Scalar, Trig>::make(Scalar(control::kGaitDefaultPeriod), config.dt);
  // At heel strike, at rest on the reference's angles.
  const control::Reference<Scalar, 3> r0 = therapy.at(0u, config.dt);
  const JointState<Scalar, 3> x0 = make_state(r0.q, r0.qd);
  out = Setup<Scalar, Trig, 3>{model, config, controller, therapy, x0};
  return true;
}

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
template <class Scalar, int N = 2>
struct Sample {
  std::uint32_t tick;
  JointVector<Scalar, N> q;        ///< measured [rad]
  JointVector<Scalar, N> q_ref;    ///< reference [rad]
  JointVector<Scalar, N> torque;   ///< commanded [N m]
  JointVector<Scalar, N> effort;   ///< estimated patient torque [N m]
  JointVector<Scalar, N> patient;  ///< true patient torque [N m]
  FaultCode fault;
};

template <class Scalar, int N = 2>
struct Summary {
  Scalar rms_error[static_cast<std::size_t>(N)] = {};         ///< tracking [rad]
  Scalar peak_torque[static_cast<std::size_t>(N)] = {};     ///< |commanded| [N m]
  Scalar rms_effort_error[static_cast<std::size_t>(N)] = {};  ///< estimate - true [N m]
  FaultCode fault = 0;
  std::uint32_t fault_tick = 0;
  bool zero_torque_after_fault = true;  ///< every command from the fault tick on was zero
  std::uint32_t ticks = 0;
  int exit_code = 0;
};

/// Runs the session. `leg_step(x, tau, dt)` advances the virtual leg one tick; `sink(sample)`
/// receives the trace; `timed_tick(loop)` calls loop.ISR_tick() (the firmware counts its
/// instructions there).
template <class Scalar, class Trig, int N, class LegStep, class Sink, class TimedTick>
Summary<Scalar, N> run(const Setup<Scalar, Trig, N>& setup, Injection injection,
                       LegStep&& leg_step, Sink&& sink, TimedTick&& timed_tick) noexcept {
  using VectorN = JointVector<Scalar, N>;
  SilContext<Scalar, N> ctx;
  ctx.injection = injection;
  SessionLoop<Scalar, Trig, N> loop(ctx, setup.model, setup.controller, setup.therapy,
                                    setup.config);
  JointState<Scalar, N> x = setup.x0;
  const Scalar dt = setup.config.dt;
  Summary<Scalar, N> sum;
  Scalar sq_err[static_cast<std::size_t>(N)] = {};
  Scalar sq_eff[static_cast<std::size_t>(N)] = {};
  std::uint32_t effort_samples = 0;
  for (std::uint32_t k = 0; k < kTicks; ++k) {
    const Scalar t = static_cast<Scalar>(k) * dt;
    ctx.leg_angles = angles(x);
    timed_tick(loop);
    const TickStatus<Scalar, N>& st = loop.status();
    const VectorN patient = patient_torque<Scalar, Trig, N>(t);
    if (st.mode == Mode::fault) {
      if (sum.fault == 0) {
        sum.fault = st.fault;
        sum.fault_tick = st.fault_tick;
      }
      if (!(ctx.torque.array() == Scalar(0)).all()) sum.zero_torque_after_fault = false;
    } else {
      for (int i = 0; i < N; ++i) {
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
      sink(Sample<Scalar, N>{k, st.q, st.reference.q, ctx.torque, st.effort, patient, st.fault});
    }
    x = leg_step(x, VectorN(ctx.torque + patient), dt);
  }
  using std::sqrt;
  for (int i = 0; i < N; ++i) {
    sum.rms_error[i] = sum.ticks > 0 ? sqrt(sq_err[i] / static_cast<Scalar>(sum.ticks)) : Scalar(0);
    sum.rms_effort_error[i] =
        effort_samples > 0 ? sqrt(sq_eff[i] / static_cast<Scalar>(effort_samples)) : Scalar(0);
  }
  if (injection == Injection::none) {
    bool ok = sum.fault == 0;
    for (int i = 0; i < N; ++i) {
      ok = ok && sum.rms_error[i] <= Scalar(max_rms_error<N>(i)) &&
           sum.peak_torque[i] <= setup.model.torque_limit(i) &&
           sum.rms_effort_error[i] <= Scalar(max_rms_effort_error<N>(i));
    }
    sum.exit_code = ok ? 0 : kExitLimitsNotMet;
  } else {
    const bool ok = sum.fault == expected_fault<N>(injection) && sum.fault_tick == kInjectTick &&
                    sum.zero_torque_after_fault;
    sum.exit_code = ok ? static_cast<int>(sum.fault) : kExitLimitsNotMet;
  }
  return sum;
}

}  // namespace exoleg::fw::sil
