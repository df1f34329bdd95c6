// exoleg firmware: the therapy references of the SIL sessions: knee flexion-extension (the
// knee/ankle device) and normal gait (the hip-knee-ankle device).
//
// control::Sinusoid (control/reference.hpp) takes the time in seconds; in float a time of
// t = tick * dt loses resolution as the session grows (ulp(3600 s) = 0.24 ms), and it calls
// std::sin and std::cos per joint. This reference takes the tick count instead and reduces the
// phase modulo the period in ticks, so it is exact however long the session, and it uses the
// trigonometry policy (one sincos per tick).
#pragma once

#include <cstdint>

#include "exoleg/control/reference.hpp"
#include "exoleg/control/types.hpp"
#include "exoleg/core/constants.hpp"

namespace exoleg::fw {

/// theta1 swings from `start` by `amplitude` and back,
///   theta1(t) = start + amplitude (1 - cos(w t)) / 2,   w = 2 pi frequency,
/// starting at rest; theta2 held at `ankle`. Angles [rad], frequency [Hz].
template <class Scalar, class Trig>
struct KneeSineTherapy {
  Scalar start;
  Scalar amplitude;
  Scalar frequency;
  Scalar ankle;

  /// The reference at tick `tick` of period dt [s].
  [[nodiscard]] control::Reference<Scalar> at(std::uint32_t tick, const Scalar& dt) const noexcept {
    const Scalar w = Scalar(kTwoPi) * frequency;
    // Period in ticks; a frequency of 0 (or a period beyond 2^31 ticks) means no wrapping.
    const Scalar period_ticks = Scalar(1) / (frequency * dt) + Scalar(0.5);
    const std::uint32_t period = period_ticks >= Scalar(1) && period_ticks < Scalar(2147483648.0)
                                     ? static_cast<std::uint32_t>(period_ticks)
                                     : 0u;
    const Scalar t = static_cast<Scalar>(period > 0u ? tick % period : tick) * dt;
    Scalar s;
    Scalar c;
    Trig::sincos(w * t, s, c);
    const Scalar a = Scalar(0.5) * amplitude;
    control::Reference<Scalar> r;
    r.q = Vector2<Scalar>(start + a * (Scalar(1) - c), ankle);
    r.qd = Vector2<Scalar>(a * w * s, Scalar(0));
    r.qdd = Vector2<Scalar>(a * w * w * c, Scalar(0));
    return r;
  }
};

/// Normal gait for the hip-knee-ankle device (control::GaitReference: Schwartz et al. 2008,
/// data/gait/README.md), by tick count as KneeSineTherapy: the phase w (tick mod P) dt with P
/// the stride in ticks, one sincos per tick through the policy, the harmonics by
/// GaitReference::sample_phase's recurrence (one source with the desktop's reference). The
/// stride is P dt, P = period / dt rounded, so that it repeats exactly with the ticks.
template <class Scalar, class Trig>
struct GaitTherapy {
  control::GaitReference<Scalar> gait{};
  std::uint32_t period_ticks = 1100u;  ///< P [ticks]

  /// The therapy of stride time `period` [s] (in [kGaitMinPeriod, kGaitMaxPeriod]) at tick
  /// period dt [s].
  static GaitTherapy make(const Scalar& period, const Scalar& dt) noexcept {
    const auto ticks = static_cast<std::uint32_t>(period / dt + Scalar(0.5));
    return GaitTherapy{control::GaitReference<Scalar>(static_cast<Scalar>(ticks) * dt), ticks};
  }

  /// The reference at tick `tick` of period dt [s].
  [[nodiscard]] control::Reference<Scalar, 3> at(std::uint32_t tick,
                                                 const Scalar& dt) const noexcept {
    const Scalar t = static_cast<Scalar>(tick % period_ticks) * dt;
    Scalar s;
    Scalar c;
    Trig::sincos(gait.frequency() * t, s, c);
    return gait.sample_phase(c, s);
  }
};

}  // namespace exoleg::fw
