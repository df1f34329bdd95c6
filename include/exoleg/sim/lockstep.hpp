// exoleg: two Dormand-Prince runs in lockstep, their steps side by side (the batch's).
//
//   integrate_dormand_prince_lanes<N>(runs)   N started runs (DormandPrinceRun) advanced
//                                              together, stage by stage (Stepper::step_lanes)
//   simulate_pair(model_a, problem_a, model_b, problem_b, Dopri5Options | Dop853Options,
//                 out_a, out_b)                two simulations at once, each as simulate() gives it
//
// Why: one evaluation of the leg's dynamics is a dependency chain (sin/cos, the 2x2 solve) that
// leaves most of a core's execution units idle; two independent runs whose stages alternate let
// the processor overlap the two chains. simulate_batch (sim/batch.hpp) runs its Dormand-Prince
// cases two at a time in each thread, because the benchmark shows it pays against one case at a
// time on the same threads (docs/benchmarks.md, "lockstep"). Contract: every lane takes exactly
// the steps, and computes exactly the bits, of its run alone (tests/batch); allocation-free
// (the simulations' trajectories aside) and noexcept when the right-hand sides and sinks are.
#pragma once

#include <cstddef>
#include <type_traits>

#include "exoleg/sim/dormand_prince.hpp"

namespace exoleg {

/// Advances N started runs (DormandPrinceRun, each start()ed and returning true) to
/// their ends. While every lane is still running, their steps are taken together
/// (Stepper::step_lanes: the processor overlaps the lanes' evaluations); once a lane has
/// ended, the others go on one attempt at a time. Every lane takes exactly the steps, and
/// computes exactly the numbers, that integrate_dormand_prince() takes and computes for it
/// alone (tests/batch). Allocation-free.
template <std::size_t N, class Run>
void integrate_dormand_prince_lanes(Run* const* runs) noexcept(Run::kNoexcept) {
  using StepperT = std::remove_reference_t<decltype(runs[0]->stepper)>;
  using FT = std::remove_reference_t<decltype(runs[0]->f)>;
  using ScalarT = decltype(runs[0]->h);
  using StateTT = decltype(runs[0]->x);
  bool live[N];
  bool all = true;
  for (std::size_t l = 0; l < N; ++l) all = (live[l] = runs[l]->prepare()) && all;
  while (all) {
    StepperT* st[N];
    FT* f[N];
    ScalarT t[N], h[N], rtol[N], atol[N], err[N];
    const StateTT* x[N];
    const StateTT* k1[N];
    for (std::size_t l = 0; l < N; ++l) {
      Run& r = *runs[l];
      st[l] = &r.stepper;
      f[l] = &r.f;
      t[l] = r.t;
      h[l] = r.h;
      rtol[l] = r.o.rtol;
      atol[l] = r.o.atol;
      x[l] = &r.x;
      k1[l] = &r.k1;
    }
    StepperT::template step_lanes<N>(st, f, t, x, k1, h, rtol, atol, err);
    for (std::size_t l = 0; l < N; ++l) {
      all = (live[l] = runs[l]->finish(err[l]) && runs[l]->prepare()) && all;
    }
  }
  for (std::size_t l = 0; l < N; ++l) {
    if (!live[l]) continue;
    if (runs[l]->step_and_finish()) {
      while (runs[l]->attempt()) {
      }
    }
  }
}

namespace detail {

/// Two simulations of the full model side by side (integrate_dormand_prince_lanes): each
/// result is the one simulate() returns for it alone.
template <class Scalar, class Stepper>
void simulate_dormand_prince_pair(const LegModel<Scalar>& model_a,
                                  const SimulationProblem<Scalar>& problem_a,
                                  const LegModel<Scalar>& model_b,
                                  const SimulationProblem<Scalar>& problem_b,
                                  const DormandPrinceOptions<Scalar>& options,
                                  Simulation<Scalar>& out_a, Simulation<Scalar>& out_b) {
  using Job = DormandPrinceJob<Scalar, Stepper, ModelDerivative<Scalar>>;
  Job a(model_a, ModelDerivative<Scalar>{coefficients(model_a)}, problem_a, options);
  Job b(model_b, ModelDerivative<Scalar>{coefficients(model_b)}, problem_b, options);
  if (a.running && b.running) {
    typename Job::Run* runs[2] = {&a.run, &b.run};
    integrate_dormand_prince_lanes<2>(runs);
    a.running = b.running = false;
  }
  a.integrate();
  b.integrate();
  out_a = a.finish();
  out_b = b.finish();
}

}  // namespace detail

/// Two simulations of the full model at once with DOPRI5 or DOP853 (each: a model and its
/// problem; the same options): their steps are taken side by side
/// (integrate_dormand_prince_lanes); out_a and out_b are, bit for bit, what simulate() returns
/// for each alone. What simulate_batch() runs two cases at a time with.
template <class Scalar, class Options, class Stepper = detail::DormandPrinceStepper<Options>>
void simulate_pair(const LegModel<Scalar>& model_a, const SimulationProblem<Scalar>& problem_a,
                   const LegModel<Scalar>& model_b, const SimulationProblem<Scalar>& problem_b,
                   const Options& options, Simulation<Scalar>& out_a, Simulation<Scalar>& out_b) {
  detail::simulate_dormand_prince_pair<Scalar, Stepper>(model_a, problem_a, model_b, problem_b,
                                                        options, out_a, out_b);
}

namespace detail {
/// Whether simulate_batch() runs the cases of `Options` two at a time (simulate_pair).
template <class Options, class = void>
inline constexpr bool kLockstepPairs = false;
template <class Options>
inline constexpr bool kLockstepPairs<Options, std::void_t<DormandPrinceStepper<Options>>> = true;
}  // namespace detail

}  // namespace exoleg
