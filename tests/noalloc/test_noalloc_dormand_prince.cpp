// No heap allocation in the Dormand-Prince steppers and their adaptive driver
// (sim/dormand_prince.hpp), float and double: a replaced global operator new counts every
// allocation of the process, and Eigen's own check (EIGEN_RUNTIME_NO_MALLOC) is on.
#define EIGEN_RUNTIME_NO_MALLOC
#include <atomic>
#include <catch2/catch.hpp>
#include <cmath>

#include "exoleg/sim/dormand_prince.hpp"
#include "exoleg/sim/lockstep.hpp"
#include "support/counting_allocator.hpp"
#include "support/test_support.hpp"

using namespace exoleg;

TEMPLATE_TEST_CASE("dopri5 and dop853 (steppers, driver, dense output) do not allocate",
                   "[noalloc][dopri]", float, double) {
  using S = TestType;
  const DynamicsCoefficients<S> k = coefficients(test::paper_model<S>());
  const Vector2<S> tau(S(0.5), S(-0.2));
  const auto f = [&k, &tau](S, const State<S>& x) noexcept { return state_derivative(k, x, tau); };
  S times[21];
  for (int i = 0; i <= 20; ++i) times[i] = S(0.05) * static_cast<S>(i);  // 0 .. 1 s
  State<S> last = State<S>::Zero();
  S sum = S(0);
  auto sink = [&last, &sum](S, const State<S>& x) noexcept {
    last = x;
    sum += x(0);
  };
  DormandPrinceOptions<S> o;
  o.rtol = S(1e-5);
  o.atol = S(1e-6);
  Dopri5Stepper<S, State<S>> s5;
  Dop853Stepper<S, State<S>> s8;

  const long before = g_allocations.load();
  Eigen::internal::set_is_malloc_allowed(false);
  const DormandPrinceResult<S> r5 =
      integrate_dormand_prince(s5, f, S(0), State<S>::Zero().eval(), S(1), times, 21, o, sink);
  const DormandPrinceResult<S> r8 =
      integrate_dormand_prince(s8, f, S(0), State<S>::Zero().eval(), S(1), times, 21, o, sink);
  Eigen::internal::set_is_malloc_allowed(true);
  const long after = g_allocations.load();

  CHECK(after == before);
  CHECK(r5.status == DormandPrinceStatus::complete);
  CHECK(r8.status == DormandPrinceStatus::complete);
  CHECK(r5.outputs == 21);
  CHECK(r8.outputs == 21);
  CHECK(r8.steps > 0);
  CHECK(std::isfinite(static_cast<double>(sum)));
  CHECK(std::isfinite(static_cast<double>(last.sum())));
  const State<S> x0 = State<S>::Zero();
  const S t0 = S(0);
  const S t1 = S(1);
  static_assert(noexcept(integrate_dormand_prince(s5, f, t0, x0, t1, times, 21, o, sink)),
                "noexcept for a noexcept right-hand side and sink");
}

TEMPLATE_TEST_CASE("Two dop853 runs advanced side by side do not allocate", "[noalloc][dopri]",
                   float, double) {
  using S = TestType;
  const DynamicsCoefficients<S> ka = coefficients(test::paper_model<S>());
  const DynamicsCoefficients<S> kb = coefficients(make_leg_model(Subject<S>{S(1.9), S(95)}));
  const Vector2<S> tau(S(0.5), S(-0.2));
  struct Rhs {
    const DynamicsCoefficients<S>* k;
    const Vector2<S>* tau;
    State<S> operator()(S, const State<S>& x) const noexcept {
      return state_derivative(*k, x, *tau);
    }
  };
  struct Sink {
    State<S>* last;
    void operator()(S, const State<S>& x) const noexcept { *last = x; }
  };
  S times[21];
  for (int i = 0; i <= 20; ++i) times[i] = S(0.05) * static_cast<S>(i);  // 0 .. 1 s
  State<S> last_a = State<S>::Zero();
  State<S> last_b = State<S>::Zero();
  Rhs fa{&ka, &tau};
  Rhs fb{&kb, &tau};
  Sink sa{&last_a};
  Sink sb{&last_b};
  DormandPrinceOptions<S> o;
  o.rtol = S(1e-5);
  o.atol = S(1e-6);
  using Stepper = Dop853Stepper<S, State<S>>;
  using Run = DormandPrinceRun<Stepper, S, State<S>, Rhs, Sink>;
  Stepper st_a;
  Stepper st_b;
  Run a(st_a, fa, sa, S(1), times, 21, o);
  Run b(st_b, fb, sb, S(0.5), times, 11, o);  // ends first: lane a goes on alone

  const long before = g_allocations.load();
  Eigen::internal::set_is_malloc_allowed(false);
  const State<S> x0 = State<S>::Zero();
  const bool started = a.start(S(0), x0) && b.start(S(0), x0);
  Run* runs[2] = {&a, &b};
  if (started) integrate_dormand_prince_lanes<2>(runs);
  Eigen::internal::set_is_malloc_allowed(true);
  const long after = g_allocations.load();

  CHECK(after == before);
  REQUIRE(started);
  CHECK(a.res.status == DormandPrinceStatus::complete);
  CHECK(b.res.status == DormandPrinceStatus::complete);
  CHECK(a.res.outputs == 21);
  CHECK(b.res.outputs == 11);
  CHECK(a.res.steps > b.res.steps);
  CHECK(std::isfinite(static_cast<double>(last_a.sum() + last_b.sum())));
  static_assert(noexcept(integrate_dormand_prince_lanes<2>(runs)),
                "noexcept for a noexcept right-hand side and sink");
}
