// exoleg firmware: Cortex-M4F start-up, vector table and fault handlers for the STM32F405.
//
// Reset_Handler enables the FPU (CPACR CP10/CP11 full access) in its first instructions, before
// any code that could touch a floating-point register, then copies .data, zeroes .bss, runs
// the static constructors and calls main(). Every fault handler commands zero torque first
// (board_command_zero_torque, provided by the image's board file), then reports.
#include <cstdint>

#include "board/stm32f405/board_hooks.hpp"

extern "C" {
// Linker-script symbols (stm32f405.ld).
extern std::uint32_t _sidata;
extern std::uint32_t _sdata;
extern std::uint32_t _edata;
extern std::uint32_t _sbss;
extern std::uint32_t _ebss;
extern std::uint32_t _estack;
extern void (*__init_array_start[])();
extern void (*__init_array_end[])();

int main();

[[noreturn]] void reset_continue() noexcept;

/// First code after reset: FPU on, barriers, then C++ (naked: no prologue, no stack use).
__attribute__((naked, noreturn)) void Reset_Handler() {
  asm volatile(
      "movw r0, #0xED88      \n"  // SCB->CPACR = 0xE000ED88
      "movt r0, #0xE000      \n"
      "ldr  r1, [r0]         \n"
      "orr  r1, r1, #0xF00000\n"  // CP10, CP11: full access
      "str  r1, [r0]         \n"
      "dsb                   \n"
      "isb                   \n"
      "b    reset_continue   \n");
}

void reset_continue() noexcept {
  const std::uint32_t* src = &_sidata;
  for (std::uint32_t* dst = &_sdata; dst < &_edata;) *dst++ = *src++;
  for (std::uint32_t* dst = &_sbss; dst < &_ebss;) *dst++ = 0u;
  for (void (**f)() = __init_array_start; f < __init_array_end; ++f) (*f)();
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wpedantic"  // calling main is what start-up code is for
  board_exit(main());
#pragma GCC diagnostic pop
}

/// Any CPU fault or unexpected interrupt: motors off before anything else.
[[noreturn]] void fault_handler() noexcept {
  board_command_zero_torque();
  board_report_cpu_fault();
  board_exit(exoleg::fw::kCpuFaultExitCode);
}

void NMI_Handler() { fault_handler(); }
void HardFault_Handler() { fault_handler(); }
void MemManage_Handler() { fault_handler(); }
void BusFault_Handler() { fault_handler(); }
void UsageFault_Handler() { fault_handler(); }
void Default_Handler() { fault_handler(); }
void TIM3_IRQHandler() __attribute__((weak, alias("Default_Handler")));
}

namespace {
using Vector = void (*)();
constexpr int kSystemVectors = 16;
constexpr int kIrqVectors = 82;  // STM32F405 (RM0090 table 61)
constexpr int kTim3Irq = 29;

struct VectorTable {
  std::uint32_t* initial_sp;
  Vector vectors[kSystemVectors - 1 + kIrqVectors];
};

constexpr VectorTable make_vector_table() {
  VectorTable t{&_estack, {}};
  for (Vector& v : t.vectors) v = Default_Handler;
  t.vectors[0] = Reset_Handler;                                 // 1
  t.vectors[1] = NMI_Handler;                                   // 2
  t.vectors[2] = HardFault_Handler;                             // 3
  t.vectors[3] = MemManage_Handler;                             // 4
  t.vectors[4] = BusFault_Handler;                              // 5
  t.vectors[5] = UsageFault_Handler;                            // 6
  for (int i = 6; i < 15; ++i) t.vectors[i] = Default_Handler;  // reserved, SVC, PendSV, SysTick
  t.vectors[kSystemVectors - 1 + kTim3Irq] = TIM3_IRQHandler;
  return t;
}
}  // namespace

__attribute__((section(".isr_vector"), used)) const VectorTable g_vector_table =
    make_vector_table();
