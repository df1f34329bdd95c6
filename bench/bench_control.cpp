// exoleg benchmarks: the host control tick of the control layer (exoleg/control/session.hpp):
// reference limiting, computed-torque control and the safety supervisor, in float and double,
// at states near the reference inside the clinical range of motion (no fault latches).
#include "bench_control.hpp"

#include <benchmark/benchmark.h>

#include <cstddef>
#include <random>
#include <vector>

#include "bench_common.hpp"
#include "exoleg/control/control.hpp"

namespace exoleg::bench {
namespace {

template <class Scalar>
void bm_control_tick(benchmark::State& st) {
  using namespace exoleg::control;
  const LegModel<Scalar> m = paper_model().cast<Scalar>();
  // Seated set point: knee 60 deg of flexion, ankle at right angles (docs/model.md, "Clinical
  // angles").
  const Vector2<double> q_ref(-60.0 * kRadPerDeg, 90.0 * kRadPerDeg);
  const Reference<Scalar> ref = set_point<Scalar>(q_ref.cast<Scalar>());
  std::mt19937 rng(7u);
  std::uniform_real_distribution<double> angle(-0.05, 0.05);  // [rad], within 3 deg
  std::uniform_real_distribution<double> speed(-0.5, 0.5);    // [rad/s]
  std::vector<State<Scalar>> states;
  for (int i = 0; i < 64; ++i) {
    states.push_back(
        State<double>(q_ref(0) + angle(rng), speed(rng), q_ref(1) + angle(rng), speed(rng))
            .cast<Scalar>());
  }
  ControlSession<Scalar, ComputedTorque<Scalar>> session(
      ComputedTorque<Scalar>(m), ReferenceLimits<Scalar>{}, SafetyLimits<Scalar>{});
  benchmark::DoNotOptimize(&session);
  std::size_t i = 0;
  Fault fault = Fault::none;
  for (auto _ : st) {
    const TickResult<Scalar> r = session.tick(states[i], ref, Scalar(1e-3));
    benchmark::DoNotOptimize(r.torque);
    fault = r.fault;
    benchmark::ClobberMemory();
    i = next_sample(i, states.size());
  }
  if (fault != Fault::none) st.SkipWithError("the supervisor latched a fault: not the normal path");
}

}  // namespace

void register_control_benchmarks() {
  benchmark::RegisterBenchmark("exoleg/control_tick_computed_torque/double",
                               bm_control_tick<double>);
  benchmark::RegisterBenchmark("exoleg/control_tick_computed_torque/float", bm_control_tick<float>);
}

}  // namespace exoleg::bench
