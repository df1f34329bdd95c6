// exoleg firmware: the SIL board's hooks (zero torque, fault report, exit through semihosting).
#include "board/sil/sil_board.hpp"

#include "board/stm32f405/board_hooks.hpp"

namespace exoleg::fw::sil {
CurrentLoopCommand g_current_loop = {{0.0f, 0.0f, 0.0f}};
}  // namespace exoleg::fw::sil

extern "C" {
void board_command_zero_torque() noexcept {
  for (volatile float& t : exoleg::fw::sil::g_current_loop.torque) t = 0.0f;
}

void board_report_cpu_fault() noexcept {
  using exoleg::fw::sil::g_current_loop;
  exoleg::fw::Line line;
  line.text("F cpu_fault torque_after_handler ")
      .fixed(g_current_loop.torque[0], 6)
      .space()
      .fixed(g_current_loop.torque[1], 6);
  exoleg::fw::sil::print(line);
}

void board_exit(int code) noexcept { exoleg::fw::semihost::exit(code); }
}
