// exoleg firmware: what start-up code needs from the image's board file (STM32F405 board or
// the SIL board). Each image defines all three.
#pragma once

namespace exoleg::fw {
/// Exit code of a CPU fault: FirmwareFault::cpu_fault (core/loop_types.hpp).
inline constexpr int kCpuFaultExitCode = 33;
}  // namespace exoleg::fw

extern "C" {
/// Commands zero torque to both joints' current loops. Called first by every fault handler:
/// must not use the stack much, nor floating point, nor anything that can fault again.
void board_command_zero_torque() noexcept;
/// Reports a CPU fault (telemetry / semihosting) after the torque is zero.
void board_report_cpu_fault() noexcept;
/// What happens after main() returns or a fault: the SIL board exits QEMU with the code, the
/// real board parks with the motors off.
[[noreturn]] void board_exit(int code) noexcept;
}
