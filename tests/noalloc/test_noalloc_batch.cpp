// No heap allocation in the batches (dynamics/batch.hpp, sim/batch_step.hpp, ident/batch.hpp) on
// any ISA this machine runs: Eigen's own check (EIGEN_RUNTIME_NO_MALLOC) and the replaced global
// operator new. Built with -O2 (tests/CMakeLists.txt), so that the AVX2 and AVX-512 code is the
// code checked.
#define EIGEN_RUNTIME_NO_MALLOC
#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

#include "exoleg/core/isa.hpp"
#include "exoleg/dynamics/batch.hpp"
#include "exoleg/ident/batch.hpp"
#include "exoleg/model/chain.hpp"
#include "exoleg/model/leg_model.hpp"
#include "exoleg/sim/batch_step.hpp"
#include "support/counting_allocator.hpp"

using namespace exoleg;

TEST_CASE("The batched dynamics and RK4 step do not allocate, on any ISA", "[noalloc][batch]") {
  const DynamicsCoefficients<double> k = coefficients(make_leg_model(Subject<double>{1.75, 75.0}));
  const DynamicsCoefficients<float> kf = k.cast<float>();
  constexpr std::size_t n = 37;  // blocks and a tail on every ISA
  std::vector<double> q(2 * n, 0.3), qd(2 * n, -0.2), tau(2 * n, 1.0), out(2 * n), e(n);
  std::vector<double> x(4 * n, 0.1), xn(4 * n);
  std::vector<float> qf(2 * n, 0.3f), outf(2 * n), xf(4 * n, 0.1f), xnf(4 * n);
  std::vector<DynamicsCoefficients<double>> legs(n, k);
  const ThreeLinkCoefficients<double> k3 =
      coefficients(try_make_leg_chain3(Subject<double>{1.75, 75.0}).value());
  std::vector<ThreeLinkCoefficients<double>> legs3(n, k3);
  std::vector<double> x3(6 * n, 0.1), u3(3 * n, 1.0), x3n(6 * n);
  for (SimdIsa isa : kSimdIsas) {
    if (!simd_supported(isa)) continue;
    REQUIRE_FALSE(simd_force(isa));
    const long before = g_allocations.load();
    Eigen::internal::set_is_malloc_allowed(false);
    forward_dynamics_batch(k, n, q.data(), qd.data(), tau.data(), out.data());
    forward_dynamics_batch(legs.data(), n, q.data(), qd.data(), tau.data(), out.data());
    inverse_dynamics_batch(k, n, q.data(), qd.data(), out.data(), tau.data());
    total_energy_batch(k, n, q.data(), qd.data(), e.data());
    rk4_step_batch(k, n, x.data(), tau.data(), 1e-3, xn.data());
    rk4_step_batch(legs.data(), n, x.data(), tau.data(), 1e-3, xn.data());
    forward_dynamics_batch(kf, n, qf.data(), qf.data(), qf.data(), outf.data());
    rk4_step_batch(kf, n, xf.data(), qf.data(), 1e-3f, xnf.data());
    rk4_step_batch(k3, n, x3.data(), u3.data(), 1e-3, x3n.data());
    rk4_integrate_batch(legs3.data(), n, x3.data(), u3.data(), 1e-3, 3L, x3n.data());
    Eigen::internal::set_is_malloc_allowed(true);
    CHECK(g_allocations.load() == before);
    CHECK(std::isfinite(out[0] + e[0] + xn[0] + double(outf[0]) + double(xnf[0]) + x3n[0]));
  }
  simd_unforce();
}

TEST_CASE("The regressor batches do not allocate, on any ISA", "[noalloc][batch]") {
  constexpr std::size_t n = 37;
  constexpr int P = ident::kArmatureCoulombParameters;
  std::vector<double> q(2 * n, 0.3), qd(2 * n, -0.2), qdd(2 * n, 4.0), tau(2 * n, 1.0);
  std::vector<double> Y(2 * P * n);
  const ident::ParameterVector<double, P> theta = ident::ParameterVector<double, P>::Ones();
  for (SimdIsa isa : kSimdIsas) {
    if (!simd_supported(isa)) continue;
    REQUIRE_FALSE(simd_force(isa));
    ident::NormalEquations<double, P> ne;
    const long before = g_allocations.load();
    Eigen::internal::set_is_malloc_allowed(false);
    ident::regressor_batch<P>(n, q.data(), qd.data(), qdd.data(), Y.data());
    ident::add_samples_batch<P>(ne, n / 2, 2, q.data(), qd.data(), qdd.data(), tau.data());
    const double r =
        ident::residual_sum_batch<P>(n, 1, q.data(), qd.data(), qdd.data(), tau.data(), theta);
    Eigen::internal::set_is_malloc_allowed(true);
    CHECK(g_allocations.load() == before);
    CHECK(std::isfinite(Y[0] + ne.A[0](0, 0) + r));
  }
  simd_unforce();
}
