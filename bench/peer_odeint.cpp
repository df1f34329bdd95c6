// Peer: Boost.Odeint (Debian libboost-dev) on exoleg's own right-hand side, so the comparison
// is between integrators only: runge_kutta4 (fixed step) and controlled runge_kutta_dopri5
// (Hairer, Norsett, Wanner I, sec. II.5) with rtol = atol = tol.
#include <benchmark/benchmark.h>

#include <array>
#include <boost/numeric/odeint.hpp>
#include <cmath>
#include <string>
#include <vector>

#include "bench_common.hpp"
#include "bench_register.hpp"

namespace exoleg::bench {
namespace {

namespace odeint = boost::numeric::odeint;
using OdeState = std::array<double, 4>;

struct Rhs {
  const LegModel<double>* m;
  void operator()(const OdeState& x, OdeState& dxdt, double /*t*/) const noexcept {
    const State<double> xd = state_derivative<double>(*m, Eigen::Map<const State<double>>(x.data()),
                                                      Vector2<double>::Zero());
    Eigen::Map<State<double>>(dxdt.data()) = xd;
  }
};

// odeint's step with an input held: the same zero-order hold as exoleg's rk4_step.
struct RhsWithInput {
  const LegModel<double>* m;
  Vector2<double> u;
  void operator()(const OdeState& x, OdeState& dxdt, double /*t*/) const noexcept {
    Eigen::Map<State<double>>(dxdt.data()) =
        state_derivative<double>(*m, Eigen::Map<const State<double>>(x.data()), u);
  }
};

// The same right-hand side, counting its evaluations (outside the timed loops only).
struct CountingRhs {
  Rhs rhs;
  long* evals;
  void operator()(const OdeState& x, OdeState& dxdt, double t) const noexcept {
    ++*evals;
    rhs(x, dxdt, t);
  }
};

OdeState to_ode(const State<double>& x) { return {x(0), x(1), x(2), x(3)}; }
State<double> from_ode(const OdeState& x) { return Eigen::Map<const State<double>>(x.data()); }

State<double> odeint_rk4_release(const LegModel<double>& m, double duration, double h) {
  odeint::runge_kutta4<OdeState> stepper;
  OdeState x = to_ode(release_state());
  const int steps = static_cast<int>(std::lround(duration / h));
  double t = 0.0;
  for (int i = 0; i < steps; ++i, t += h) stepper.do_step(Rhs{&m}, x, t, h);
  return from_ode(x);
}

struct Dopri5Run {
  State<double> x;
  std::size_t steps;
};

template <class System>
Dopri5Run odeint_dopri5_release(System system, double tol) {
  OdeState x = to_ode(release_state());
  const std::size_t steps = odeint::integrate_adaptive(
      odeint::make_controlled(tol, tol, odeint::runge_kutta_dopri5<OdeState>()), system, x, 0.0,
      kReleaseEnd, 1e-4);
  return {from_ode(x), steps};
}

void check_odeint() {
  const LegModel<double> m = paper_model();
  odeint::runge_kutta4<OdeState> stepper;
  for (const Sample& s : samples()) {
    const State<double> x0 = make_state(s.q, s.qd);
    const auto f = [&m](double /*t*/, const State<double>& x, const Vector2<double>& u) noexcept {
      return state_derivative(m, x, u);
    };
    const State<double> ours = rk4_step(f, 0.0, x0, s.tau, 1e-3);
    OdeState y = to_ode(x0);
    stepper.do_step(RhsWithInput{&m, s.tau}, y, 0.0, 1e-3);
    check_close("odeint runge_kutta4 step vs exoleg rk4_step", ours.data(), y.data(), 4, 1e-12);
  }
  // An independent integrator confirms the tight reference used for every error figure.
  const Dopri5Run tight = odeint_dopri5_release(Rhs{&m}, 1e-13);
  check_close("odeint dopri5 (tol 1e-13) vs exoleg RK4 h=1e-5 reference at t=10 s",
              release_reference().data(), tight.x.data(), 4, 1e-9);
}

void bm_odeint_rk4_step(benchmark::State& st) {
  LegModel<double> m = paper_model();
  benchmark::DoNotOptimize(&m);
  odeint::runge_kutta4<OdeState> stepper;
  const std::vector<Sample>& s = samples();
  std::size_t i = 0;
  for (auto _ : st) {
    OdeState y = to_ode(make_state(s[i].q, s[i].qd));
    stepper.do_step(RhsWithInput{&m, s[i].tau}, y, 0.0, 1e-3);
    benchmark::DoNotOptimize(y);
    benchmark::ClobberMemory();
    i = next_sample(i, s.size());
  }
}

void bm_odeint_rk4_release(benchmark::State& st, double h) {
  const LegModel<double> m = paper_model();
  for (auto _ : st) {
    State<double> x = odeint_rk4_release(m, kReleaseEnd, h);
    benchmark::DoNotOptimize(x);
  }
  st.counters["steps"] = std::round(kReleaseEnd / h);
  st.counters["rhs_evals"] = 4.0 * std::round(kReleaseEnd / h);
  st.counters["error"] = release_error(odeint_rk4_release(m, kReleaseEnd, h));
}

void bm_odeint_dopri5_release(benchmark::State& st, double tol) {
  const LegModel<double> m = paper_model();
  for (auto _ : st) {
    Dopri5Run r = odeint_dopri5_release(Rhs{&m}, tol);
    benchmark::DoNotOptimize(r.x);
  }
  long evals = 0;
  const Dopri5Run r = odeint_dopri5_release(CountingRhs{Rhs{&m}, &evals}, tol);
  st.counters["steps"] = static_cast<double>(r.steps);
  st.counters["rhs_evals"] = static_cast<double>(evals);
  st.counters["error"] = release_error(r.x);
}

void profile_dopri5_1e10(long n) {
  const LegModel<double> m = paper_model();
  for (long k = 0; k < n; ++k) {
    Dopri5Run r = odeint_dopri5_release(Rhs{&m}, 1e-10);
    benchmark::DoNotOptimize(r.x);
  }
}

}  // namespace

void register_odeint_benchmarks() {
  register_check("Boost.Odeint runge_kutta4 and runge_kutta_dopri5", check_odeint);
  register_profile("odeint_dopri5_1e-10_release", profile_dopri5_1e10);
  benchmark::RegisterBenchmark("odeint/rk4_step/double", bm_odeint_rk4_step);
  benchmark::RegisterBenchmark("wp/odeint_rk4/h=0.001", bm_odeint_rk4_release, 1e-3)
      ->Unit(benchmark::kMicrosecond);
  const std::vector<double> tols =
      options().smoke
          ? std::vector<double>{1e-6}
          : std::vector<double>{1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10, 1e-11, 1e-12};
  for (double tol : tols) {
    benchmark::RegisterBenchmark(("wp/odeint_dopri5/tol=" + format_number(tol)).c_str(),
                                 bm_odeint_dopri5_release, tol)
        ->Unit(benchmark::kMicrosecond);
  }
}

}  // namespace exoleg::bench
