// No heap allocation in the Taylor series of the motion (sim/taylor.hpp: expansion, the
// expansion of two series at once, step size, evaluation), float and double, unrolled and
// generic orders: a replaced global operator new counts every allocation of the process, and
// Eigen's own check (EIGEN_RUNTIME_NO_MALLOC) is on.
#define EIGEN_RUNTIME_NO_MALLOC
#include <atomic>
#include <catch2/catch.hpp>
#include <cmath>

#include "exoleg/sim/taylor.hpp"
#include "support/counting_allocator.hpp"
#include "support/test_support.hpp"

using namespace exoleg;

TEMPLATE_TEST_CASE("Taylor series (expand, step, at) do not allocate", "[noalloc][taylor]", float,
                   double) {
  using S = TestType;
  const DynamicsCoefficients<S> k = coefficients(test::paper_model<S>());
  const Vector2<S> tau(S(0.5), S(-0.2));
  TaylorSeries<S> ts;
  State<S> x = State<S>::Zero();
  S t = S(0);

  const long before = g_allocations.load();
  Eigen::internal::set_is_malloc_allowed(false);
  for (int i = 0; i < 200; ++i) {
    const int order = i % 2 == 0 ? 12 : 13;  // unrolled and generic
    ts.expand(k, x, tau, order);
    const S h = ts.step(S(1e-5), S(1e-5), S(0.9));
    x = ts.at(h);
    t += h;
  }
  Eigen::internal::set_is_malloc_allowed(true);
  const long after = g_allocations.load();

  CHECK(after == before);
  CHECK(std::isfinite(static_cast<double>(x.norm())));
  CHECK(t > S(1));  // 200 real steps of the release
}
