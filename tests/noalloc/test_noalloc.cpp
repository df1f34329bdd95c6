// No heap allocation in what a control loop calls: Eigen's own check (EIGEN_RUNTIME_NO_MALLOC)
// and a replaced global operator new that counts every allocation of the process.
#define EIGEN_RUNTIME_NO_MALLOC
#include <atomic>
#include <catch2/catch.hpp>
#include <cstdlib>
#include <new>

#include "exoleg/exoleg.hpp"

namespace {
std::atomic<long> g_allocations{0};
}

// GCC at -O2 inlines these and then sees free() applied to what operator new returned; that is
// exactly how a replacement pair built on malloc/free works, so the warning is a false positive.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
#endif

// Every replaceable form, so that no allocation bypasses the counter and no pointer is freed by
// a deallocator of another family (AddressSanitizer checks that).
namespace {
void* counted_alloc(std::size_t n) noexcept {
  ++g_allocations;
  return std::malloc(n == 0 ? 1 : n);
}
void* counted_alloc_aligned(std::size_t n, std::align_val_t al) noexcept {
  ++g_allocations;
  const auto a = static_cast<std::size_t>(al);
  return std::aligned_alloc(a, ((n == 0 ? 1 : n) + a - 1) / a * a);
}
}  // namespace

void* operator new(std::size_t n) {
  if (void* p = counted_alloc(n)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) {
  if (void* p = counted_alloc(n)) return p;
  throw std::bad_alloc();
}
void* operator new(std::size_t n, const std::nothrow_t&) noexcept { return counted_alloc(n); }
void* operator new[](std::size_t n, const std::nothrow_t&) noexcept { return counted_alloc(n); }
void* operator new(std::size_t n, std::align_val_t al) {
  if (void* p = counted_alloc_aligned(n, al)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n, std::align_val_t al) {
  if (void* p = counted_alloc_aligned(n, al)) return p;
  throw std::bad_alloc();
}
void* operator new(std::size_t n, std::align_val_t al, const std::nothrow_t&) noexcept {
  return counted_alloc_aligned(n, al);
}
void* operator new[](std::size_t n, std::align_val_t al, const std::nothrow_t&) noexcept {
  return counted_alloc_aligned(n, al);
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t, const std::nothrow_t&) noexcept { std::free(p); }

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
