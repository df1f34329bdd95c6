// exoleg control: therapy references and the reference limiter.
//
// - MinimumJerk: point-to-point move of Flash & Hogan, "The coordination of arm movements: an
//   experimentally confirmed mathematical model", J. Neurosci. 5(7), 1985, eq. 2 (zero
//   velocity and acceleration at both ends).
// - Sinusoid: flexion-extension cycles, q(t) = center + amplitude sin(2 pi f t + phase).
// - GaitReference: normal walking for the 3-link leg (Schwartz et al. 2008, data/gait/).
// - MirrorReference: master-slave mirroring (paper section 5): the healthy leg's measured
//   angles, low-pass filtered, optionally scaled about a pivot, then always rate- and
//   range-limited.
// - ReferenceLimiter: clips any reference into the range of motion and to a velocity limit
//   and reports every clip in `LimitedReference::clipped` (clipping is a soft limit, reported,
//   not a fault; faults are safety.hpp's).
//
// All in model angles [rad] (clinical.hpp converts). Fixed size, allocation-free, noexcept,
// free of double arithmetic.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>

#include "exoleg/control/gait_data.hpp"
#include "exoleg/control/types.hpp"
#include "exoleg/model/clinical.hpp"

namespace exoleg::control {

/// Minimum-jerk move from `from` to `to` [rad] in `duration` [s] starting at `start` [s]
/// (Flash & Hogan 1985): q = from + (to - from) s(tau), s = 10 tau^3 - 15 tau^4 + 6 tau^5,
/// tau = (t - start) / duration clamped to [0, 1]. Holds `from` before and `to` after.
template <class Scalar, int N = 2>
struct MinimumJerk {
  JointVector<Scalar, N> from = JointVector<Scalar, N>::Zero();  ///< start angles [rad]
  JointVector<Scalar, N> to = JointVector<Scalar, N>::Zero();    ///< end angles [rad]
  Scalar start = Scalar(0);                                      ///< [s]
  Scalar duration = Scalar(1);                                   ///< [s], > 0

  /// The reference at time t [s].
  [[nodiscard]] Reference<Scalar, N> sample(const Scalar& t) const noexcept {
    Reference<Scalar, N> r;
    const JointVector<Scalar, N> d = to - from;
    if (!(duration > Scalar(0)) || t >= start + duration) {
      r.q = to;
      return r;
    }
    if (t <= start) {
      r.q = from;
      return r;
    }
    const Scalar tau = (t - start) / duration;
    const Scalar t2 = tau * tau;
    const Scalar t3 = t2 * tau;
    const Scalar s = t3 * (Scalar(10) - Scalar(15) * tau + Scalar(6) * t2);
    const Scalar ds = Scalar(30) * t2 * (Scalar(1) - Scalar(2) * tau + t2) / duration;
    const Scalar dds =
        Scalar(60) * tau * (Scalar(1) - Scalar(3) * tau + Scalar(2) * t2) / (duration * duration);
    r.q = from + s * d;
    r.qd = ds * d;
    r.qdd = dds * d;
    return r;
  }
};

/// Sinusoidal flexion-extension cycles per joint:
///   q_i(t) = center_i + amplitude_i sin(2 pi frequency_i t + phase_i)  [rad].
template <class Scalar, int N = 2>
struct Sinusoid {
  JointVector<Scalar, N> center = JointVector<Scalar, N>::Zero();     ///< [rad]
  JointVector<Scalar, N> amplitude = JointVector<Scalar, N>::Zero();  ///< [rad]
  JointVector<Scalar, N> frequency = JointVector<Scalar, N>::Zero();  ///< [Hz]
  JointVector<Scalar, N> phase = JointVector<Scalar, N>::Zero();      ///< [rad]

  [[nodiscard]] Reference<Scalar, N> sample(const Scalar& t) const noexcept {
    using std::cos;
    using std::sin;
    Reference<Scalar, N> r;
    for (int i = 0; i < N; ++i) {
      const Scalar w = Scalar(2.0 * kPi) * frequency(i);
      const Scalar a = w * t + phase(i);
      r.q(i) = center(i) + amplitude(i) * sin(a);
      r.qd(i) = amplitude(i) * w * cos(a);
      r.qdd(i) = -amplitude(i) * w * w * sin(a);
    }
    return r;
  }
};

/// The stride times GaitReference takes [s]: 0.5 (a fast run of steps) to 20 (a very slow
/// robot-guided stride); 1.1 s is normal adult walking (about 110 steps/min).
inline constexpr double kGaitMinPeriod = 0.5;
inline constexpr double kGaitMaxPeriod = 20.0;
inline constexpr double kGaitDefaultPeriod = 1.1;

/// Normal gait for the 3-link leg (hip, knee, ankle), repeating with the stride time
/// `period` [s]: the mean curves of Schwartz et al. 2008 (gait_data.hpp, data/gait/README.md,
/// CC BY-SA 4.0) from heel strike, as the Fourier series of kHarmonics harmonics of their 50
/// samples per stride (the samples' discrete Fourier transform, truncated: the series is
/// smooth and exactly periodic, and stays within 0.24 deg of every sample), turned into model
/// angles by from_clinical (clinical.hpp): theta1 = hip flexion - pi/2, theta2 = -knee
/// flexion, theta3 = dorsiflexion + pi/2. q, qd and qdd are the series and its derivatives.
template <class Scalar>
class GaitReference {
 public:
  static constexpr int kHarmonics = 10;

  /// \param[in] period the stride time [s], in [kGaitMinPeriod, kGaitMaxPeriod]
  explicit GaitReference(const Scalar& period = Scalar(kGaitDefaultPeriod)) noexcept
      : period_(period), w_(Scalar(2.0 * kPi) / period) {
    using std::cos;
    using std::sin;
    constexpr int n = kGaitSamples - 1;  // the 100 % sample is the next stride's 0 %
    const Scalar deg = Scalar(kPi / 180.0);
    // Clinical [deg] -> model [rad]: sign and offset per joint (from_clinical).
    const JointVector<Scalar, 3> sign(deg, -deg, deg);
    const JointVector<Scalar, 3> offset(-Scalar(kPi / 2.0), Scalar(0), Scalar(kPi / 2.0));
    mean_ = offset;
    for (int j = 0; j < n; ++j) {
      for (int i = 0; i < 3; ++i) {
        mean_(i) += sign(i) * Scalar(kGaitMeanDeg[j][i]) / Scalar(n);
      }
    }
    for (int k = 1; k <= kHarmonics; ++k) {
      JointVector<Scalar, 3> a = JointVector<Scalar, 3>::Zero();
      JointVector<Scalar, 3> b = JointVector<Scalar, 3>::Zero();
      for (int j = 0; j < n; ++j) {
        const Scalar phase = Scalar(2.0 * kPi) * Scalar(k * j) / Scalar(n);
        for (int i = 0; i < 3; ++i) {
          const Scalar x = sign(i) * Scalar(kGaitMeanDeg[j][i]);
          a(i) += Scalar(2) * x * cos(phase) / Scalar(n);
          b(i) += Scalar(2) * x * sin(phase) / Scalar(n);
        }
      }
      cos_[static_cast<std::size_t>(k - 1)] = a;
      sin_[static_cast<std::size_t>(k - 1)] = b;
    }
  }

  /// The reference at time t [s] (t = 0: heel strike).
  [[nodiscard]] Reference<Scalar, 3> sample(const Scalar& t) const noexcept {
    using std::cos;
    using std::sin;
    const Scalar wt = frequency() * t;
    return sample_phase(cos(wt), sin(wt));
  }

  /// The stride's angular frequency w = 2 pi / period [rad/s].
  [[nodiscard]] const Scalar& frequency() const noexcept { return w_; }

  /// The reference given c1 = cos(w t) and s1 = sin(w t) of the stride's phase w t (w =
  /// frequency()), for a caller with its own trigonometry and clock (the firmware's tick count
  /// and FastTrig): the series through the harmonics' angle-sum recurrence.
  [[nodiscard]] Reference<Scalar, 3> sample_phase(const Scalar& c1,
                                                  const Scalar& s1) const noexcept {
    // Per harmonic k and joint: p = a ck + b sk (its term of q), m = b ck - a sk; qd gains
    // k w m and qdd loses (k w)^2 p. The sums of k m and k^2 p are scaled by w and w^2 once.
    // The nine sums in locals, each joint's written out: the firmware's compiler keeps them
    // in registers (a loop over the joints went through the stack: 857 instructions a call).
    Scalar ck = c1;
    Scalar sk = s1;
    Scalar q0 = mean_(0), q1 = mean_(1), q2 = mean_(2);
    Scalar qd0 = Scalar(0), qd1 = Scalar(0), qd2 = Scalar(0);
    Scalar qdd0 = Scalar(0), qdd1 = Scalar(0), qdd2 = Scalar(0);
    Scalar kf = Scalar(0);
    for (std::size_t k = 0; k < static_cast<std::size_t>(kHarmonics); ++k) {
      const JointVector<Scalar, 3>& a = cos_[k];
      const JointVector<Scalar, 3>& b = sin_[k];
      kf += Scalar(1);  // k + 1
      const Scalar kk = kf * kf;
      auto joint = [&](int i, Scalar& q, Scalar& qd, Scalar& qdd) {
        const Scalar p = a(i) * ck + b(i) * sk;
        const Scalar m = b(i) * ck - a(i) * sk;
        q += p;
        qd += kf * m;
        qdd += kk * p;
      };
      joint(0, q0, qd0, qdd0);
      joint(1, q1, qd1, qdd1);
      joint(2, q2, qd2, qdd2);
      const Scalar next = ck * c1 - sk * s1;  // cos((k + 1) w t), sin((k + 1) w t)
      sk = sk * c1 + ck * s1;
      ck = next;
    }
    const Scalar w = w_;
    const Scalar ww = -(w * w);
    Reference<Scalar, 3> r;
    r.q = JointVector<Scalar, 3>(q0, q1, q2);
    r.qd = JointVector<Scalar, 3>(w * qd0, w * qd1, w * qd2);
    r.qdd = JointVector<Scalar, 3>(ww * qdd0, ww * qdd1, ww * qdd2);
    return r;
  }

  [[nodiscard]] const Scalar& period() const noexcept { return period_; }

 private:
  Scalar period_;
  Scalar w_;  ///< 2 pi / period_ [rad/s]
  JointVector<Scalar, 3> mean_;
  std::array<JointVector<Scalar, 3>, kHarmonics> cos_{};
  std::array<JointVector<Scalar, 3>, kHarmonics> sin_{};
};

/// Bits of LimitedReference::clipped, for the 2-link leg. For N joints: range_clip_bit(i) =
/// 1 << i, velocity_clip_bit(i) = 1 << (N + i) (the same bits for N = 2).
enum ClipBit : std::uint8_t {
  kKneeRangeClipped = 1U,      ///< knee reference clipped into the range of motion
  kAnkleRangeClipped = 2U,     ///< ankle reference clipped into the range of motion
  kKneeVelocityClipped = 4U,   ///< knee reference rate-limited
  kAnkleVelocityClipped = 8U,  ///< ankle reference rate-limited
};

/// The clip bit of joint i's range of a leg of N joints.
template <int N>
constexpr std::uint8_t range_clip_bit(int joint) noexcept {
  return static_cast<std::uint8_t>(1U << static_cast<unsigned>(joint));
}
/// The clip bit of joint i's velocity of a leg of N joints.
template <int N>
constexpr std::uint8_t velocity_clip_bit(int joint) noexcept {
  return static_cast<std::uint8_t>(1U << static_cast<unsigned>(N + joint));
}

/// Soft limits for references.
template <class Scalar, int N = 2>
struct ReferenceLimits {
  /// Allowed angles (default: AAOS range of motion, seated posture, clinical.hpp; with the
  /// hip's for three joints).
  JointLimits<Scalar, N> range = default_joint_limits<Scalar, N>();
  /// Largest reference speed per joint [rad/s] (default 90 deg/s every joint, a slow
  /// passive-mobilization pace).
  JointVector<Scalar, N> max_velocity = JointVector<Scalar, N>::Constant(deg_to_rad(Scalar(90)));
};

/// A reference after limiting, with what was clipped (ClipBit flags; 0 = untouched).
template <class Scalar, int N = 2>
struct LimitedReference {
  Reference<Scalar, N> ref;
  std::uint8_t clipped = 0;
};

/// Clips references into the range of motion and to the velocity limit, remembering the last
/// output so that jumps are rate-limited too. On a clipped joint the velocity becomes the
/// finite difference of the clipped angle and the acceleration zero. A non-finite input is
/// passed through unchanged (the safety supervisor faults on it).
template <class Scalar, int N = 2>
class ReferenceLimiter {
 public:
  explicit ReferenceLimiter(
      const ReferenceLimits<Scalar, N>& limits = ReferenceLimits<Scalar, N>{}) noexcept
      : limits_(limits) {}

  /// \param[in] raw the desired reference; dt time since the previous call [s] (> 0)
  LimitedReference<Scalar, N> limit(const Reference<Scalar, N>& raw, const Scalar& dt) noexcept {
    LimitedReference<Scalar, N> out;
    out.ref = raw;
    if (!all_finite(raw.q) || !all_finite(raw.qd) || !all_finite(raw.qdd)) return out;
    for (int i = 0; i < N; ++i) {
      const std::uint8_t range_bit = range_clip_bit<N>(i);
      const std::uint8_t speed_bit = velocity_clip_bit<N>(i);
      const Scalar vmax = limits_.max_velocity(i);
      Scalar q = raw.q(i);
      bool clipped = false;
      if (has_previous_ && dt > Scalar(0)) {
        const Scalar step = vmax * dt;
        if (q > previous_(i) + step) {
          q = previous_(i) + step;
          out.clipped = static_cast<std::uint8_t>(out.clipped | speed_bit);
          clipped = true;
        } else if (q < previous_(i) - step) {
          q = previous_(i) - step;
          out.clipped = static_cast<std::uint8_t>(out.clipped | speed_bit);
          clipped = true;
        }
      }
      if (q > limits_.range.upper(i)) {
        q = limits_.range.upper(i);
        out.clipped = static_cast<std::uint8_t>(out.clipped | range_bit);
        clipped = true;
      } else if (q < limits_.range.lower(i)) {
        q = limits_.range.lower(i);
        out.clipped = static_cast<std::uint8_t>(out.clipped | range_bit);
        clipped = true;
      }
      out.ref.q(i) = q;
      if (clipped) {
        out.ref.qd(i) = (has_previous_ && dt > Scalar(0)) ? (q - previous_(i)) / dt : Scalar(0);
        out.ref.qdd(i) = Scalar(0);
      } else if (raw.qd(i) > vmax || raw.qd(i) < -vmax) {
        out.ref.qd(i) = raw.qd(i) > vmax ? vmax : -vmax;
        out.ref.qdd(i) = Scalar(0);
        out.clipped = static_cast<std::uint8_t>(out.clipped | speed_bit);
      }
    }
    previous_ = out.ref.q;
    has_previous_ = true;
    return out;
  }

  /// Forgets the last output (the next reference is only range-limited).
  void reset() noexcept { has_previous_ = false; }
  [[nodiscard]] const ReferenceLimits<Scalar, N>& limits() const noexcept { return limits_; }

 private:
  ReferenceLimits<Scalar, N> limits_;
  JointVector<Scalar, N> previous_ = JointVector<Scalar, N>::Zero();
  bool has_previous_ = false;
};

/// The pivot of a mirror's scaling [rad]: the seated rest of the 2-link leg (knee 90 deg
/// flexion, ankle neutral); the standing rest of the 3-link leg (hip, knee, ankle neutral).
template <class Scalar, int N>
JointVector<Scalar, N> default_mirror_pivot() noexcept {
  const Scalar half_pi = Scalar(kPi / 2.0);
  if constexpr (N == 2) {
    return JointVector<Scalar, N>(-half_pi, half_pi);
  } else {
    return JointVector<Scalar, N>(-half_pi, Scalar(0), half_pi);
  }
}

/// Options of master-slave mirroring of N joints.
template <class Scalar, int N = 2>
struct MirrorOptions {
  /// First-order low-pass cut-off on the master's angles [Hz] (default 2 Hz: passes voluntary
  /// leg motion, removes sensor noise and tremor).
  Scalar cutoff = Scalar(2);
  /// Scale of the master's motion about `pivot`, per joint (1 = same amplitude).
  JointVector<Scalar, N> scale = JointVector<Scalar, N>::Ones();
  /// Pivot of the scaling [rad] (default_mirror_pivot: the seated rest for two joints, the
  /// standing rest for three).
  JointVector<Scalar, N> pivot = default_mirror_pivot<Scalar, N>();
  /// Range and rate limits applied to every output.
  ReferenceLimits<Scalar, N> limits{};
};

/// Master-slave mirroring: the reference for the impaired leg is the healthy (master) leg's
/// measured angles, low-pass filtered (exact discretization of y' = wc (u - y),
/// y <- y + (1 - exp(-wc dt)) (u - y)), scaled about a pivot and then rate- and
/// range-limited. The reference velocity is the filter's derivative wc (u - y) (scaled).
template <class Scalar, int N = 2>
class MirrorReference {
 public:
  explicit MirrorReference(const MirrorOptions<Scalar, N>& o = MirrorOptions<Scalar, N>{}) noexcept
      : options_(o), limiter_(o.limits) {}

  /// One sample of the master's angles [theta1, ..., thetaN] [rad] after dt [s] -> the limited
  /// reference. A non-finite sample is passed on as non-finite (the supervisor faults).
  LimitedReference<Scalar, N> update(const JointVector<Scalar, N>& master_q,
                                     const Scalar& dt) noexcept {
    using std::exp;
    if (!all_finite(master_q)) {
      LimitedReference<Scalar, N> bad;
      bad.ref.q = master_q;
      return bad;
    }
    const Scalar wc = Scalar(2.0 * kPi) * options_.cutoff;
    if (!initialized_) {
      filtered_ = master_q;
      initialized_ = true;
    }
    const JointVector<Scalar, N> rate = wc * (master_q - filtered_);
    const Scalar alpha = Scalar(1) - exp(-wc * dt);
    filtered_ += alpha * (master_q - filtered_);
    Reference<Scalar, N> r;
    r.q = options_.pivot + options_.scale.cwiseProduct(filtered_ - options_.pivot);
    r.qd = options_.scale.cwiseProduct(rate);
    return limiter_.limit(r, dt);
  }

  void reset() noexcept {
    initialized_ = false;
    limiter_.reset();
  }
  [[nodiscard]] const MirrorOptions<Scalar, N>& options() const noexcept { return options_; }

 private:
  MirrorOptions<Scalar, N> options_;
  ReferenceLimiter<Scalar, N> limiter_;
  JointVector<Scalar, N> filtered_ = JointVector<Scalar, N>::Zero();
  bool initialized_ = false;
};

}  // namespace exoleg::control
