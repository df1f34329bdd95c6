// exoleg firmware: the few STM32F405 / Cortex-M4 registers the board files use
// (RM0090 rev 19: RCC sec. 7.3, TIM2..TIM5 sec. 18.4; ARMv7-M ARM: SCB, NVIC).
// Only board files include this header.
#pragma once

#include <cstdint>

namespace exoleg::fw::reg {

inline volatile std::uint32_t& at(std::uintptr_t address) noexcept {
  return *reinterpret_cast<volatile std::uint32_t*>(address);  // NOLINT: memory-mapped I/O
}

// Cortex-M4 system control block.
inline constexpr std::uintptr_t kScbCpacr = 0xE000ED88u;   ///< coprocessor access (FPU: CP10/11)
inline constexpr std::uintptr_t kNvicIser0 = 0xE000E100u;  ///< interrupt set-enable, IRQ 0..31

// Reset and clock control.
inline constexpr std::uintptr_t kRccApb1enr = 0x40023840u;  ///< bit 0 TIM2EN, bit 1 TIM3EN
inline constexpr std::uint32_t kRccApb1Tim2 = 1u << 0;
inline constexpr std::uint32_t kRccApb1Tim3 = 1u << 1;

// General-purpose timers (TIM2: 32-bit counter; TIM3: 16-bit).
inline constexpr std::uintptr_t kTim2 = 0x40000000u;
inline constexpr std::uintptr_t kTim3 = 0x40000400u;
inline constexpr std::uintptr_t kTimCr1 = 0x00u;   ///< bit 0 CEN
inline constexpr std::uintptr_t kTimDier = 0x0Cu;  ///< bit 0 UIE
inline constexpr std::uintptr_t kTimSr = 0x10u;    ///< bit 0 UIF
inline constexpr std::uintptr_t kTimEgr = 0x14u;   ///< bit 0 UG
inline constexpr std::uintptr_t kTimCnt = 0x24u;
inline constexpr std::uintptr_t kTimPsc = 0x28u;
inline constexpr std::uintptr_t kTimArr = 0x2Cu;
inline constexpr std::uint32_t kTim3Irq = 29u;  ///< TIM3 global interrupt (RM0090 table 61)

}  // namespace exoleg::fw::reg
