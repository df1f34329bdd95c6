// exoleg: many independent simulations at once, on every core (desktop API).
//
//   parallel_for(n, threads, fn)          fn(i) for i in [0, n), a static partition over
//                                         std::threads (no pool, no scheduler)
//   simulate_batch(cases, options, threads)  one simulation per case (subject, initial state,
//                                         torque), each reduced to a BatchSummary; a leg of
//                                         N = 2 joints (knee, ankle) or 3 (hip, knee, ankle)
//
// Determinism: the cases are independent (each builds its own model and integrator state,
// nothing is shared but the read-only inputs and each case's own output slot), so every
// summary is bit-identical whatever the number of threads; the partition is static
// (contiguous blocks of n / threads cases) only so that the work split is predictable.
//
// With DOPRI5 and DOP853 the cases run two at a time in each thread, cases 2j and 2j + 1
// together (simulate_pair, sim/lockstep.hpp: their steps side by side, so that the processor
// overlaps two evaluations of the dynamics), and the threads share out the pairs. With RK4 (2
// or 3 joints, double) the cases with constant torques run in groups of up to 64, every output
// interval one rk4_integrate_batch over the group (sim/batch_step.hpp: a subject a SIMD lane, the
// ISA chosen at run time), and the threads share out the groups; every other integrator (Taylor,
// CVODE) and case runs one at a time. Each summary is still the one its case gives alone: bit for
// bit, but for the RK4 lanes, which agree with simulate() to rounding (their step is the kernel's,
// with fused multiply-adds on AVX2 and AVX-512). Allocation: each case's model and simulation,
// a group's rows (desktop API).
#pragma once

#include <algorithm>
#include <cstddef>
#include <exception>
#include <string>
#include <thread>
#include <type_traits>
#include <vector>

#include "exoleg/dynamics/batch.hpp"
#include "exoleg/model/chain.hpp"
#include "exoleg/model/leg_model.hpp"
#include "exoleg/sim/batch_step.hpp"
#include "exoleg/sim/dormand_prince.hpp"
#include "exoleg/sim/lockstep.hpp"
#include "exoleg/sim/simulate.hpp"
#include "exoleg/sim/taylor.hpp"

namespace exoleg {

/// The number of threads `threads` asks for: itself, or std::thread::hardware_concurrency()
/// (at least 1) when 0.
inline unsigned batch_threads(unsigned threads) noexcept {
  if (threads > 0) return threads;
  const unsigned hw = std::thread::hardware_concurrency();
  return hw > 0 ? hw : 1U;
}

/// Calls fn(i) for every i in [0, n): block w of `threads` (0: every core) holds the indices
/// [n w / T, n (w + 1) / T), the calling thread runs block 0, T - 1 std::threads the others.
/// fn must only write what belongs to index i. The first exception thrown by fn (in block
/// order) is rethrown after every thread has joined.
template <class Fn>
void parallel_for(std::size_t n, unsigned threads, Fn&& fn) {
  const std::size_t t = std::min<std::size_t>(batch_threads(threads), n > 0 ? n : 1);
  std::vector<std::exception_ptr> errors(t);
  auto block = [&fn, &errors, n, t](std::size_t w) {
    try {
      for (std::size_t i = n * w / t; i < n * (w + 1) / t; ++i) fn(i);
    } catch (...) {
      errors[w] = std::current_exception();
    }
  };
  std::vector<std::thread> pool;
  pool.reserve(t - 1);
  for (std::size_t w = 1; w < t; ++w) pool.emplace_back(block, w);
  block(0);
  for (std::thread& th : pool) th.join();
  for (const std::exception_ptr& e : errors) {
    if (e) std::rethrow_exception(e);
  }
}

/// The subject's hardware and friction options of a leg of N joints (ModelOptions for 2,
/// ThreeLinkOptions for 3), and its checked construction: try_make_leg_model,
/// try_make_leg_chain3 (model/chain.hpp).
template <class Scalar, int N>
struct BatchLeg;
template <class Scalar>
struct BatchLeg<Scalar, 2> {
  using Options = ModelOptions<Scalar>;
  static Result<LegModel<Scalar>> make(const Subject<Scalar>& s, const Options& o) noexcept {
    return try_make_leg_model(s, o);
  }
};
template <class Scalar>
struct BatchLeg<Scalar, 3> {
  using Options = ThreeLinkOptions<Scalar>;
  static Result<LegChain<Scalar, 3>> make(const Subject<Scalar>& s, const Options& o) noexcept {
    return try_make_leg_chain3(s, o);
  }
};

/// One simulation of a batch: a subject (with the hardware and friction of `model_options`)
/// and the problem to simulate for it; N joints (2: knee and ankle, 3: hip, knee and ankle).
template <class Scalar, int N = 2>
struct BatchCase {
  Subject<Scalar> subject{};
  typename BatchLeg<Scalar, N>::Options model_options{};
  SimulationProblem<Scalar, N> problem{};
};

/// What a batch keeps of one simulation: extremes over the output grid and the end state.
template <class Scalar, int N = 2>
struct BatchSummary {
  SimulationStatus status = SimulationStatus::complete;
  std::string message;  ///< why it was rejected or failed ("" when complete)
  JointVector<Scalar, N> theta_min = JointVector<Scalar, N>::Zero();  ///< per joint [rad]
  JointVector<Scalar, N> theta_max = JointVector<Scalar, N>::Zero();  ///< per joint [rad]
  Scalar peak_speed = Scalar(0);  ///< largest |omega_i| of any joint [rad/s]
  JointState<Scalar, N> final_state = JointState<Scalar, N>::Zero();  ///< last output
  Scalar initial_energy = Scalar(0);  ///< T + V at t = 0 [J]
  Scalar final_energy = Scalar(0);    ///< T + V at the last output [J]
  Scalar t_reached = Scalar(0);       ///< [s]
  IntegratorStats stats;              ///< steps, rejected steps, rhs evaluations, ...

  [[nodiscard]] bool ok() const noexcept { return status == SimulationStatus::complete; }
};

/// Reduces one finished simulation to its summary.
template <class Scalar, int N>
BatchSummary<Scalar, N> summarize(const Simulation<Scalar, N>& sim) {
  BatchSummary<Scalar, N> s;
  s.status = sim.status;
  s.stats = sim.stats;
  s.t_reached = static_cast<Scalar>(sim.stats.t_reached);
  if (sim.status == SimulationStatus::invalid_input) s.message = to_string(sim.input_error);
#if EXOLEG_HAS_EXCEPTIONS
  if (sim.status == SimulationStatus::integrator_failure) s.message = to_string(sim.failure);
#endif
  const Trajectory<Scalar, N>& tr = sim.trajectory;
  if (tr.size() == 0) return s;
  s.theta_min = s.theta_max = angles(tr.state[0]);
  for (const JointState<Scalar, N>& x : tr.state) {
    s.theta_min = s.theta_min.cwiseMin(angles(x));
    s.theta_max = s.theta_max.cwiseMax(angles(x));
    s.peak_speed = std::max(s.peak_speed, velocities(x).cwiseAbs().maxCoeff());
  }
  s.final_state = tr.state.back();
  s.initial_energy = tr.energy.front();
  s.final_energy = tr.energy.back();
  return s;
}

namespace detail {

/// One case of a batch into its summary slot. Taylor's series are of the 2-link closed form
/// only: a 3-link case with TaylorOptions is rejected (Errc::unsupported, field "integrator").
template <class Scalar, int N, class Options>
void batch_one(const BatchCase<Scalar, N>& c, const Options& options,
               BatchSummary<Scalar, N>& out) {
  const auto model = BatchLeg<Scalar, N>::make(c.subject, c.model_options);
  if (!model.ok()) {
    out.status = SimulationStatus::invalid_input;
    out.message = to_string(model.error());
    return;
  }
  if constexpr (N != 2 && std::is_same_v<Options, TaylorOptions<Scalar>>) {
    out.status = SimulationStatus::invalid_input;
    out.message = to_string(Error{Errc::unsupported, "integrator", 0.0, 0.0, 0.0, ""});
  } else {
    out = summarize(simulate(model.value(), c.problem, options));
  }
}

/// The cases a lanes group of the RK4 batch holds at most (its rows are stepped together by
/// rk4_step_batch: enough to fill the widest ISA's lanes many times over, few enough that a
/// population splits into groups for every thread).
inline constexpr std::size_t kRk4LanesGroup = 64;

/// The coefficients of a leg of N joints that the RK4 batch steps (sim/batch_step.hpp).
template <int N>
using LanesCoefficients =
    std::conditional_t<N == 2, DynamicsCoefficients<double>, ThreeLinkCoefficients<double>>;

/// Whether case c runs in the lanes of the RK4 batch, and its coefficients: a valid leg and
/// problem, valid RK4 options and constant torques (a torque law is a function of each case's
/// own time and state: those cases run through simulate()).
template <int N>
bool rk4_lanes_case(const BatchCase<double, N>& c, const Rk4Options<double>& o,
                    LanesCoefficients<N>& k) {
  if (c.problem.torque.law) return false;
  const auto m = BatchLeg<double, N>::make(c.subject, c.model_options);
  if (!m.ok() || validate(c.problem) || validate(o, c.problem)) return false;
  k = coefficients(m.value());
  return true;
}

/// Whether two problems have the same output grid (the lanes of a group step together).
template <int N>
bool same_output_grid(const SimulationProblem<double, N>& a,
                      const SimulationProblem<double, N>& b) noexcept {
  return a.t_end == b.t_end && a.dt_out == b.dt_out && a.output_times == b.output_times;
}

/// The cases idx of one lanes group (rk4_lanes_case, one output grid) simulated together with
/// fixed-step RK4: every output interval split as simulate() splits it (rk4_substeps), its
/// steps one rk4_integrate_batch over the group's rows (the kernel's anchored step of
/// sim/kernel_rk4.hpp; the same equations as simulate()'s RK4, agreeing to rounding: tests/batch).
/// Each summary is reduced as summarize() reduces a trajectory (the energies through
/// total_energy_batch: the closed form's, which simulate()'s model gives to rounding); a case
/// whose state or energy stops being finite at an output is run again alone through simulate(),
/// for its failure as simulate() reports it.
template <int N>
void rk4_lanes_group(const std::vector<BatchCase<double, N>>& cases,
                     const std::vector<std::size_t>& idx,
                     const std::vector<LanesCoefficients<N>>& coef, const Rk4Options<double>& o,
                     std::vector<BatchSummary<double, N>>& out) {
  constexpr std::size_t kN = static_cast<std::size_t>(N);
  const std::size_t g = idx.size();
  std::vector<double> x(2 * kN * g), u(kN * g), q(kN * g), qd(kN * g), e(g);
  std::vector<LanesCoefficients<N>> legs(g);
  std::vector<char> failed(g, 0);
  for (std::size_t j = 0; j < g; ++j) {
    const SimulationProblem<double, N>& p = cases[idx[j]].problem;
    for (std::size_t c = 0; c < 2 * kN; ++c) x[2 * kN * j + c] = p.initial_state(Eigen::Index(c));
    for (std::size_t c = 0; c < kN; ++c) u[kN * j + c] = p.torque.constant(Eigen::Index(c));
    legs[j] = coef[idx[j]];
  }
  const std::vector<double> times = output_grid(cases[idx[0]].problem);
  double t = 0.0;
  long steps = 0;
  double last_step = 0.0;
  bool first = true;
  for (const double t_out : times) {
    const double interval = t_out - t;
    if (interval > 0.0) {
      double h;
      const long n = rk4_substeps(interval, o.step, h);
      rk4_integrate_batch(legs.data(), g, x.data(), u.data(), h, n, x.data());
      steps += n;
      last_step = h;
      t = t_out;
    }
    for (std::size_t j = 0; j < g; ++j) {
      for (std::size_t c = 0; c < kN; ++c) {
        q[kN * j + c] = x[2 * kN * j + 2 * c];
        qd[kN * j + c] = x[2 * kN * j + 2 * c + 1];
      }
    }
    total_energy_batch(legs.data(), g, q.data(), qd.data(), e.data());
    for (std::size_t j = 0; j < g; ++j) {
      if (failed[j]) continue;
      const JointState<double, N> xs(x.data() + 2 * kN * j);
      if (!all_finite(xs) || !std::isfinite(e[j])) {
        failed[j] = 1;
        continue;
      }
      BatchSummary<double, N>& s = out[idx[j]];
      if (first) {
        s.theta_min = s.theta_max = angles(xs);
        s.initial_energy = e[j];
      }
      s.theta_min = s.theta_min.cwiseMin(angles(xs));
      s.theta_max = s.theta_max.cwiseMax(angles(xs));
      s.peak_speed = std::max(s.peak_speed, velocities(xs).cwiseAbs().maxCoeff());
      s.final_state = xs;
      s.final_energy = e[j];
    }
    first = false;
  }
  for (std::size_t j = 0; j < g; ++j) {
    BatchSummary<double, N>& s = out[idx[j]];
    if (failed[j]) {
      s = BatchSummary<double, N>{};
      batch_one(cases[idx[j]], o, s);
      continue;
    }
    s.status = SimulationStatus::complete;
    s.t_reached = t;
    s.stats.method = "rk4";
    s.stats.steps = steps;
    s.stats.rhs_evals = 4 * steps;
    s.stats.last_step = last_step;
    s.stats.t_reached = t;
  }
}

/// simulate_batch's RK4 path for the leg of N = 2 or 3 joints in double: the cases that
/// rk4_lanes_case takes in lanes groups (consecutive cases of one output grid, at most
/// kRk4LanesGroup), every other case alone through simulate(); groups and single cases shared
/// out over the threads.
template <int N>
void rk4_lanes_batch(const std::vector<BatchCase<double, N>>& cases, const Rk4Options<double>& o,
                     unsigned threads, std::vector<BatchSummary<double, N>>& out) {
  std::vector<LanesCoefficients<N>> coef(cases.size());
  std::vector<std::vector<std::size_t>> groups;
  std::vector<std::size_t> alone;
  for (std::size_t i = 0; i < cases.size(); ++i) {
    if (!rk4_lanes_case<N>(cases[i], o, coef[i])) {
      alone.push_back(i);
      continue;
    }
    if (groups.empty() || groups.back().size() == kRk4LanesGroup ||
        !same_output_grid<N>(cases[groups.back().front()].problem, cases[i].problem)) {
      groups.emplace_back();
    }
    groups.back().push_back(i);
  }
  parallel_for(groups.size() + alone.size(), threads, [&](std::size_t w) {
    if (w < groups.size()) {
      rk4_lanes_group<N>(cases, groups[w], coef, o, out);
    } else {
      const std::size_t i = alone[w - groups.size()];
      batch_one(cases[i], o, out[i]);
    }
  });
}

}  // namespace detail

/// Simulates every case with the integrator `options` selects (Rk4Options, Dopri5Options,
/// Dop853Options, CvodeOptions: any simulate() overload; TaylorOptions for 2 joints) on
/// `threads` threads (0: every core) and returns one summary per case, in order. A case whose
/// subject or problem is invalid gets status invalid_input and the error in its message; the
/// others still run. With DOPRI5 and DOP853 and 2 joints, cases 2j and 2j + 1 run together
/// (simulate_pair). With RK4 (double, 2 or 3 joints) the cases with constant torques run in lanes
/// groups of up to kRk4LanesGroup (detail::rk4_lanes_batch: SIMD across the subjects, the ISA
/// chosen at run time), their summaries within rounding of simulate()'s (the kernel's anchored
/// step; tests/batch). Results do not depend on `threads`, and each is the summary of
/// simulate() for its case alone (bit for bit, but for the RK4 lanes).
template <class Scalar, int N, class Options>
std::vector<BatchSummary<Scalar, N>> simulate_batch(const std::vector<BatchCase<Scalar, N>>& cases,
                                                    const Options& options,
                                                    unsigned threads = 0) {
  std::vector<BatchSummary<Scalar, N>> out(cases.size());
  if constexpr (std::is_same_v<Scalar, double> && std::is_same_v<Options, Rk4Options<double>>) {
    detail::rk4_lanes_batch<N>(cases, options, threads, out);
  } else if constexpr (N == 2 && detail::kLockstepPairs<Options>) {
    const std::size_t n = cases.size();
    parallel_for((n + 1) / 2, threads, [&cases, &options, &out, n](std::size_t j) {
      const std::size_t a = 2 * j;
      const std::size_t b = a + 1;
      if (b < n) {
        const Result<LegModel<Scalar>> ma =
            try_make_leg_model(cases[a].subject, cases[a].model_options);
        const Result<LegModel<Scalar>> mb =
            try_make_leg_model(cases[b].subject, cases[b].model_options);
        if (ma.ok() && mb.ok()) {
          Simulation<Scalar> sa;
          Simulation<Scalar> sb;
          simulate_pair(ma.value(), cases[a].problem, mb.value(), cases[b].problem, options, sa,
                        sb);
          out[a] = summarize(sa);
          out[b] = summarize(sb);
          return;
        }
        detail::batch_one(cases[b], options, out[b]);
      }
      detail::batch_one(cases[a], options, out[a]);
    });
  } else {
    parallel_for(cases.size(), threads, [&cases, &options, &out](std::size_t i) {
      detail::batch_one(cases[i], options, out[i]);
    });
  }
  return out;
}

}  // namespace exoleg
