// exoleg firmware: the STM32F405 board image. Builds the patient's model at start-up (double,
// once), casts it to float, and runs the loop core from the TIM3 interrupt at 1 kHz. With
// EXOLEG_FW_JOINTS=3: the hip-knee-ankle device (the gait session's setup).
#include <cstdint>
#include <new>

#include "board/stm32f405/board.hpp"
#include "board/stm32f405/registers.hpp"
#include "apps/session_setup.hpp"

#ifndef EXOLEG_FW_BOARD_SMOKE
#define EXOLEG_FW_BOARD_SMOKE 0
#endif
#ifndef EXOLEG_FW_JOINTS
#define EXOLEG_FW_JOINTS 2
#endif
#if EXOLEG_FW_BOARD_SMOKE
// Smoke variant for QEMU: after kSmokeTicks interrupts, exit through semihosting with 0 if the
// loop ran every one of them without a fault (proves the vector table, NVIC and TIM3 set-up).
#include "board/sil/semihosting.hpp"
#endif

namespace {
using namespace exoleg;
using namespace exoleg::fw;

constexpr int kJoints = EXOLEG_FW_JOINTS;
using Loop = MotorLoop<board::Stm32Context<kJoints>, control::PdGravity<float, kJoints>,
                       sil::TherapyOf<float, FastTrig, kJoints>, float, FastTrig>;

board::Stm32Context<kJoints> g_context;
sil::Setup<float, FastTrig, kJoints> g_setup;
alignas(Loop) unsigned char g_loop_storage[sizeof(Loop)];
Loop* g_loop = nullptr;
}  // namespace

extern "C" void TIM3_IRQHandler() {
  reg::at(reg::kTim3 + reg::kTimSr) = 0u;  // clear UIF first (RM0090 sec. 18.4.5)
  if (g_loop != nullptr) g_loop->ISR_tick();
#if EXOLEG_FW_BOARD_SMOKE
  constexpr std::uint32_t kSmokeTicks = 100;
  static std::uint32_t interrupts = 0;
  if (++interrupts == kSmokeTicks) {
    const bool ok = g_loop != nullptr && g_loop->status().mode == Mode::running &&
                    g_loop->status().fault == 0 &&
                    g_loop->status().tick == kSmokeTicks - 1;  // ticks 0..99
    semihost::write(ok ? "board smoke: 100 TIM3 ticks, loop running\n"
                       : "board smoke: loop not running\n");
    semihost::exit(ok ? 0 : 1);
  }
#endif
}

int main() {
  if (!sil::make_setup(g_setup)) return 1;
  g_context.zero_angle = angles(g_setup.x0);
  // Placement new into static storage: no heap (the linker script has none).
  g_loop = new (g_loop_storage)
      Loop(g_context, g_setup.model, g_setup.controller, g_setup.therapy, g_setup.config);
  board::start_loop_timer(1000u);
  for (;;) {
    asm volatile("wfi");
  }
}
