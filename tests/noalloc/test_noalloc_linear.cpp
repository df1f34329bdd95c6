// No heap allocation in the linearization and analysis code: Eigen's own check
// (EIGEN_RUNTIME_NO_MALLOC) and a replaced global operator new that counts every allocation.
#define EIGEN_RUNTIME_NO_MALLOC
#include <atomic>
#include <catch2/catch.hpp>
#include <cstdlib>
#include <new>

#include "exoleg/exoleg.hpp"

#include "support/counting_allocator.hpp"

using namespace exoleg;

TEMPLATE_TEST_CASE("Linearization, analysis and equilibria do not allocate", "[noalloc][lin]",
                   float, double) {
  using S = TestType;
  const LegModel<S> m = make_leg_model<double>(Subject<double>{1.9, 90}).template cast<S>();
  const Vector2<S> tau(S(2), S(0.5));
  S sink = S(0);
  int ranks = 0;

  const long before = g_allocations.load();
  Eigen::internal::set_is_malloc_allowed(false);
  for (int i = 0; i < 20; ++i) {
    const StateSpace<S, 2> ss = linearize_at_rest(m);
    const StateSpace<S, 4> full = linearize<4>(m, hanging_rest<S>(), tau);
    const StateSpace<S, 2> ps = paper_style_state_space(m);
    const LinearAnalysis<S, 2> r = analyze(ss);
    const LinearAnalysis<S, 4> rf = analyze(full);
    const LinearAnalysis<S, 2> rp = analyze(ps);
    ranks += r.controllability_rank.rank + rf.observability_rank.rank + rp.input_rank[1].rank;
    sink += r.controllability_gramian.sum() + rp.modes.natural_frequency.sum();
    const Result<Equilibria<S>> eq = try_equilibria(m, tau);
    sink += eq.value().branch[0].angles.sum();
    const LinearDynamics<S> lin(ss);
    const State<S> dx0 = State<S>::Constant(S(0.01));
    const State<S> dx = rk4_step(lin, S(0), dx0, tau, S(0.001));
    sink += dx.sum() + max_ankle_torque(m, S(0));
  }
  Eigen::internal::set_is_malloc_allowed(true);
  const long after = g_allocations.load();

  CHECK(after == before);
  CHECK(ranks == 20 * 12);
  CHECK(std::isfinite(static_cast<double>(sink)));
}

TEMPLATE_TEST_CASE("The 3-link leg's Jacobians, linearization and analysis do not allocate",
                   "[noalloc][lin]", float, double) {
  using S = TestType;
  const LegChain<S, 3> c =
      try_make_leg_chain3(Subject<double>{1.75, 70.0}, ThreeLinkOptions<double>{})
          .value()
          .template cast<S>();
  const JointVector<S, 3> tau(S(1), S(2), S(0.5));
  S sink = S(0);
  int ranks = 0;
  const long before = g_allocations.load();
  Eigen::internal::set_is_malloc_allowed(false);
  for (int i = 0; i < 5; ++i) {
    const JointState<S, 3> x = chain_hanging_rest<S, 3>();
    const ChainStateJacobians<S, 3> J = chain_state_jacobians(c, x, tau);
    const StateSpace<S, 6, 3> ss = linearize<6>(c, x, tau);
    const LinearAnalysis<S, 6, 3> r = analyze(ss);
    ranks += r.pbh[0].controllable ? 1 : 0;
    sink += J.A.sum() + r.modes.natural_frequency.sum() + r.observability_gramian.sum();
  }
  Eigen::internal::set_is_malloc_allowed(true);
  const long after = g_allocations.load();
  CHECK(after == before);
  CHECK(ranks == 5);
  CHECK(std::isfinite(static_cast<double>(sink)));
}
