// exoleg control: gravity compensation, joint PD plus gravity compensation (with optional
// integral action and anti-windup), and computed torque.
//
// Every controller holds the model it *believes in* (`LegModel`, possibly not the real leg's)
// and has the same tick interface:
//
//   Command<Scalar> update(const State<Scalar>& x, const Reference<Scalar>& ref,
//                          const Scalar& dt) noexcept;   // x measured, dt = sample period [s]
//   void reset() noexcept;                               // clears internal state (integrators)
//
// Those whose law uses the trigonometry of the measured angles (gravity, M(q), the Coriolis
// term) also take it from the caller, for a tick that evaluates it anyway (the firmware's, for
// its RK4 prediction; ControlSession::tick passes it on):
//
//   Command<Scalar> update(const State<Scalar>& x, const JointTrig<Scalar>& trig,
//                          const Reference<Scalar>& ref, const Scalar& dt) noexcept;
//
// trig must be the trigonometry of x's angles (joint_trig(angles(x)), or the same through
// another policy such as the firmware's FastTrig); the law is the same.
//
// The returned torque is always saturated to the believed model's torque_limit (15 N m per
// joint by default, paper section 3.1). The paper names these controllers as its future work
// (sections 1 and 6); the laws are the textbook ones of Spong, Hutchinson, Vidyasagar, "Robot
// Modeling and Control", 2nd ed., ch. 9 (PD with gravity compensation, sec. 9.3; inverse
// dynamics / computed torque, sec. 9.4).
//
// Each controller is templated on the number of joints N, 2 by default (LegModel, the paper's
// leg); N = 3 takes the hip-knee-ankle LegChain and its closed form (LegOf, LegCoefficientsOf,
// dynamics/chain.hpp); their trigonometry overloads take the closed form's trigonometry of N
// joints (JointTrigOf: JointTrig for 2, ThreeLinkTrig for 3; the firmware's kernels give it).
//
// Fixed size, allocation-free, noexcept, free of double arithmetic.
#pragma once

#include "exoleg/control/types.hpp"
#include "exoleg/core/config.hpp"  // EXOLEG_INLINE

namespace exoleg::control {

/// Gravity (and optionally viscous friction) compensation: tau = G(q) [+ B qd], with G and B of
/// the believed model (paper eq. 20 G(1,1), G(2,1); eq. 11 with theta_dot). It ignores the
/// reference: the leg is made weightless and a therapist (or the patient) moves it.
template <class Scalar, int N = 2>
class GravityCompensation {
 public:
  using Model = LegOf<Scalar, N>;
  using StateN = JointState<Scalar, N>;
  using VectorN = JointVector<Scalar, N>;
  static constexpr int kJoints = N;

  explicit GravityCompensation(const Model& model, bool compensate_friction = false) noexcept
      : model_(model), coef_(coefficients(model)), friction_(compensate_friction) {}

  /// \param[in] x measured state [rad, rad/s, ...]; ref, dt unused
  Command<Scalar, N> update(const StateN& x, const Reference<Scalar, N>& /*ref*/,
                            const Scalar& /*dt*/) noexcept {
    return law(x, gravity(coef_, angles(x)));
  }
  /// update() with G from the joint trigonometry trig of x's angles.
  Command<Scalar, N> update(const StateN& x, const JointTrigOf<Scalar, N>& trig,
                            const Reference<Scalar, N>& /*ref*/, const Scalar& /*dt*/) noexcept {
    return law(x, gravity(coef_, trig));
  }
  void reset() noexcept {}
  [[nodiscard]] const Model& model() const noexcept { return model_; }

 private:
  /// tau = G [+ B qd], saturated; g = G(q) [N m].
  EXOLEG_INLINE Command<Scalar, N> law(const StateN& x, const VectorN& g) const noexcept {
    VectorN tau = g;
    if (friction_) tau += friction(coef_, velocities(x));
    return saturate(tau, model_.torque_limit);
  }

  Model model_;
  LegCoefficientsOf<Scalar, N> coef_;  ///< of model_, computed once
  bool friction_;
};

/// The default PD gains of N joints (PdGains): for 2, the values below; for 3 (hip, knee,
/// ankle), tuned on the 3-link leg of 1.75 m, 70 kg for normal gait (docs/control.md, "Three
/// links").
template <class Scalar, int N>
JointVector<Scalar, N> default_pd_kp() noexcept {
  return joint_defaults<Scalar, N>({100, 10}, {1500, 800, 200});
}
template <class Scalar, int N>
JointVector<Scalar, N> default_pd_kd() noexcept {
  return joint_defaults<Scalar, N>({12, 0.8}, {60, 25, 4});
}

/// Gains of the PD + gravity controller. Defaults tuned for an adult leg (shank inertia about
/// the knee ~1 kg m^2, foot about the ankle ~0.06 kg m^2): knee about 10 rad/s, ankle about
/// 13 rad/s natural frequency, both near 0.6 damping ratio.
template <class Scalar, int N = 2>
struct PdGains {
  JointVector<Scalar, N> kp = default_pd_kp<Scalar, N>();  ///< [N m/rad]
  JointVector<Scalar, N> kd = default_pd_kd<Scalar, N>();  ///< [N m s/rad]
  /// Integral gain [N m/(rad s)]; zero (default) disables the integrator.
  JointVector<Scalar, N> ki = JointVector<Scalar, N>::Zero();

  template <class Other>
  [[nodiscard]] PdGains<Other, N> cast() const noexcept {
    return PdGains<Other, N>{kp.template cast<Other>(), kd.template cast<Other>(),
                             ki.template cast<Other>()};
  }
};

/// Joint PD plus gravity compensation (Spong et al. sec. 9.3; Takegaki & Arimoto 1981):
///   tau = G(q) + Kp (q_ref - q) + Kd (qd_ref - qd) [+ Ki integral(q_ref - q) dt].
/// With the believed model equal to the real one, a set point is reached with zero steady-state
/// error (Lyapunov function 1/2 qd'M qd + 1/2 e'Kp e). With a wrong model the error is bounded
/// by Kp^-1 |G_real - G_model|; the optional integrator removes it.
///
/// Anti-windup: the integrator is frozen on a joint whose torque is saturated in the direction
/// the error would push it (conditional integration, Astrom & Hagglund, "Advanced PID
/// Control", 2006, sec. 3.5), and its contribution is clamped to the torque limit.
template <class Scalar, int N = 2>
class PdGravity {
 public:
  using Model = LegOf<Scalar, N>;
  using StateN = JointState<Scalar, N>;
  using VectorN = JointVector<Scalar, N>;
  static constexpr int kJoints = N;

  explicit PdGravity(const Model& model,
                     const PdGains<Scalar, N>& gains = PdGains<Scalar, N>{}) noexcept
      : model_(model), coef_(coefficients(model)), gains_(gains) {}

  /// \param[in] x measured state; ref reference; dt sample period [s] (used by the integrator)
  Command<Scalar, N> update(const StateN& x, const Reference<Scalar, N>& ref,
                            const Scalar& dt) noexcept {
    return law(x, gravity(coef_, angles(x)), ref, dt);
  }
  /// update() with G from the joint trigonometry trig of x's angles.
  Command<Scalar, N> update(const StateN& x, const JointTrigOf<Scalar, N>& trig,
                            const Reference<Scalar, N>& ref, const Scalar& dt) noexcept {
    return law(x, gravity(coef_, trig), ref, dt);
  }
  /// Clears the integrator.
  void reset() noexcept { integral_.setZero(); }
  [[nodiscard]] const VectorN& integral() const noexcept { return integral_; }
  [[nodiscard]] const Model& model() const noexcept { return model_; }
  [[nodiscard]] const PdGains<Scalar, N>& gains() const noexcept { return gains_; }

 private:
  /// The law with g = G(q) [N m].
  EXOLEG_INLINE Command<Scalar, N> law(const StateN& x, const VectorN& g,
                                       const Reference<Scalar, N>& ref,
                                       const Scalar& dt) noexcept {
    const VectorN e = ref.q - angles(x);
    const VectorN ed = ref.qd - velocities(x);
    const VectorN base = g + gains_.kp.cwiseProduct(e) + gains_.kd.cwiseProduct(ed);
    Command<Scalar, N> c = saturate(VectorN(base + integral_), model_.torque_limit);
    for (int i = 0; i < N; ++i) {
      if (!(gains_.ki(i) > Scalar(0))) continue;
      const bool bit = (c.saturated & saturation_bit(i)) != 0;
      const Scalar push = gains_.ki(i) * e(i) * dt;
      // Integrate unless saturated and the integration would drive further into the limit.
      if (!bit || (push * c.requested(i) < Scalar(0))) {
        Scalar next = integral_(i) + push;
        const Scalar lim = model_.torque_limit(i);
        next = next > lim ? lim : (next < -lim ? -lim : next);
        integral_(i) = next == next ? next : Scalar(0);
      }
    }
    return c;
  }

  Model model_;
  LegCoefficientsOf<Scalar, N> coef_;  ///< of model_, computed once
  PdGains<Scalar, N> gains_;
  VectorN integral_ = VectorN::Zero();  ///< integral term [N m]
};

/// Gains of the computed-torque controller, in acceleration units: each joint's error obeys
/// e'' + kd e' + kp e = 0 when the model is exact. Defaults: 20 rad/s natural frequency,
/// critically damped (kp = 400 1/s^2, kd = 40 1/s).
template <class Scalar, int N = 2>
struct ComputedTorqueGains {
  JointVector<Scalar, N> kp = JointVector<Scalar, N>::Constant(Scalar(400));  ///< [1/s^2]
  JointVector<Scalar, N> kd = JointVector<Scalar, N>::Constant(Scalar(40));   ///< [1/s]

  template <class Other>
  [[nodiscard]] ComputedTorqueGains<Other, N> cast() const noexcept {
    return ComputedTorqueGains<Other, N>{kp.template cast<Other>(), kd.template cast<Other>()};
  }
};

/// Computed torque / inverse dynamics control (Spong et al. sec. 9.4):
///   tau = M(q) (qdd_ref + Kp (q_ref - q) + Kd (qd_ref - qd)) + c(q, qd) + G(q) + B qd
/// with M, c, G, B of the believed model (paper eq. 18-20 with the Lagrangian Coriolis term,
/// docs/model.md, erratum 2). With an exact model and no saturation the closed loop is linear and
/// decoupled.
template <class Scalar, int N = 2>
class ComputedTorque {
 public:
  using Model = LegOf<Scalar, N>;
  using StateN = JointState<Scalar, N>;
  using VectorN = JointVector<Scalar, N>;
  static constexpr int kJoints = N;

  explicit ComputedTorque(const Model& model, const ComputedTorqueGains<Scalar, N>& gains =
                                                  ComputedTorqueGains<Scalar, N>{}) noexcept
      : model_(model), coef_(coefficients(model)), gains_(gains) {}

  Command<Scalar, N> update(const StateN& x, const Reference<Scalar, N>& ref,
                            const Scalar& dt) noexcept {
    if constexpr (N == 2) {
      return update(x, joint_trig(angles(x)), ref, dt);
    } else {
      const VectorN qd = velocities(x);
      return saturate(inverse_dynamics(coef_, angles(x), qd, acceleration(x, ref)),
                      model_.torque_limit);
    }
  }
  /// update() with M(q), c and G from the joint trigonometry trig of x's angles.
  Command<Scalar, N> update(const StateN& x, const JointTrigOf<Scalar, N>& trig,
                            const Reference<Scalar, N>& ref, const Scalar& /*dt*/) noexcept {
    return saturate(inverse_dynamics(coef_, trig, velocities(x), acceleration(x, ref)),
                    model_.torque_limit);
  }
  void reset() noexcept {}
  [[nodiscard]] const Model& model() const noexcept { return model_; }
  [[nodiscard]] const ComputedTorqueGains<Scalar, N>& gains() const noexcept { return gains_; }

 private:
  /// The commanded acceleration qdd_ref + Kp (q_ref - q) + Kd (qd_ref - qd) [rad/s^2].
  EXOLEG_INLINE VectorN acceleration(const StateN& x, const Reference<Scalar, N>& ref) const
      noexcept {
    return ref.qdd + gains_.kp.cwiseProduct(ref.q - angles(x)) +
           gains_.kd.cwiseProduct(ref.qd - velocities(x));
  }

  Model model_;
  LegCoefficientsOf<Scalar, N> coef_;  ///< of model_, computed once
  ComputedTorqueGains<Scalar, N> gains_;
};

}  // namespace exoleg::control
