// exoleg firmware: the STM32F405 board file (the only code besides start-up that touches
// registers). The loop timer is TIM3 at 1 kHz; the encoders and the current loop plug in at
// two seams:
//  - `g_encoder_counts`: absolute encoder counts per joint, written by the encoder driver
//    (SPI/DMA on a real board) before each loop tick;
//  - `g_current_loop`: the torque command per joint, read by the FOC current loop (a
//    higher-rate PWM interrupt) that turns it into phase currents.
#pragma once

#include <cstdint>

#include "exoleg/core/constants.hpp"
#include "exoleg/dynamics/dynamics.hpp"

namespace exoleg::fw::board {

inline constexpr std::uint32_t kApb1TimerClockHz = 84000000u;     ///< 168 MHz core, APB1 x2
inline constexpr std::uint32_t kEncoderCountsPerTurn = 1u << 14;  ///< 14-bit absolute encoder

/// Joints the board's seams have room for: [knee, ankle] on the knee/ankle device, [hip, knee,
/// ankle] on the hip-knee-ankle one (the three-joint build).
inline constexpr int kMaxJoints = 3;

struct EncoderCounts {
  volatile std::int32_t counts[kMaxJoints];  ///< per joint, zero at the calibrated angle
};
struct CurrentLoopCommand {
  volatile float torque[kMaxJoints];  ///< per joint [N m]
};
extern EncoderCounts g_encoder_counts;
extern CurrentLoopCommand g_current_loop;

/// The loop core's hardware context on the real board, for N joints.
template <int N = 2>
struct Stm32Context {
  static_assert(N <= kMaxJoints, "the board has seams for three joints");
  JointVector<float, N> zero_angle = JointVector<float, N>::Zero();  ///< angle at count 0 [rad]

  JointVector<float, N> read_joint_angles() noexcept {
    constexpr float kRadPerCount =
        static_cast<float>(kTwoPi) / static_cast<float>(kEncoderCountsPerTurn);
    JointVector<float, N> q;
    for (int i = 0; i < N; ++i) {
      q(i) = zero_angle(i) + kRadPerCount * static_cast<float>(g_encoder_counts.counts[i]);
    }
    return q;
  }
  void command_torque(const JointVector<float, N>& tau) noexcept {
    for (int i = 0; i < N; ++i) g_current_loop.torque[i] = tau(i);
  }
};

/// Starts TIM3 with an update interrupt at `rate_hz` (1 kHz default, up to 10 kHz).
void start_loop_timer(std::uint32_t rate_hz) noexcept;

}  // namespace exoleg::fw::board
