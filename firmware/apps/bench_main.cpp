// exoleg firmware: instruction counts of the loop's parts under QEMU (-icount shift=0, TIM2).
// Each measured part is a separate non-inlined function; the count includes its call and
// return (~5-10 instructions) and excludes the timer read overhead (measured and subtracted).
// Inputs are random-ish states in the therapy range; the maximum over the samples is printed.
#include <cstdint>

#include "board/sil/sil_board.hpp"
#include "board/stm32f405/cycle_counter.hpp"
#include "apps/session_setup.hpp"
#include "exoleg/control/cooperative.hpp"

namespace {
using namespace exoleg;
using namespace exoleg::fw;

sil::Setup<float, FastTrig> g_setup;
DynamicsKernel<float, FastTrig> g_fast;
DynamicsKernel<float, StdTrig> g_std_kernel;
LegModel<float> g_model;
State<float> g_x;
Vector2<float> g_u;
volatile float g_sink;

__attribute__((noinline)) void rk4_fast() noexcept {
  const State<float> y = exoleg::rk4_step(g_fast, g_x, g_u, 1e-3f);
  g_sink = y(0) + y(1) + y(2) + y(3);
}
/// The library's own path in float: exoleg::rk4_step over exoleg::state_derivative (newlib's
/// sinf/cosf, coefficients recomputed in every evaluation).
__attribute__((noinline)) void rk4_naive() noexcept {
  auto f = [](float, const State<float>& x, const Vector2<float>& u) noexcept {
    return state_derivative(g_model, x, u);
  };
  const State<float> y = rk4_step(f, 0.0f, g_x, g_u, 1e-3f);
  g_sink = y(0) + y(1) + y(2) + y(3);
}
__attribute__((noinline)) void rk4_std_kernel() noexcept {
  const State<float> y = exoleg::rk4_step(g_std_kernel, g_x, g_u, 1e-3f);
  g_sink = y(0) + y(1) + y(2) + y(3);
}
control::Reference<float> g_ref;
/// The control layer's PD + gravity controller (control/controllers.hpp), saturation included.
__attribute__((noinline)) void controller_call() noexcept {
  const control::Command<float> c = g_setup.controller.update(g_x, g_ref, 1e-3f);
  g_sink = c.torque(0) + c.torque(1);
}
/// The patient-cooperative controllers (control/cooperative.hpp), saturation included; their
/// models are set in main() from the SIL patient (the leg alone: patient_leg_model).
control::Transparent<float> g_transparent{sil::zero_model<float>(), sil::zero_model<float>()};
control::Impedance<float> g_impedance{sil::zero_model<float>(), sil::zero_model<float>()};
control::AssistAsNeeded<float> g_assist{sil::zero_model<float>(), sil::zero_model<float>()};
__attribute__((noinline)) void transparent_call() noexcept {
  const control::Command<float> c = g_transparent.update(g_x, g_ref, 1e-3f);
  g_sink = c.torque(0) + c.torque(1);
}
__attribute__((noinline)) void impedance_call() noexcept {
  const control::Command<float> c = g_impedance.update(g_x, g_ref, 1e-3f);
  g_sink = c.torque(0) + c.torque(1);
}
__attribute__((noinline)) void assist_call() noexcept {
  const control::Command<float> c = g_assist.update(g_x, g_ref, 1e-3f);
  g_sink = c.torque(0) + c.torque(1);
}
__attribute__((noinline)) void reference_call() noexcept {
  g_ref = g_setup.therapy.at(static_cast<std::uint32_t>(1000.0f * (g_x(1) + 5.0f)), 1e-3f);
}
__attribute__((noinline)) void sincos_call() noexcept {
  float s;
  float c;
  FastTrig::sincos(g_x(0), s, c);
  g_sink = s + c;
}
/// The loop's on-line identification per tick (core/parameter_estimator.hpp: two filters,
/// two sincos, the regressor and the float RLS update), past its settling ticks; and the RLS
/// update alone (ident/rls.hpp).
ParameterEstimator<float, FastTrig> g_estimator;
ident::RecursiveLeastSquares<float> g_rls;
ident::Regressor<float, ident::kBaseParameters> g_Y;
__attribute__((noinline)) void estimator_call() noexcept {
  g_sink = g_estimator.update(Vector2<float>(g_x(0), g_x(2)), g_u) ? 1.0f : 0.0f;
}
__attribute__((noinline)) void rls_call() noexcept {
  g_sink = g_rls.update(g_Y, g_u) ? 1.0f : 0.0f;
}
__attribute__((noinline)) void empty_call() noexcept { g_sink = 0.0f; }

std::uint32_t overhead = 0;

template <class F>
std::uint32_t count(F f) noexcept {
  asm volatile("" ::: "memory");
  const std::uint32_t a = cycle_counter_read();
  asm volatile("" ::: "memory");
  f();
  asm volatile("" ::: "memory");
  const std::uint32_t b = cycle_counter_read();
  asm volatile("" ::: "memory");
  return b - a - overhead;
}

/// Maximum count of f over 64 states (a small LCG; angles in the therapy range and beyond).
template <class F>
std::uint32_t max_count(F f) noexcept {
  std::uint32_t seed = 12345u;
  auto next = [&seed]() noexcept {
    seed = seed * 1664525u + 1013904223u;
    return static_cast<float>(seed >> 8) * (1.0f / 16777216.0f);  // [0, 1)
  };
  std::uint32_t worst = 0;
  for (int i = 0; i < 64; ++i) {
    g_x << -3.0f + 3.0f * next(), -5.0f + 10.0f * next(), 0.5f + 1.5f * next(),
        -5.0f + 10.0f * next();
    g_u << -15.0f + 30.0f * next(), -15.0f + 30.0f * next();
    const std::uint32_t n = count(f);
    if (n > worst) worst = n;
  }
  return worst;
}

void print_count(const char* key, std::uint32_t v) {
  Line line;
  line.text("B ").text(key).space().unsigned_integer(v);
  sil::print(line);
}
}  // namespace

int main() {
  cycle_counter_start();
  overhead = 0;
  overhead = count([]() noexcept {});
  if (!sil::make_setup(g_setup)) return 1;
  g_model = g_setup.model;
  g_fast = DynamicsKernel<float, FastTrig>::make(g_model);
  g_std_kernel = DynamicsKernel<float, StdTrig>::make(g_model);
  print_count("timer_overhead", overhead);
  print_count("call_overhead", max_count(empty_call));
  print_count("fast_sincos_instructions", max_count(sincos_call));
  print_count("rk4_step_instructions", max_count(rk4_fast));
  print_count("rk4_step_std_trig_kernel_instructions", max_count(rk4_std_kernel));
  print_count("rk4_step_naive_instructions", max_count(rk4_naive));
  g_ref = g_setup.therapy.at(1234u, 1e-3f);
  print_count("controller_instructions", max_count(controller_call));
  print_count("reference_instructions", max_count(reference_call));
  const Result<LegModel<double>> leg =
      control::patient_leg_model(Subject<double>{1.75, 75.0}, ModelOptions<double>{});
  if (!leg.ok()) return 1;
  const LegModel<float> leg_f = leg.value().cast<float>();
  g_transparent = control::Transparent<float>(g_model, leg_f);
  g_impedance = control::Impedance<float>(g_model, leg_f);
  control::AssistOptions<float> assist;
  assist.period = 4.0f;  // the SIL therapy's 0.25 Hz
  g_assist =
      control::AssistAsNeeded<float>(g_model, leg_f, control::ImpedanceGains<float>{}, assist);
  print_count("transparent_instructions", max_count(transparent_call));
  print_count("impedance_instructions", max_count(impedance_call));
  print_count("assist_as_needed_instructions", max_count(assist_call));
  IdentificationConfig<float> ident_config;
  ident_config.settle_ticks = 0;
  g_estimator = ParameterEstimator<float, FastTrig>(base_parameters(make_coefficients(g_model)),
                                                    ident_config, 1e-3f);
  print_count("rls_update_instructions", max_count(estimator_call));
  g_rls = ident::RecursiveLeastSquares<float>(
      ident::parameter_vector<float>(base_parameters(make_coefficients(g_model))));
  g_Y = ident::regressor_from_trig<float>(0.36f, -0.03f, 1.0f, 0.2f, Vector2<float>(0.5f, -0.3f),
                                          Vector2<float>(2.0f, -1.0f));
  print_count("rls_only_instructions", max_count(rls_call));
  return 0;
}
