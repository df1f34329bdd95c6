// exoleg firmware: STM32F405 board file: loop timer, seams, and the fault hooks.
#include "board/stm32f405/board.hpp"

#include "board/stm32f405/board_hooks.hpp"
#include "board/stm32f405/registers.hpp"

namespace exoleg::fw::board {

EncoderCounts g_encoder_counts = {{0, 0, 0}};
CurrentLoopCommand g_current_loop = {{0.0f, 0.0f, 0.0f}};

void start_loop_timer(std::uint32_t rate_hz) noexcept {
  reg::at(reg::kRccApb1enr) |= reg::kRccApb1Tim3;
  reg::at(reg::kTim3 + reg::kTimCr1) = 0u;
  reg::at(reg::kTim3 + reg::kTimPsc) = kApb1TimerClockHz / 1000000u - 1u;  // 1 MHz
  reg::at(reg::kTim3 + reg::kTimArr) = 1000000u / rate_hz - 1u;
  reg::at(reg::kTim3 + reg::kTimEgr) = 1u;
  reg::at(reg::kTim3 + reg::kTimSr) = 0u;
  reg::at(reg::kTim3 + reg::kTimDier) = 1u;  // update interrupt
  reg::at(reg::kNvicIser0) = 1u << reg::kTim3Irq;
  reg::at(reg::kTim3 + reg::kTimCr1) = 1u;
}

}  // namespace exoleg::fw::board

extern "C" {
void board_command_zero_torque() noexcept {
  for (volatile float& t : exoleg::fw::board::g_current_loop.torque) t = 0.0f;
}
void board_report_cpu_fault() noexcept {}
void board_exit(int /*code*/) noexcept {
  board_command_zero_torque();
  for (;;) {
    asm volatile("wfi");
  }
}
}
