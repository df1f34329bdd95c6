// exoleg firmware: the encoder check the control layer's supervisor cannot make.
//
// exoleg::control::SafetySupervisor (control/safety.hpp) checks every state for finiteness, range of motion and
// speed, the reference and the command. What it cannot see from one state is an encoder that
// stopped updating: a reading bit-identical to the previous one while the previous velocity
// estimate says the joint moved more than `stuck_motion` in one tick. The leg cannot stop
// within one millisecond from that speed, so the encoder is stuck (or its bus returns stale
// data), and the velocity estimate that would follow (zero) is false.
#pragma once

#include "exoleg/dynamics/dynamics.hpp"

namespace exoleg::fw {

template <class Scalar>
class EncoderMonitor {
 public:
  /// \param[in] stuck_motion motion per tick [rad] above which an unchanged reading is stuck;
  ///            must exceed the encoder resolution (2 counts or more), or a slow joint trips it
  explicit EncoderMonitor(const Scalar& stuck_motion) noexcept : stuck_motion_(stuck_motion) {}

  /// True if reading q [rad] repeats q_prev on a joint that moved at qd_prev [rad/s] over dt
  /// (any number of joints N).
  template <int N>
  [[nodiscard]] bool stuck(const JointVector<Scalar, N>& q, const JointVector<Scalar, N>& q_prev,
                           const JointVector<Scalar, N>& qd_prev, const Scalar& dt) const noexcept {
    for (int i = 0; i < N; ++i) {
      const Scalar motion = qd_prev(i) * dt;
      const bool moved = motion > stuck_motion_ || motion < -stuck_motion_;
      if (moved && q(i) == q_prev(i)) return true;
    }
    return false;
  }

 private:
  Scalar stuck_motion_;
};

}  // namespace exoleg::fw
