// exoleg firmware: the SIL image. A 10 s knee therapy session on the virtual patient, run by
// the portable loop core in float with the fast trigonometry; a compact trace every 10 ms and a
// summary through semihosting; the exit code says whether the run met its limits or which
// fault latched (apps/session_setup.hpp). Built once per injection (EXOLEG_FW_INJECTION 0..3) and once
// with EXOLEG_FW_CPU_FAULT (a UsageFault in the middle of the session).
#include <cstdint>

#include "board/sil/sil_board.hpp"
#include "board/stm32f405/cycle_counter.hpp"
#include "apps/session_setup.hpp"

#ifndef EXOLEG_FW_INJECTION
#define EXOLEG_FW_INJECTION 0
#endif
#ifndef EXOLEG_FW_CPU_FAULT
#define EXOLEG_FW_CPU_FAULT 0
#endif

namespace {
using namespace exoleg;
using namespace exoleg::fw;
using Trig = FastTrig;
using Loop = sil::SessionLoop<float, Trig>;

sil::Setup<float, Trig> g_setup;
DynamicsKernel<float, Trig> g_leg;  // the virtual leg's dynamics
std::uint32_t g_tick_max = 0;
std::uint64_t g_tick_sum = 0;
std::uint32_t g_ticks_timed = 0;
std::uint32_t g_overhead = 0;

/// The tick as the loop-timer interrupt runs it (a separate function: the report's stack and
/// reachability analysis start here).
__attribute__((noinline)) void sil_tick(Loop& loop) noexcept {
  loop.ISR_tick();
  sil::g_current_loop.torque[0] = loop.status().torque(0);
  sil::g_current_loop.torque[1] = loop.status().torque(1);
}

void print_value(const char* key, float v) {
  Line line;
  line.text("S ").text(key).space().fixed(v, 6);
  sil::print(line);
}
void print_count(const char* key, std::uint64_t v) {
  Line line;
  line.text("S ").text(key).space().unsigned_integer(v);
  sil::print(line);
}
}  // namespace

int main() {
  cycle_counter_start();
  {
    asm volatile("" ::: "memory");
    const std::uint32_t a = cycle_counter_read();
    asm volatile("" ::: "memory");
    const std::uint32_t b = cycle_counter_read();
    g_overhead = b - a;
  }
  if (!sil::make_setup(g_setup)) return sil::kExitLimitsNotMet;
  g_leg = DynamicsKernel<float, Trig>::make(g_setup.model);
  const auto injection = static_cast<sil::Injection>(EXOLEG_FW_INJECTION);
  {
    Line line;
    line.text("# exoleg SIL: injection ")
        .integer(EXOLEG_FW_INJECTION)
        .text(" cpu_fault ")
        .integer(EXOLEG_FW_CPU_FAULT)
        .text("; T tick q1 q2 qref1 qref2 tau1 tau2 effort1 effort2 patient1 patient2 fault");
    sil::print(line);
  }
  const sil::Summary<float> sum = sil::run<float, Trig>(
      g_setup, injection,
      [](const State<float>& x, const Vector2<float>& tau, float dt) noexcept {
        return exoleg::rk4_step(g_leg, x, tau, dt);
      },
      [](const sil::Sample<float>& s) noexcept {
        Line line;
        line.text("T ").unsigned_integer(s.tick);
        const Vector2<float>* columns[] = {&s.q, &s.q_ref, &s.torque, &s.effort, &s.patient};
        for (const Vector2<float>* c : columns)
          line.space().fixed((*c)(0), 6).space().fixed((*c)(1), 6);
        line.space().unsigned_integer(s.fault);
        sil::print(line);
      },
      [](Loop& loop) noexcept {
#if EXOLEG_FW_CPU_FAULT
        if (loop.status().tick == sil::kInjectTick) {
          Line line;
          line.text("F before_fault torque ")
              .fixed(sil::g_current_loop.torque[0], 6)
              .space()
              .fixed(sil::g_current_loop.torque[1], 6);
          sil::print(line);
          asm volatile("udf #0");  // UsageFault (escalates to HardFault): the handler must
        }                          // zero the torque before reporting
#endif
        asm volatile("" ::: "memory");
        const std::uint32_t a = cycle_counter_read();
        asm volatile("" ::: "memory");
        sil_tick(loop);
        asm volatile("" ::: "memory");
        const std::uint32_t b = cycle_counter_read();
        asm volatile("" ::: "memory");
        const std::uint32_t n = b - a - g_overhead;
        if (loop.status().mode != Mode::fault) {
          if (n > g_tick_max) g_tick_max = n;
          g_tick_sum += n;
          ++g_ticks_timed;
        }
      });
  print_value("rms_error_knee_rad", sum.rms_error[0]);
  print_value("rms_error_ankle_rad", sum.rms_error[1]);
  print_value("peak_torque_knee_Nm", sum.peak_torque[0]);
  print_value("peak_torque_ankle_Nm", sum.peak_torque[1]);
  print_value("rms_effort_error_knee_Nm", sum.rms_effort_error[0]);
  print_value("rms_effort_error_ankle_Nm", sum.rms_effort_error[1]);
  print_count("fault", sum.fault);
  print_count("fault_tick", sum.fault_tick);
  print_count("zero_torque_after_fault", sum.zero_torque_after_fault ? 1u : 0u);
  print_count("running_ticks", sum.ticks);
  print_count("tick_instructions_max", g_tick_max);
  print_count("tick_instructions_mean", g_ticks_timed > 0 ? g_tick_sum / g_ticks_timed : 0u);
  print_count("timer_overhead", g_overhead);
  print_count("exit_code", static_cast<std::uint64_t>(sum.exit_code));
  return sum.exit_code;
}
