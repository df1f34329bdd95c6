// exoleg firmware: ARM semihosting (ARM "Semihosting for AArch32 and AArch64", v3.0), the SIL
// board's only I/O. Under QEMU (-semihosting-config enable=on,target=native) SYS_WRITE0 goes to
// the host's stderr and SYS_EXIT_EXTENDED ends QEMU with the given exit code.
#pragma once

#include <cstdint>

namespace exoleg::fw::semihost {

inline constexpr std::uint32_t kSysWrite0 = 0x04u;
inline constexpr std::uint32_t kSysExitExtended = 0x20u;
inline constexpr std::uint32_t kAdpStoppedApplicationExit = 0x20026u;

inline std::uint32_t call(std::uint32_t op, const void* arg) noexcept {
  register std::uint32_t r0 asm("r0") = op;
  register const void* r1 asm("r1") = arg;
  asm volatile("bkpt 0xAB" : "+r"(r0) : "r"(r1) : "memory");
  return r0;
}

/// Writes a NUL-terminated string to the debug channel.
inline void write(const char* text) noexcept { call(kSysWrite0, text); }

/// Ends the program with an exit code.
[[noreturn]] inline void exit(int code) noexcept {
  const std::uint32_t block[2] = {kAdpStoppedApplicationExit, static_cast<std::uint32_t>(code)};
  call(kSysExitExtended, block);
  for (;;) {
  }
}

}  // namespace exoleg::fw::semihost
