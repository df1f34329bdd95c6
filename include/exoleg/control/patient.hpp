// exoleg control: a simulated patient inside the exoskeleton, for patient-cooperative control
// (docs/control.md, "Patient-cooperative control").
//
// The patient's own joint torques [N m], added to the exoskeleton's on the real leg:
//
//   tau_p(t) = F(t) [ID_leg(r) + Kp (r.q - q) + Dp (r.qd - qd)],  r = ref(t - S)
//            - K sign(qd_i) max(|qd_i| - v_th, 0)          spasticity (per joint)
//            + M_passive(q)                                 passive elastic moments (optional)
//
// - F ID_leg(r): the torque the intended motion needs, scaled by the effort F, delayed by S.
// - F (Kp e + Dp ed): the patient's own (intrinsic, muscular) visco-elasticity about the
//   intended motion, the equilibrium-point view of voluntary movement (A. G. Feldman, "Once
//   more on the equilibrium-point hypothesis (lambda model) for motor control", J. Motor
//   Behavior 18, 1986, 17-54), scaled by the effort like the muscles' activation. Without it a
//   patient would be pure feed-forward, and the leg's open loop is unstable at some postures
//   (docs/control.md, LQR: foot horizontal): any small error would grow, with or without an
//   exoskeleton. Defaults Kp = 10, 5 N m/rad, Dp = 0.5, 0.1 N m s/rad: of the order of the
//   relaxed intrinsic joint stiffness (R. E. Kearney, I. W. Hunter, "System identification of
//   human joint dynamics", Crit. Rev. Biomed. Eng. 18, 1990, 55-87), well below what the
//   motion's torques need (so F still decides how much of the motion the patient makes).
//
// - ID_leg is the inverse dynamics (paper eq. 18-19) of the patient's leg alone: the same
//   subject's segments with no exoskeleton hardware (ExoHardware masses 0) and no joint friction
//   (patient_leg_model). F = 1 is a patient who could make the motion alone; F = 0.5 gives half
//   the torque it needs. `effort_after` from `effort_switch_time` on models fatigue.
// - The delay S is a ring buffer of the intended torque inside the object (capacity
//   kPatientDelayCapacity samples; S / dt + 1 of them used, set at construction): nothing
//   allocates.
// - Spasticity: Lance's definition ("a motor disorder characterized by a velocity-dependent
//   increase in tonic stretch reflexes", J. W. Lance, in Feldman, Young, Koella (eds.),
//   Spasticity: Disordered Motor Control, Year Book, 1980, pp. 485-494), taken as a
//   threshold-linear viscous resistance above a threshold speed (the velocity threshold of the
//   stretch reflex, Levin & Feldman, Brain Res. 657, 1994, 23-30). exoleg's model resists
//   motion in both directions (both the flexors and the extensors are spastic), which is a
//   simplification: K [N m s/rad] and v_th [rad/s] are parameters, not fitted values.
// - Passive elastic moments: the double-exponential model of R. Riener, T. Edrich,
//   "Identification of passive elastic joint moments in the lower extremities", J. Biomech.
//   32 (1999) 539-544, knee and ankle equations, angles in degrees, moments in N m:
//     M_knee  = exp(1.800 - 0.0352 pA - 0.0460 pK + 0.0217 pH)
//             - exp(-3.971 - 0.0004 pA + 0.0495 pK - 0.0128 pH) + exp(2.220 - 0.150 pK) - 4.820
//     M_ankle = exp(2.1016 - 0.0843 pA - 0.0176 pK) - exp(-7.9763 + 0.1949 pA + 0.0008 pK)
//             - 1.792
//   with pK the knee angle (flexion positive), pA the ankle angle (plantarflexion positive),
//   pH the hip angle (flexion positive), and each moment positive in the direction of its own
//   angle (so dM_knee/dpK < 0 and dM_ankle/dpA < 0: both restore). This reading of the signs is
//   the one under which the bi-articular terms are physiological (docs/control.md: dorsiflexion
//   stretches gastrocnemius, which flexes the knee; knee flexion slackens it and lowers the
//   plantarflexing ankle moment). exoleg's mapping (model.md, clinical.hpp):
//     pK = knee_flexion [deg] = (thigh_angle - theta1) in degrees,
//     pA = -ankle_dorsiflexion [deg] = (pi/2 - theta2) in degrees,
//     pH = the hip flexion of the posture (hip_flexion, default 90 deg: seated),
//   and by virtual work tau1 = M_knee dpK/dtheta1 = -M_knee, tau2 = M_ankle dpA/dtheta2 =
//   -M_ankle (the angles' derivatives are -1 in radians per radian).
//
// Templated on the joints N, 2 by default: for the 3-link leg (hip, knee, ankle) the same
// patient with ID_leg of the patient's 3-link leg alone (patient_leg_model of ThreeLinkOptions)
// and three joints of stiffness, damping and spasticity; the passive moments are the 2-link
// leg's only (validate3 of the session refuses them for three links).
//
// Fixed size after construction, allocation-free and noexcept per tick, float or double.
#pragma once

#include <array>
#include <cmath>
#include <cstddef>

#include "exoleg/control/closed_loop.hpp"
#include "exoleg/control/cooperative.hpp"
#include "exoleg/core/constants.hpp"
#include "exoleg/dynamics/dynamics.hpp"
#include "exoleg/model/clinical.hpp"

namespace exoleg::control {

/// The default intrinsic stiffness Kp [N m/rad] and damping Dp [N m s/rad] of the patient's N
/// joints: knee 10, 0.5 and ankle 5, 0.1 (the header comment); for three joints the hip's 20,
/// 1 beside them (twice the knee's: the hip's relaxed stiffness is the larger, Kearney and
/// Hunter 1990).
template <class Scalar, int N>
JointVector<Scalar, N> default_patient_stiffness() noexcept {
  return joint_defaults<Scalar, N>({10, 5}, {20, 10, 5});
}
template <class Scalar, int N>
JointVector<Scalar, N> default_patient_damping() noexcept {
  return joint_defaults<Scalar, N>({0.5, 0.1}, {1, 0.5, 0.1});
}

/// The simulated patient's parameters (N joints).
template <class Scalar, int N = 2>
struct PatientOptions {
  Scalar effort = Scalar(1);  ///< F: fraction of the leg's inverse dynamics [-], [0, 2]
  Scalar delay = Scalar(0);   ///< S: delay of the intended torque [s] (patient_delay_fits)
  /// Kp, Dp: intrinsic stiffness [N m/rad] and damping [N m s/rad] about the intended motion
  JointVector<Scalar, N> stiffness = default_patient_stiffness<Scalar, N>();
  JointVector<Scalar, N> damping = default_patient_damping<Scalar, N>();
  Scalar spasticity = Scalar(0);           ///< K: resistance above the threshold [N m s/rad], >= 0
  Scalar spastic_threshold = Scalar(0.5);  ///< v_th: threshold speed [rad/s], >= 0
  bool passive = false;                    ///< add Riener & Edrich's passive moments
  Scalar hip_flexion = Scalar(kPi / 2.0);  ///< pH of the passive model [rad] (seated: 90 deg)
  /// Fatigue schedule: from `effort_switch_time` [s] on, the effort is `effort_after`
  /// (a negative switch time: never).
  Scalar effort_after = Scalar(1);
  Scalar effort_switch_time = Scalar(-1);
};

/// Samples of the patient's delay line: a delay S needs S / dt + 1 <= this (1 kHz: 2.047 s).
inline constexpr std::size_t kPatientDelayCapacity = 2048;

/// Whether a delay [s] fits the delay line at tick period dt [s].
template <class Scalar>
bool patient_delay_fits(const Scalar& delay, const Scalar& dt) noexcept {
  return delay >= Scalar(0) && dt > Scalar(0) &&
         delay / dt + Scalar(0.5) < Scalar(kPatientDelayCapacity - 1);
}

/// The latest effort_switch_time [s] validate() allows (a session's longest length).
inline constexpr double kPatientMaxSwitchTime = 3600;

/// The first rejected patient option at tick period dt [s], or no error. Fields: "effort" and
/// "effort_after" [-] in [0, 2]; "delay" [s] in [0, (kPatientDelayCapacity - 2) dt] (the delay
/// line); "spasticity" [N m s/rad] and "spastic_threshold" [rad/s] in [0, 100];
/// "effort_switch_time" [s] in [0, kPatientMaxSwitchTime] or negative (never);
/// "patient_stiffness" [N m/rad] and "patient_damping" [N m s/rad] in [0, 10000];
/// "hip_flexion" [rad] in [0, pi].
template <class Scalar, int N>
Error validate(const PatientOptions<Scalar, N>& p, const Scalar& dt) noexcept {
  using exoleg::detail::check_range;
  if (Error e = check_range("effort", p.effort, 0.0, 2.0, "")) return e;
  const double max_delay = static_cast<double>(kPatientDelayCapacity - 2) * static_cast<double>(dt);
  if (Error e = check_range("delay", p.delay, 0.0, max_delay, "s")) return e;
  if (Error e = check_range("spasticity", p.spasticity, 0.0, 100.0, "N m s/rad")) return e;
  if (Error e = check_range("spastic_threshold", p.spastic_threshold, 0.0, 100.0, "rad/s")) {
    return e;
  }
  if (Error e = check_range("effort_after", p.effort_after, 0.0, 2.0, "")) return e;
  if (!(p.effort_switch_time < Scalar(0))) {
    if (Error e = check_range("effort_switch_time", p.effort_switch_time, 0.0,
                                 kPatientMaxSwitchTime, "s")) {
      return e;
    }
  }
  for (int i = 0; i < N; ++i) {
    if (Error e = check_range("patient_stiffness", p.stiffness(i), 0.0, 10000.0, "N m/rad")) {
      return e;
    }
    if (Error e = check_range("patient_damping", p.damping(i), 0.0, 10000.0, "N m s/rad")) {
      return e;
    }
  }
  return check_range("hip_flexion", p.hip_flexion, 0.0, kPi, "rad");
}

/// Passive elastic joint moments of Riener & Edrich (1999) as model torques [tau1, tau2] [N m]
/// at model angles q [rad] with the thigh at `posture` and the hip flexed by `hip_flexion`
/// [rad] (see the header comment for the equations and the sign mapping).
template <class Scalar>
Vector2<Scalar> passive_moments(const Vector2<Scalar>& q, const Posture<Scalar>& posture,
                                const Scalar& hip_flexion) noexcept {
  using std::exp;
  const ClinicalAngles<Scalar> c = to_clinical(q, posture);
  const Scalar deg = Scalar(180.0 / kPi);
  const Scalar pk = c.knee_flexion * deg;
  const Scalar pa = -c.ankle_dorsiflexion * deg;
  const Scalar ph = hip_flexion * deg;
  const Scalar m_knee =
      exp(Scalar(1.800) - Scalar(0.0352) * pa - Scalar(0.0460) * pk + Scalar(0.0217) * ph) -
      exp(Scalar(-3.971) - Scalar(0.0004) * pa + Scalar(0.0495) * pk - Scalar(0.0128) * ph) +
      exp(Scalar(2.220) - Scalar(0.150) * pk) - Scalar(4.820);
  const Scalar m_ankle = exp(Scalar(2.1016) - Scalar(0.0843) * pa - Scalar(0.0176) * pk) -
                         exp(Scalar(-7.9763) + Scalar(0.1949) * pa + Scalar(0.0008) * pk) -
                         Scalar(1.792);
  return Vector2<Scalar>(-m_knee, -m_ankle);
}

/// Threshold-linear spastic resistance [N m] at joint velocities qd [rad/s]:
/// -K sign(qd_i) max(|qd_i| - v_th, 0).
template <class Scalar, int N>
JointVector<Scalar, N> spastic_torque(const JointVector<Scalar, N>& qd, const Scalar& k,
                                      const Scalar& threshold) noexcept {
  JointVector<Scalar, N> t = JointVector<Scalar, N>::Zero();
  for (int i = 0; i < N; ++i) {
    const Scalar over = (qd(i) < Scalar(0) ? -qd(i) : qd(i)) - threshold;
    if (over > Scalar(0)) t(i) = qd(i) > Scalar(0) ? -k * over : k * over;
  }
  return t;
}

/// The simulated patient of N joints. Construct once (sizes the delay line), then call `torque`
/// once per controller tick with the raw (intended) reference and the measured state.
template <class Scalar, int N = 2>
class SimulatedPatient {
 public:
  using VectorN = JointVector<Scalar, N>;
  /// \param[in] leg the patient's leg alone (patient_leg_model) \param[in] options parameters
  /// \param[in] dt tick period [s] (> 0) \param[in] posture the thigh, for the passive model
  /// A delay that does not fit (patient_delay_fits) is cut to the capacity.
  SimulatedPatient(const LegOf<Scalar, N>& leg, const PatientOptions<Scalar, N>& options,
                   const Scalar& dt, const Posture<Scalar>& posture = Posture<Scalar>{}) noexcept
      : coef_(coefficients(leg)), options_(options), posture_(posture) {
    std::size_t d = 0;
    if (options.delay > Scalar(0) && dt > Scalar(0)) {
      const Scalar samples = options.delay / dt + Scalar(0.5);
      d = samples < Scalar(kPatientDelayCapacity - 1) ? static_cast<std::size_t>(samples)
                                                      : kPatientDelayCapacity - 1;
    }
    delay_ticks_ = d;
    size_ = d + 1;
  }

  /// Effort F at time t [s] (the fatigue schedule).
  [[nodiscard]] Scalar effort_at(const Scalar& t) const noexcept {
    const bool after = options_.effort_switch_time >= Scalar(0) && t >= options_.effort_switch_time;
    return after ? options_.effort_after : options_.effort;
  }

  /// The patient's torque [tau1, ..., tauN] [N m] at tick time t [s], intending the raw
  /// reference `intended` (the therapy motion), with the leg at measured state x. Call once per
  /// tick.
  VectorN torque(const Scalar& t, const Reference<Scalar, N>& intended,
                 const JointState<Scalar, N>& x) noexcept {
    // The delay line of the intention: before it fills, the patient holds the first one.
    const std::size_t n = size_;
    if (filled_ == 0) {
      for (std::size_t i = 0; i < n; ++i) ring_[i] = intended;
    }
    ring_[head_] = intended;
    const std::size_t oldest = (head_ + 1) % n;
    const Reference<Scalar, N> r = ring_[oldest];
    head_ = oldest;
    if (filled_ < n) ++filled_;
    const VectorN active = inverse_dynamics(coef_, r.q, r.qd, r.qdd) +
                           options_.stiffness.cwiseProduct(VectorN(r.q - angles(x))) +
                           options_.damping.cwiseProduct(VectorN(r.qd - velocities(x)));
    VectorN tau = effort_at(t) * active;
    if (options_.spasticity > Scalar(0)) {
      tau += spastic_torque<Scalar, N>(velocities(x), options_.spasticity,
                                       options_.spastic_threshold);
    }
    if constexpr (N == 2) {
      if (options_.passive) tau += passive_moments(angles(x), posture_, options_.hip_flexion);
    }
    return tau;
  }

  /// Empties the delay line.
  void reset() noexcept {
    filled_ = 0;
    head_ = 0;
  }
  [[nodiscard]] std::size_t delay_ticks() const noexcept { return delay_ticks_; }
  [[nodiscard]] const PatientOptions<Scalar, N>& options() const noexcept { return options_; }
  [[nodiscard]] const LegCoefficientsOf<Scalar, N>& coefficients_of_leg() const noexcept {
    return coef_;
  }

 private:
  LegCoefficientsOf<Scalar, N> coef_;
  PatientOptions<Scalar, N> options_;
  Posture<Scalar> posture_;
  std::size_t delay_ticks_ = 0;
  std::size_t size_ = 1;  ///< entries of ring_ in use: delay_ticks_ + 1
  std::array<Reference<Scalar, N>, kPatientDelayCapacity> ring_{};
  std::size_t head_ = 0;
  std::size_t filled_ = 0;
};

/// The measures of a cooperative session (docs/control.md): RMS tracking error, RMS torque of
/// the exoskeleton and of the patient, and the work each does on the leg. Work over a tick is
/// exact for torques held over it (zero-order hold): W = tau_k . (q_{k+1} - q_k). The
/// patient's share of the work is of the *positive* work, summed over both joints:
///   share = W+_patient / (W+_patient + W+_exo),  W+ = sum over ticks and joints of max(W, 0),
/// so that energy a joint gives back (negative work, e.g. lowering the leg) counts for no one.
template <class Scalar, int N = 2>
struct CooperativeMeasures {
  using VectorN = JointVector<Scalar, N>;
  VectorN sum_sq_error = VectorN::Zero();    ///< [rad^2]
  VectorN sum_sq_exo = VectorN::Zero();      ///< [N^2 m^2]
  VectorN sum_sq_patient = VectorN::Zero();  ///< [N^2 m^2]
  VectorN sum_sq_support = VectorN::Zero();  ///< assist-as-needed [N^2 m^2]
  long samples = 0;
  Scalar exo_positive_work = Scalar(0);      ///< [J]
  Scalar patient_positive_work = Scalar(0);  ///< [J]

  /// Adds a tick: measured state x, reference angles ref_q [rad], the torques applied over the
  /// tick [N m] (exoskeleton, patient), and the assist-as-needed support [N m] (zero if none).
  void add(const JointState<Scalar, N>& x, const VectorN& ref_q, const VectorN& tau_exo,
           const VectorN& tau_patient, const VectorN& support = VectorN::Zero()) noexcept {
    const VectorN q = angles(x);
    if (have_prev_) {
      const VectorN dq = q - q_prev_;
      for (int i = 0; i < N; ++i) {
        const Scalar we = exo_prev_(i) * dq(i);
        const Scalar wp = patient_prev_(i) * dq(i);
        if (we > Scalar(0)) exo_positive_work += we;
        if (wp > Scalar(0)) patient_positive_work += wp;
      }
    }
    sum_sq_error += (ref_q - q).cwiseAbs2();
    sum_sq_exo += tau_exo.cwiseAbs2();
    sum_sq_patient += tau_patient.cwiseAbs2();
    sum_sq_support += support.cwiseAbs2();
    ++samples;
    q_prev_ = q;
    exo_prev_ = tau_exo;
    patient_prev_ = tau_patient;
    have_prev_ = true;
  }

  [[nodiscard]] VectorN rms(const VectorN& sum_sq) const noexcept {
    const Scalar n = Scalar(samples > 0 ? samples : 1);
    return (sum_sq / n).cwiseSqrt();
  }
  [[nodiscard]] VectorN rms_error() const noexcept { return rms(sum_sq_error); }
  [[nodiscard]] VectorN rms_exo() const noexcept { return rms(sum_sq_exo); }
  [[nodiscard]] VectorN rms_patient() const noexcept { return rms(sum_sq_patient); }
  [[nodiscard]] VectorN rms_support() const noexcept { return rms(sum_sq_support); }
  /// The patient's share of the positive work in [0, 1]; 0 when no one did positive work.
  [[nodiscard]] Scalar patient_work_share() const noexcept {
    const Scalar total = exo_positive_work + patient_positive_work;
    return total > Scalar(0) ? patient_positive_work / total : Scalar(0);
  }

 private:
  bool have_prev_ = false;
  VectorN q_prev_ = VectorN::Zero();
  VectorN exo_prev_ = VectorN::Zero();
  VectorN patient_prev_ = VectorN::Zero();
};

}  // namespace exoleg::control
