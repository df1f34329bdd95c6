// No heap allocation in what a control loop calls: Eigen's own check (EIGEN_RUNTIME_NO_MALLOC)
// and a replaced global operator new that counts every allocation of the process.
#define EIGEN_RUNTIME_NO_MALLOC
#include <atomic>
#include <catch2/catch.hpp>
#include <cstdlib>
#include <new>

#include "exoleg/dynamics/chain.hpp"
#include "exoleg/dynamics/kernel.hpp"
#include "exoleg/sim/kernel_rk4.hpp"
#include "exoleg/exoleg.hpp"

#include "support/counting_allocator.hpp"

using namespace exoleg;

TEMPLATE_TEST_CASE("Dynamics, Jacobians and RK4 do not allocate", "[noalloc]", float, double) {
  using S = TestType;
  const LegModel<S> m = make_leg_model<double>(Subject<double>{1.9, 90}).template cast<S>();
  const Vector2<S> q(S(0.3), S(-0.4));
  const Vector2<S> qd(S(1.5), S(-2));
  const Vector2<S> tau(S(3), S(-1));
  State<S> x = make_state(q, qd);
  S sink = S(0);

  const long before = g_allocations.load();
  Eigen::internal::set_is_malloc_allowed(false);
  for (int i = 0; i < 100; ++i) {
    const Vector2<S> qdd = forward_dynamics(m, q, qd, tau);
    const Vector2<S> back = inverse_dynamics(m, q, qd, qdd);
    const StateJacobians<S> J = state_jacobians(m, x, tau);
    sink += qdd.sum() + back.sum() + J.A.sum() + J.B.sum() + total_energy(m, q, qd) +
            coriolis_matrix(m, q, qd).sum();
    x = rk4_step([&m](S, const State<S>& s,
                      const Vector2<S>& u) noexcept { return state_derivative(m, s, u); },
                 S(0), x, tau, S(0.001));
    // The coefficient path: built from the model and from base parameters, then every
    // function that takes it, and the kernel's anchored step.
    const DynamicsCoefficients<S> k = coefficients(m);
    const Result<DynamicsCoefficients<S>> kb = try_make_coefficients(base_parameters(k));
    const DynamicsCoefficients<S>& kv = kb.value();
    const Vector2<S> qdd_k = forward_dynamics(kv, q, qd, tau);
    const StateJacobians<S> Jk = state_jacobians(kv, x, tau);
    sink += qdd_k.sum() + inverse_dynamics(kv, q, qd, qdd_k).sum() + Jk.A.sum() +
            total_energy(kv, q, qd) + gravity(kv, q).sum() + linearize<4>(kv, x, tau).A.sum() +
            (kb.ok() ? S(0) : S(1e30));
    const DynamicsKernel<S, FastTrig> kernel = DynamicsKernel<S, FastTrig>::make(kv);
    sink += exoleg::rk4_step(kernel, x, tau, S(0.001)).sum();
  }
  Eigen::internal::set_is_malloc_allowed(true);
  const long after = g_allocations.load();

  CHECK(after == before);
  CHECK(std::isfinite(static_cast<double>(sink)));
  CHECK(std::isfinite(static_cast<double>(x.sum())));
}

TEMPLATE_TEST_CASE("The N-link chain's dynamics and RK4 do not allocate", "[noalloc]", float,
                   double) {
  using S = TestType;
  const LegChain<S, 3> c =
      try_make_leg_chain3(Subject<double>{1.9, 90}).value().template cast<S>();
  const JointVector<S, 3> q(S(-1.2), S(0.4), S(-0.1));
  const JointVector<S, 3> qd(S(1.5), S(-2), S(0.5));
  const JointVector<S, 3> tau(S(3), S(-1), S(0.5));
  JointState<S, 3> x = make_state(q, qd);
  S sink = S(0);

  const long before = g_allocations.load();
  Eigen::internal::set_is_malloc_allowed(false);
  for (int i = 0; i < 100; ++i) {
    const JointVector<S, 3> qdd = forward_dynamics(c, q, qd, tau);
    sink += qdd.sum() + inverse_dynamics(c, q, qd, qdd).sum() + mass_matrix(c, q).sum() +
            coriolis_matrix(c, q, qd).sum() + gravity(c, q).sum() + total_energy(c, q, qd);
    x = rk4_step([&c](S, const JointState<S, 3>& s, const JointVector<S, 3>& u) noexcept {
      return state_derivative(c, s, u);
    }, S(0), x, tau, S(0.001));
  }
  Eigen::internal::set_is_malloc_allowed(true);
  const long after = g_allocations.load();

  CHECK(after == before);
  CHECK(std::isfinite(static_cast<double>(sink)));
  CHECK(std::isfinite(static_cast<double>(x.sum())));
}

TEST_CASE("The allocation counter sees an allocation (the check can fail)", "[noalloc]") {
  const long before = g_allocations.load();
  auto* p = new int(3);
  const long after = g_allocations.load();
  delete p;
  CHECK(after == before + 1);
}
