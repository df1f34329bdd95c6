// exoleg firmware: the minimal latched-fault safety supervisor of the loop.
//
// PROVISIONAL: stands in for the control layer's safety supervisor (include/exoleg/control,
// issue "control") until it is merged; the loop calls it through `check` only.
//
// Checks, in this order, on every reading before any torque is computed:
//  1. every angle finite                               -> Fault::angle_not_finite
//  2. every angle inside the safety box (+ margin)     -> Fault::angle_out_of_range
//  3. no reading bit-identical to the previous one while the last velocity estimate says the
//     joint moved more than `stuck_motion` in one tick -> Fault::encoder_stuck
// A fault latches in the tick whose reading shows it (zero torque in that same tick).
#pragma once

#include "core/loop_types.hpp"

namespace exoleg::fw {

template <class Scalar>
struct SafetyLimits {
  Vector2<Scalar> lower;  ///< smallest allowed [theta1, theta2] [rad]
  Vector2<Scalar> upper;  ///< largest allowed [theta1, theta2] [rad]
  /// Motion per tick [rad] above which an unchanged reading is a stuck encoder. Must exceed
  /// the encoder resolution (2 counts or more), or a slow joint trips it.
  Scalar stuck_motion;
};

template <class Scalar>
class Supervisor {
 public:
  explicit Supervisor(const SafetyLimits<Scalar>& limits) noexcept : limits_(limits) {}

  /// First fault shown by reading q [rad], given the previous reading and the velocity
  /// estimate before it (qd_prev [rad/s]) over one tick dt [s]; Fault::none when safe.
  /// \param[in] have_prev false on the first tick (no stuck check possible)
  [[nodiscard]] Fault check(const Vector2<Scalar>& q, bool have_prev, const Vector2<Scalar>& q_prev,
                            const Vector2<Scalar>& qd_prev, const Scalar& dt) const noexcept {
    for (int i = 0; i < 2; ++i) {
      // q - q == 0 is false for NaN and infinities alike; no <cmath> classification needed.
      if (!(q(i) - q(i) == Scalar(0))) return Fault::angle_not_finite;
    }
    for (int i = 0; i < 2; ++i) {
      if (!(q(i) >= limits_.lower(i) && q(i) <= limits_.upper(i))) {
        return Fault::angle_out_of_range;
      }
    }
    if (have_prev) {
      for (int i = 0; i < 2; ++i) {
        const Scalar motion = qd_prev(i) * dt;
        const bool moved = motion > limits_.stuck_motion || motion < -limits_.stuck_motion;
        if (moved && q(i) == q_prev(i)) return Fault::encoder_stuck;
      }
    }
    return Fault::none;
  }

  [[nodiscard]] const SafetyLimits<Scalar>& limits() const noexcept { return limits_; }

 private:
  SafetyLimits<Scalar> limits_;
};

}  // namespace exoleg::fw
