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

struct EncoderCounts {
  volatile std::int32_t counts[2];  ///< [knee, ankle], zero at the calibrated angle
};
struct CurrentLoopCommand {
  volatile float torque[2];  ///< [knee, ankle] [N m]
};
extern EncoderCounts g_encoder_counts;
extern CurrentLoopCommand g_current_loop;

/// The loop core's hardware context on the real board.
struct Stm32Context {
  Vector2<float> zero_angle = Vector2<float>::Zero();  ///< angle at count 0 [rad]

  Vector2<float> read_joint_angles() noexcept {
    constexpr float kRadPerCount =
        static_cast<float>(kTwoPi) / static_cast<float>(kEncoderCountsPerTurn);
    return Vector2<float>(
        zero_angle(0) + kRadPerCount * static_cast<float>(g_encoder_counts.counts[0]),
        zero_angle(1) + kRadPerCount * static_cast<float>(g_encoder_counts.counts[1]));
  }
  void command_torque(const Vector2<float>& tau) noexcept {
    g_current_loop.torque[0] = tau(0);
    g_current_loop.torque[1] = tau(1);
  }
};

/// Starts TIM3 with an update interrupt at `rate_hz` (1 kHz default, up to 10 kHz).
void start_loop_timer(std::uint32_t rate_hz) noexcept;

}  // namespace exoleg::fw::board
