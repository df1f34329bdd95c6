// exoleg firmware: the STM32F405 board image. Builds the patient's model at start-up (double,
// once), casts it to float, and runs the loop core from the TIM3 interrupt at 1 kHz.
#include <new>

#include "board/stm32f405/board.hpp"
#include "board/stm32f405/registers.hpp"
#include "sil/session.hpp"

namespace {
using namespace exoleg;
using namespace exoleg::fw;

using Loop = MotorLoop<board::Stm32Context, control::PdGravity<float>,
                       KneeSineTherapy<float, FastTrig>, float, FastTrig>;

board::Stm32Context g_context;
sil::Setup<float, FastTrig> g_setup;
alignas(Loop) unsigned char g_loop_storage[sizeof(Loop)];
Loop* g_loop = nullptr;
}  // namespace

extern "C" void TIM3_IRQHandler() {
  reg::at(reg::kTim3 + reg::kTimSr) = 0u;  // clear UIF first (RM0090 sec. 18.4.5)
  if (g_loop != nullptr) g_loop->ISR_tick();
}

int main() {
  if (!sil::make_setup(g_setup)) return 1;
  g_context.zero_angle = Vector2<float>(g_setup.x0(0), g_setup.x0(2));
  // Placement new into static storage: no heap (the linker script has none).
  g_loop = new (g_loop_storage)
      Loop(g_context, g_setup.model, g_setup.controller, g_setup.therapy, g_setup.config);
  board::start_loop_timer(1000u);
  for (;;) {
    asm volatile("wfi");
  }
}
