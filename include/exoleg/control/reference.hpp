// exoleg control: therapy references and the reference limiter.
//
// - MinimumJerk: point-to-point move of Flash & Hogan, "The coordination of arm movements: an
//   experimentally confirmed mathematical model", J. Neurosci. 5(7), 1985, eq. 2 (zero
//   velocity and acceleration at both ends).
// - Sinusoid: flexion-extension cycles, q(t) = center + amplitude sin(2 pi f t + phase).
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

#include <cstdint>

#include "exoleg/control/types.hpp"
#include "exoleg/model/clinical.hpp"

namespace exoleg::control {

/// Minimum-jerk move from `from` to `to` [rad] in `duration` [s] starting at `start` [s]
/// (Flash & Hogan 1985): q = from + (to - from) s(tau), s = 10 tau^3 - 15 tau^4 + 6 tau^5,
/// tau = (t - start) / duration clamped to [0, 1]. Holds `from` before and `to` after.
template <class Scalar>
struct MinimumJerk {
  Vector2<Scalar> from = Vector2<Scalar>::Zero();  ///< start angles [rad]
  Vector2<Scalar> to = Vector2<Scalar>::Zero();    ///< end angles [rad]
  Scalar start = Scalar(0);                        ///< [s]
  Scalar duration = Scalar(1);                     ///< [s], > 0

  /// The reference at time t [s].
  [[nodiscard]] Reference<Scalar> sample(const Scalar& t) const noexcept {
    Reference<Scalar> r;
    const Vector2<Scalar> d = to - from;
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
template <class Scalar>
struct Sinusoid {
  Vector2<Scalar> center = Vector2<Scalar>::Zero();     ///< [rad]
  Vector2<Scalar> amplitude = Vector2<Scalar>::Zero();  ///< [rad]
  Vector2<Scalar> frequency = Vector2<Scalar>::Zero();  ///< [Hz]
  Vector2<Scalar> phase = Vector2<Scalar>::Zero();      ///< [rad]

  [[nodiscard]] Reference<Scalar> sample(const Scalar& t) const noexcept {
    using std::cos;
    using std::sin;
    Reference<Scalar> r;
    for (int i = 0; i < 2; ++i) {
      const Scalar w = Scalar(2.0 * kPi) * frequency(i);
      const Scalar a = w * t + phase(i);
      r.q(i) = center(i) + amplitude(i) * sin(a);
      r.qd(i) = amplitude(i) * w * cos(a);
      r.qdd(i) = -amplitude(i) * w * w * sin(a);
    }
    return r;
  }
};

/// Bits of LimitedReference::clipped.
enum ClipBit : std::uint8_t {
  kKneeRangeClipped = 1U,      ///< knee reference clipped into the range of motion
  kAnkleRangeClipped = 2U,     ///< ankle reference clipped into the range of motion
  kKneeVelocityClipped = 4U,   ///< knee reference rate-limited
  kAnkleVelocityClipped = 8U,  ///< ankle reference rate-limited
};

/// Soft limits for references.
template <class Scalar>
struct ReferenceLimits {
  /// Allowed angles (default: AAOS range of motion, seated posture, clinical.hpp).
  JointLimits<Scalar> range = joint_limits(RangeOfMotion<Scalar>{});
  /// Largest reference speed per joint [rad/s] (default 90 deg/s knee and ankle, a slow
  /// passive-mobilization pace).
  Vector2<Scalar> max_velocity = Vector2<Scalar>(deg_to_rad(Scalar(90)), deg_to_rad(Scalar(90)));
};

/// A reference after limiting, with what was clipped (ClipBit flags; 0 = untouched).
template <class Scalar>
struct LimitedReference {
  Reference<Scalar> ref;
  std::uint8_t clipped = 0;
};

/// Clips references into the range of motion and to the velocity limit, remembering the last
/// output so that jumps are rate-limited too. On a clipped joint the velocity becomes the
/// finite difference of the clipped angle and the acceleration zero. A non-finite input is
/// passed through unchanged (the safety supervisor faults on it).
template <class Scalar>
class ReferenceLimiter {
 public:
  explicit ReferenceLimiter(
      const ReferenceLimits<Scalar>& limits = ReferenceLimits<Scalar>{}) noexcept
      : limits_(limits) {}

  /// \param[in] raw the desired reference; dt time since the previous call [s] (> 0)
  LimitedReference<Scalar> limit(const Reference<Scalar>& raw, const Scalar& dt) noexcept {
    LimitedReference<Scalar> out;
    out.ref = raw;
    if (!all_finite(raw.q) || !all_finite(raw.qd) || !all_finite(raw.qdd)) return out;
    for (int i = 0; i < 2; ++i) {
      const std::uint8_t range_bit = i == 0 ? kKneeRangeClipped : kAnkleRangeClipped;
      const std::uint8_t speed_bit = i == 0 ? kKneeVelocityClipped : kAnkleVelocityClipped;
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
  [[nodiscard]] const ReferenceLimits<Scalar>& limits() const noexcept { return limits_; }

 private:
  ReferenceLimits<Scalar> limits_;
  Vector2<Scalar> previous_ = Vector2<Scalar>::Zero();
  bool has_previous_ = false;
};

/// Options of master-slave mirroring.
template <class Scalar>
struct MirrorOptions {
  /// First-order low-pass cut-off on the master's angles [Hz] (default 2 Hz: passes voluntary
  /// leg motion, removes sensor noise and tremor).
  Scalar cutoff = Scalar(2);
  /// Scale of the master's motion about `pivot`, per joint (1 = same amplitude).
  Vector2<Scalar> scale = Vector2<Scalar>::Ones();
  /// Pivot of the scaling [rad] (default: the seated rest, knee 90 deg flexion, ankle neutral).
  Vector2<Scalar> pivot = Vector2<Scalar>(-Scalar(kPi / 2.0), Scalar(kPi / 2.0));
  /// Range and rate limits applied to every output.
  ReferenceLimits<Scalar> limits{};
};

/// Master-slave mirroring: the reference for the impaired leg is the healthy (master) leg's
/// measured angles, low-pass filtered (exact discretization of y' = wc (u - y),
/// y <- y + (1 - exp(-wc dt)) (u - y)), scaled about a pivot and then rate- and
/// range-limited. The reference velocity is the filter's derivative wc (u - y) (scaled).
template <class Scalar>
class MirrorReference {
 public:
  explicit MirrorReference(const MirrorOptions<Scalar>& o = MirrorOptions<Scalar>{}) noexcept
      : options_(o), limiter_(o.limits) {}

  /// One sample of the master's angles [theta1, theta2] [rad] after dt [s] -> the limited
  /// reference. A non-finite sample is passed on as non-finite (the supervisor faults).
  LimitedReference<Scalar> update(const Vector2<Scalar>& master_q, const Scalar& dt) noexcept {
    using std::exp;
    if (!all_finite(master_q)) {
      LimitedReference<Scalar> bad;
      bad.ref.q = master_q;
      return bad;
    }
    const Scalar wc = Scalar(2.0 * kPi) * options_.cutoff;
    if (!initialized_) {
      filtered_ = master_q;
      initialized_ = true;
    }
    const Vector2<Scalar> rate = wc * (master_q - filtered_);
    const Scalar alpha = Scalar(1) - exp(-wc * dt);
    filtered_ += alpha * (master_q - filtered_);
    Reference<Scalar> r;
    r.q = options_.pivot + options_.scale.cwiseProduct(filtered_ - options_.pivot);
    r.qd = options_.scale.cwiseProduct(rate);
    return limiter_.limit(r, dt);
  }

  void reset() noexcept {
    initialized_ = false;
    limiter_.reset();
  }
  [[nodiscard]] const MirrorOptions<Scalar>& options() const noexcept { return options_; }

 private:
  MirrorOptions<Scalar> options_;
  ReferenceLimiter<Scalar> limiter_;
  Vector2<Scalar> filtered_ = Vector2<Scalar>::Zero();
  bool initialized_ = false;
};

}  // namespace exoleg::control
