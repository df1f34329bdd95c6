// exoleg benchmarks: the library itself (dynamics, Jacobians, RK4) in float and double, the
// RK4 release (work-precision and cost against simulated duration) and the batch sweep over
// subjects on the machine's cores.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstddef>
#include <string>
#include <thread>
#include <vector>

#include "bench_common.hpp"
#include "bench_register.hpp"
#include "exoleg/core/isa.hpp"
#include "exoleg/dynamics/batch.hpp"
#include "exoleg/dynamics/kernel.hpp"
#include "exoleg/ident/batch.hpp"
#include "exoleg/model/chain.hpp"
#include "exoleg/sim/batch_step.hpp"
#include "exoleg/sim/kernel_rk4.hpp"

namespace exoleg::bench {
namespace {

template <class Scalar>
struct SampleT {
  Vector2<Scalar> q, qd, tau;
};

template <class Scalar>
std::vector<SampleT<Scalar>> cast_samples() {
  std::vector<SampleT<Scalar>> out;
  for (const Sample& s : samples()) {
    out.push_back({s.q.cast<Scalar>(), s.qd.cast<Scalar>(), s.tau.cast<Scalar>()});
  }
  return out;
}

// Every micro-benchmark cycles through the 64 samples and clobbers memory after each call, so
// the compiler cannot hoist the model's coefficients out of the loop: each iteration costs
// what one call from a control loop costs.
template <class Scalar, class Op>
void run_over_samples(benchmark::State& st, Op op) {
  LegModel<Scalar> m = paper_model().cast<Scalar>();
  const std::vector<SampleT<Scalar>> s = cast_samples<Scalar>();
  benchmark::DoNotOptimize(&m);
  std::size_t i = 0;
  for (auto _ : st) {
    auto r = op(m, s[i]);
    benchmark::DoNotOptimize(r);
    benchmark::ClobberMemory();
    i = next_sample(i, s.size());
  }
}

template <class Scalar>
void bm_mass_matrix(benchmark::State& st) {
  run_over_samples<Scalar>(
      st, [](const LegModel<Scalar>& m, const SampleT<Scalar>& x) { return mass_matrix(m, x.q); });
}

// The dynamics from the model's coefficients (dynamics/coefficients.hpp), built once, as
// Pinocchio's aba and MuJoCo's mj_step use their model built once; the LegModel overload, which
// recomputes the coefficients in every call, is timed beside it.
template <class Scalar, class Op>
void run_over_samples_coef(benchmark::State& st, Op op) {
  DynamicsCoefficients<Scalar> k = coefficients(paper_model().cast<Scalar>());
  const std::vector<SampleT<Scalar>> s = cast_samples<Scalar>();
  benchmark::DoNotOptimize(&k);
  std::size_t i = 0;
  for (auto _ : st) {
    auto r = op(k, s[i]);
    benchmark::DoNotOptimize(r);
    benchmark::ClobberMemory();
    i = next_sample(i, s.size());
  }
}

template <class Scalar>
void bm_forward_dynamics(benchmark::State& st) {
  run_over_samples_coef<Scalar>(
      st, [](const DynamicsCoefficients<Scalar>& k, const SampleT<Scalar>& x) {
        return forward_dynamics(k, x.q, x.qd, x.tau);
      });
}

template <class Scalar>
void bm_forward_dynamics_leg_model(benchmark::State& st) {
  run_over_samples<Scalar>(st, [](const LegModel<Scalar>& m, const SampleT<Scalar>& x) {
    return forward_dynamics(m, x.q, x.qd, x.tau);
  });
}

// The 3-link leg's forward dynamics by its closed form (dynamics/chain.hpp), the constants
// built once (coefficients(chain)), as the 2-link row's are and Pinocchio's model is
// (peer_pinocchio.cpp: pinocchio/aba3_*); the generic N-link path beside it
// (exoleg/forward_dynamics3_generic: kinematics, Newton-Euler, Cholesky).
template <bool Closed>
void bm_forward_dynamics3(benchmark::State& st) {
  const LegChain<double, 3> c = paper_leg3();
  ThreeLinkCoefficients<double> k = coefficients(c);
  const std::vector<Sample3>& s = samples3();
  benchmark::DoNotOptimize(&k);
  std::size_t i = 0;
  for (auto _ : st) {
    JointVector<double, 3> r;
    if constexpr (Closed) {
      r = forward_dynamics(k, s[i].q, s[i].qd, s[i].tau);
    } else {
      r = forward_dynamics(c, s[i].q, s[i].qd, s[i].tau);
    }
    benchmark::DoNotOptimize(r);
    benchmark::ClobberMemory();
    i = next_sample(i, s.size());
  }
}

// sin and cos of the samples' angles: exoleg::sincos (core/sincos.hpp) against the C library
// (glibc's sincos/sincosf, which picks an FMA/AVX2 variant at run time).
template <class Scalar, class F>
void run_trig(benchmark::State& st, F f) {
  const std::vector<SampleT<Scalar>> s = cast_samples<Scalar>();
  std::size_t i = 0;
  for (auto _ : st) {
    Scalar a, b;
    f(s[i].q(0), a, b);
    benchmark::DoNotOptimize(a);
    benchmark::DoNotOptimize(b);
    benchmark::ClobberMemory();
    i = next_sample(i, s.size());
  }
}
template <class Scalar>
void bm_sincos(benchmark::State& st) {
  run_trig<Scalar>(st, [](Scalar x, Scalar& a, Scalar& b) { exoleg::sincos(x, a, b); });
}
// exoleg's own float kernel (what sincos(float) is on the firmware and off glibc x86-64; on
// glibc x86-64 exoleg::sincos(float) is glibc's sincosf, kSincosFloatLibm).
void bm_sincos_own(benchmark::State& st) {
  run_trig<float>(st, [](float x, float& a, float& b) { exoleg::detail::sincos_own(x, a, b); });
}
template <class Scalar>
void bm_libm_sincos(benchmark::State& st) {
  run_trig<Scalar>(st, [](Scalar x, Scalar& a, Scalar& b) {
    using std::cos;
    using std::sin;
    a = sin(x);  // GCC merges the two into one call of sincos / sincosf
    b = cos(x);
  });
}
// Two angles: exoleg::sincos2 (the double kernel in the two lanes of an SSE2 register) against
// two exoleg::sincos calls (whether the two-lane variant pays).
template <bool kTwoLanes>
void bm_sincos2(benchmark::State& st) {
  const std::vector<SampleT<double>> s = cast_samples<double>();
  std::size_t i = 0;
  for (auto _ : st) {
    double a, b, c, d;
    if constexpr (kTwoLanes) {
      exoleg::sincos2(s[i].q(0), s[i].q(1), a, b, c, d);
    } else {
      exoleg::sincos(s[i].q(0), a, b);
      exoleg::sincos(s[i].q(1), c, d);
    }
    benchmark::DoNotOptimize(a);
    benchmark::DoNotOptimize(b);
    benchmark::DoNotOptimize(c);
    benchmark::DoNotOptimize(d);
    benchmark::ClobberMemory();
    i = next_sample(i, s.size());
  }
}

template <class Scalar>
void bm_inverse_dynamics(benchmark::State& st) {
  // qdd taken from the sample's torque, so the input is a plausible acceleration.
  run_over_samples<Scalar>(st, [](const LegModel<Scalar>& m, const SampleT<Scalar>& x) {
    return inverse_dynamics(m, x.q, x.qd, x.tau);
  });
}

template <class Scalar>
void bm_state_jacobians(benchmark::State& st) {
  run_over_samples<Scalar>(st, [](const LegModel<Scalar>& m, const SampleT<Scalar>& x) {
    return state_jacobians(m, make_state(x.q, x.qd), x.tau);
  });
}

// One RK4 step of 1 ms through DynamicsKernel (the coefficients built once; SincosTrig: four
// full evaluations, no anchored stages); the generic rk4_step over the LegModel overload of
// state_derivative (coefficients recomputed in each of the four evaluations) beside it.
template <class Scalar>
void bm_rk4_step(benchmark::State& st) {
  DynamicsKernel<Scalar> kern = DynamicsKernel<Scalar>::make(paper_model().cast<Scalar>());
  const std::vector<SampleT<Scalar>> s = cast_samples<Scalar>();
  benchmark::DoNotOptimize(&kern);
  std::size_t i = 0;
  for (auto _ : st) {
    auto r = exoleg::rk4_step(kern, make_state(s[i].q, s[i].qd), s[i].tau, Scalar(1e-3));
    benchmark::DoNotOptimize(r);
    benchmark::ClobberMemory();
    i = next_sample(i, s.size());
  }
}

// The batches (dynamics/batch.hpp, sim/batch_step.hpp) on the ISA the dispatcher chose: rows
// of kBatchRows states, the 64 samples repeated (one leg: a sweep over states), or of
// kBatchRows legs (a subject a row, heights 1.5-2.0 m and masses 50-110 kg: a population
// stepped together). The time of one iteration is the whole batch; the report divides it by
// the rows ("rows" counter) for the time per state or per leg-step.
constexpr std::size_t kBatchRows = 4096;

template <class Scalar>
struct BatchRows {
  std::vector<Scalar> q, qd, tau, x, out;
  std::vector<DynamicsCoefficients<Scalar>> legs;
  BatchRows() {
    const std::vector<Sample>& s = samples();
    for (std::size_t i = 0; i < kBatchRows; ++i) {
      const Sample& r = s[i % s.size()];
      q.insert(q.end(), {Scalar(r.q(0)), Scalar(r.q(1))});
      qd.insert(qd.end(), {Scalar(r.qd(0)), Scalar(r.qd(1))});
      tau.insert(tau.end(), {Scalar(r.tau(0)), Scalar(r.tau(1))});
      x.insert(x.end(), {Scalar(r.q(0)), Scalar(r.qd(0)), Scalar(r.q(1)), Scalar(r.qd(1))});
      const double f = double(i) / double(kBatchRows - 1);
      legs.push_back(
          coefficients(make_leg_model(Subject<double>{1.5 + 0.5 * f, 50.0 + 60.0 * (1.0 - f)}))
              .template cast<Scalar>());
    }
    out.resize(4 * kBatchRows);
  }
};

template <class Scalar>
void bm_forward_dynamics_batch(benchmark::State& st) {
  BatchRows<Scalar> b;
  const DynamicsCoefficients<Scalar> k = coefficients(paper_model().cast<Scalar>());
  for (auto _ : st) {
    forward_dynamics_batch(k, kBatchRows, b.q.data(), b.qd.data(), b.tau.data(), b.out.data());
    benchmark::DoNotOptimize(b.out.data());
    benchmark::ClobberMemory();
  }
  st.counters["rows"] = double(kBatchRows);
  st.SetItemsProcessed(static_cast<std::int64_t>(st.iterations()) *
                       static_cast<std::int64_t>(kBatchRows));
}

template <class Scalar>
void bm_rk4_step_batch(benchmark::State& st) {
  BatchRows<Scalar> b;
  for (auto _ : st) {
    rk4_step_batch(b.legs.data(), kBatchRows, b.x.data(), b.tau.data(), Scalar(1e-3), b.out.data());
    benchmark::DoNotOptimize(b.out.data());
    benchmark::ClobberMemory();
  }
  st.counters["rows"] = double(kBatchRows);
  st.SetItemsProcessed(static_cast<std::int64_t>(st.iterations()) *
                       static_cast<std::int64_t>(kBatchRows));
}

// The same batches on each ISA the machine runs, forced (the dispatcher's choice is the one
// without a suffix): what each ISA gives, for docs/benchmarks.md.
template <class Scalar, bool Rk4>
void bm_batch_on(benchmark::State& st, SimdIsa isa) {
  if (simd_force(isa)) {
    st.SkipWithError("ISA not supported by this CPU");
    return;
  }
  if constexpr (Rk4) {
    bm_rk4_step_batch<Scalar>(st);
  } else {
    bm_forward_dynamics_batch<Scalar>(st);
  }
  simd_unforce();
}

// The 3-link leg's RK4 step (sim/batch_step.hpp): kBatchRows legs (a subject a row, as above),
// each stepped alone by its kernel (sim/kernel_rk4.hpp, the kernels made before the loop) or
// all together by the batch.
template <bool Batch>
void bm_rk4_step3(benchmark::State& st) {
  std::vector<double> x, u, out(6 * kBatchRows);
  std::vector<ThreeLinkCoefficients<double>> legs;
  std::vector<ThreeLinkKernel<double>> kernels;
  const std::vector<Sample>& s = samples();
  for (std::size_t i = 0; i < kBatchRows; ++i) {
    const Sample& r = s[i % s.size()];
    x.insert(x.end(), {r.q(0) - 0.5, r.qd(0), r.q(1), r.qd(1), 0.5 * r.q(0), -r.qd(1)});
    u.insert(u.end(), {r.tau(0), r.tau(1), 0.5 * r.tau(1)});
    const double f = double(i) / double(kBatchRows - 1);
    legs.push_back(coefficients(
        try_make_leg_chain3(Subject<double>{1.5 + 0.5 * f, 50.0 + 60.0 * (1.0 - f)}).value()));
    kernels.push_back(ThreeLinkKernel<double>::make(legs.back()));
  }
  for (auto _ : st) {
    if constexpr (Batch) {
      rk4_step_batch(legs.data(), kBatchRows, x.data(), u.data(), 1e-3, out.data());
    } else {
      for (std::size_t i = 0; i < kBatchRows; ++i) {
        const JointState<double, 3> xi(x.data() + 6 * i);
        const JointVector<double, 3> ui(u.data() + 3 * i);
        Eigen::Map<JointState<double, 3>>(out.data() + 6 * i) = rk4_step(kernels[i], xi, ui, 1e-3);
      }
    }
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  st.counters["rows"] = double(kBatchRows);
}

// The identification's regressor over a log (ident/batch.hpp): the residual sum and the normal
// equations of kBatchRows samples (the 64 samples' angles and velocities, their torques as
// accelerations), the scalar regressor sample by sample against the batch; P = 7 (the default
// `exoleg identify`). The time of one iteration is the whole log; "rows" divides it.
template <bool Batch>
void bm_regressor_residual(benchmark::State& st) {
  constexpr int P = ident::kBaseParameters;
  BatchRows<double> b;
  const ident::ParameterVector<double, P> theta =
      ident::parameter_vector(base_parameters(coefficients(paper_model())));
  for (auto _ : st) {
    double r = 0;
    if constexpr (Batch) {
      r = ident::residual_sum_batch<P>(kBatchRows, 1, b.q.data(), b.qd.data(), b.tau.data(),
                                       b.tau.data(), theta);
    } else {
      for (std::size_t i = 0; i < kBatchRows; ++i) {
        const Vector2<double> q(b.q[2 * i], b.q[2 * i + 1]), qd(b.qd[2 * i], b.qd[2 * i + 1]),
            a(b.tau[2 * i], b.tau[2 * i + 1]);
        r += (a - ident::regressor<double, P>(q, qd, a) * theta).squaredNorm();
      }
    }
    benchmark::DoNotOptimize(r);
  }
  st.counters["rows"] = double(kBatchRows);
}

template <bool Batch>
void bm_normal_equations(benchmark::State& st) {
  constexpr int P = ident::kBaseParameters;
  BatchRows<double> b;
  for (auto _ : st) {
    ident::NormalEquations<double, P> ne;
    if constexpr (Batch) {
      ident::add_samples_batch<P>(ne, kBatchRows, 1, b.q.data(), b.qd.data(), b.tau.data(),
                                  b.tau.data());
    } else {
      for (std::size_t i = 0; i < kBatchRows; ++i) {
        const Vector2<double> q(b.q[2 * i], b.q[2 * i + 1]), qd(b.qd[2 * i], b.qd[2 * i + 1]),
            a(b.tau[2 * i], b.tau[2 * i + 1]);
        ne.add(ident::regressor<double, P>(q, qd, a), a);
      }
    }
    benchmark::DoNotOptimize(ne.c[0]);
  }
  st.counters["rows"] = double(kBatchRows);
}

template <class Scalar>
void bm_rk4_step_leg_model(benchmark::State& st) {
  run_over_samples<Scalar>(st, [](const LegModel<Scalar>& m, const SampleT<Scalar>& x) {
    const auto f = [&m](const Scalar& /*t*/, const State<Scalar>& s,
                        const Vector2<Scalar>& u) noexcept { return state_derivative(m, s, u); };
    return rk4_step(f, Scalar(0), make_state(x.q, x.qd), x.tau, Scalar(1e-3));
  });
}

// The release over a given duration with a given RK4 step; reports the error at t = 10 s when
// the duration is the paper's 10 s.
void bm_rk4_release(benchmark::State& st, double duration, double h) {
  const LegModel<double> m = paper_model();
  for (auto _ : st) {
    State<double> x = rk4_release(m, duration, h);
    benchmark::DoNotOptimize(x);
  }
  st.counters["steps"] = static_cast<double>(std::lround(duration / h));
  st.counters["rhs_evals"] = 4.0 * static_cast<double>(std::lround(duration / h));
  if (duration == kReleaseEnd) st.counters["error"] = release_error(rk4_release(m, duration, h));
}

// The subjects of the batch sweep: heights x masses over the adult range.
std::vector<Subject<double>> sweep_subjects() {
  const int n = options().smoke ? 4 : 16;
  std::vector<Subject<double>> out;
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      out.push_back({1.50 + 0.50 * i / (n - 1), 50.0 + 60.0 * j / (n - 1)});
    }
  }
  return out;
}

// Each subject: build and validate its model, then the 10 s release with RK4 at 1 ms. The
// subjects are split into `threads` contiguous blocks, one std::thread each. Wall time is the
// figure; the CPU time is that of the whole process (all threads), so CPU per subject shows the
// work and wall per subject what the machine delivered under its load.
void bm_batch_sweep(benchmark::State& st, int threads) {
  const std::vector<Subject<double>> subjects = sweep_subjects();
  std::vector<double> sink(subjects.size());
  auto work = [&](std::size_t begin, std::size_t end) {
    for (std::size_t k = begin; k < end; ++k) {
      const LegModel<double> m = make_leg_model(subjects[k]);
      sink[k] = rk4_release(m, kReleaseEnd, 1e-3)(0);
    }
  };
  for (auto _ : st) {
    std::vector<std::thread> pool;
    const std::size_t n = subjects.size();
    const auto t = static_cast<std::size_t>(threads);
    for (std::size_t w = 1; w < t; ++w) pool.emplace_back(work, n * w / t, n * (w + 1) / t);
    work(0, n / t);
    for (std::thread& th : pool) th.join();
    benchmark::DoNotOptimize(sink.data());
  }
  st.SetItemsProcessed(static_cast<std::int64_t>(st.iterations()) *
                       static_cast<std::int64_t>(subjects.size()));
  st.counters["subjects"] = static_cast<double>(subjects.size());
  st.counters["threads"] = threads;
}

// Profile loops: the same work as the benchmark loops above, for callgrind.
template <class Op>
void profile_over_samples(long n, Op op) {
  LegModel<double> m = paper_model();
  const std::vector<SampleT<double>> s = cast_samples<double>();
  benchmark::DoNotOptimize(&m);
  for (long k = 0; k < n; ++k) {
    auto r = op(m, s[static_cast<std::size_t>(k) % s.size()]);
    benchmark::DoNotOptimize(r);
    benchmark::ClobberMemory();
  }
}

void profile_forward_dynamics(long n) {
  DynamicsCoefficients<double> k = coefficients(paper_model());
  const std::vector<SampleT<double>> s = cast_samples<double>();
  benchmark::DoNotOptimize(&k);
  for (long j = 0; j < n; ++j) {
    const SampleT<double>& x = s[static_cast<std::size_t>(j) % s.size()];
    auto r = forward_dynamics(k, x.q, x.qd, x.tau);
    benchmark::DoNotOptimize(r);
    benchmark::ClobberMemory();
  }
}

void profile_rk4_step(long n) {
  DynamicsKernel<double> kern = DynamicsKernel<double>::make(paper_model());
  const std::vector<SampleT<double>> s = cast_samples<double>();
  benchmark::DoNotOptimize(&kern);
  for (long j = 0; j < n; ++j) {
    const SampleT<double>& x = s[static_cast<std::size_t>(j) % s.size()];
    auto r = exoleg::rk4_step(kern, make_state(x.q, x.qd), x.tau, 1e-3);
    benchmark::DoNotOptimize(r);
    benchmark::ClobberMemory();
  }
}

void profile_rk4_release(long n) {
  const LegModel<double> m = paper_model();
  for (long k = 0; k < n; ++k) {
    State<double> x = rk4_release(m, kReleaseEnd, 1e-3);
    benchmark::DoNotOptimize(x);
  }
}

}  // namespace

void register_core_benchmarks() {
  register_profile("exoleg_rk4_release_1ms", profile_rk4_release);
  register_profile("exoleg_forward_dynamics", profile_forward_dynamics);
  register_profile("exoleg_rk4_step", profile_rk4_step);
  benchmark::RegisterBenchmark("exoleg/mass_matrix/double", bm_mass_matrix<double>);
  benchmark::RegisterBenchmark("exoleg/mass_matrix/float", bm_mass_matrix<float>);
  benchmark::RegisterBenchmark("exoleg/forward_dynamics/double", bm_forward_dynamics<double>);
  benchmark::RegisterBenchmark("exoleg/forward_dynamics/float", bm_forward_dynamics<float>);
  benchmark::RegisterBenchmark("exoleg/forward_dynamics3/double", bm_forward_dynamics3<true>);
  benchmark::RegisterBenchmark("exoleg/forward_dynamics3_generic/double",
                               bm_forward_dynamics3<false>);
  benchmark::RegisterBenchmark("exoleg/inverse_dynamics/double", bm_inverse_dynamics<double>);
  benchmark::RegisterBenchmark("exoleg/inverse_dynamics/float", bm_inverse_dynamics<float>);
  benchmark::RegisterBenchmark("exoleg/state_jacobians/double", bm_state_jacobians<double>);
  benchmark::RegisterBenchmark("exoleg/state_jacobians/float", bm_state_jacobians<float>);
  benchmark::RegisterBenchmark("exoleg/rk4_step/double", bm_rk4_step<double>);
  benchmark::RegisterBenchmark("exoleg/rk4_step/float", bm_rk4_step<float>);
  benchmark::RegisterBenchmark("exoleg/forward_dynamics_batch/double",
                               bm_forward_dynamics_batch<double>);
  benchmark::RegisterBenchmark("exoleg/forward_dynamics_batch/float",
                               bm_forward_dynamics_batch<float>);
  benchmark::RegisterBenchmark("exoleg/rk4_step_batch/double", bm_rk4_step_batch<double>);
  benchmark::RegisterBenchmark("exoleg/rk4_step_batch/float", bm_rk4_step_batch<float>);
  for (SimdIsa isa : kSimdIsas) {
    if (!simd_supported(isa)) continue;
    const std::string name = to_string(isa);
    benchmark::RegisterBenchmark(("exoleg/forward_dynamics_batch_" + name + "/double").c_str(),
                                 bm_batch_on<double, false>, isa);
    benchmark::RegisterBenchmark(("exoleg/rk4_step_batch_" + name + "/double").c_str(),
                                 bm_batch_on<double, true>, isa);
  }
  benchmark::RegisterBenchmark("exoleg/rk4_step3/double", bm_rk4_step3<false>);
  benchmark::RegisterBenchmark("exoleg/rk4_step3_batch/double", bm_rk4_step3<true>);
  benchmark::RegisterBenchmark("exoleg/regressor_residual/double", bm_regressor_residual<false>);
  benchmark::RegisterBenchmark("exoleg/regressor_residual_batch/double",
                               bm_regressor_residual<true>);
  benchmark::RegisterBenchmark("exoleg/normal_equations/double", bm_normal_equations<false>);
  benchmark::RegisterBenchmark("exoleg/normal_equations_batch/double", bm_normal_equations<true>);
  benchmark::RegisterBenchmark("exoleg/forward_dynamics_leg_model/double",
                               bm_forward_dynamics_leg_model<double>);
  benchmark::RegisterBenchmark("exoleg/rk4_step_leg_model/double", bm_rk4_step_leg_model<double>);
  benchmark::RegisterBenchmark("exoleg/sincos/double", bm_sincos<double>);
  benchmark::RegisterBenchmark("exoleg/sincos/float", bm_sincos<float>);
  benchmark::RegisterBenchmark("exoleg/sincos_own/float", bm_sincos_own);
  benchmark::RegisterBenchmark("exoleg/sincos2/double", bm_sincos2<true>);
  benchmark::RegisterBenchmark("exoleg/sincos_twice/double", bm_sincos2<false>);
  benchmark::RegisterBenchmark("libm/sincos/double", bm_libm_sincos<double>);
  benchmark::RegisterBenchmark("libm/sincos/float", bm_libm_sincos<float>);

  // Work-precision of RK4 on the 10 s release: the step is the accuracy knob.
  const std::vector<double> steps =
      options().smoke ? std::vector<double>{1e-2, 1e-3}
                      : std::vector<double>{5e-2, 2e-2, 1e-2, 5e-3, 2e-3, 1e-3, 5e-4, 2e-4};
  for (double h : steps) {
    benchmark::RegisterBenchmark(("wp/exoleg_rk4/h=" + format_number(h)).c_str(), bm_rk4_release,
                                 kReleaseEnd, h)
        ->Unit(benchmark::kMicrosecond);
  }
  // Cost against simulated duration (RK4 at 1 ms).
  for (double duration : {1.0, 10.0, 100.0}) {
    if (options().smoke && duration > 10.0) continue;
    benchmark::RegisterBenchmark(("scaling/exoleg_rk4_1ms/T=" + format_number(duration)).c_str(),
                                 bm_rk4_release, duration, 1e-3)
        ->Unit(benchmark::kMicrosecond);
  }
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  for (int threads = 1; threads <= cores; threads *= 2) {
    benchmark::RegisterBenchmark(("batch/rk4_release/threads=" + std::to_string(threads)).c_str(),
                                 bm_batch_sweep, threads)
        ->MeasureProcessCPUTime()
        ->UseRealTime()
        ->Unit(benchmark::kMillisecond);
  }
}

}  // namespace exoleg::bench
