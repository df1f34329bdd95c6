// exoleg::sincos against a correctly rounded reference, in ulp of the result.
//
// Reference: for double, glibc's long double sinl/cosl (x86-64: 64-bit significand, 11 bits
// finer than double; glibc reduces by Payne-Hanek and evaluates to < 1 ulp of long double, so
// the reference is within 2^-11 = 0.0005 ulp of double of the exact value, and the measured
// error is exact to that margin). For float, double sin/cos (< 1 ulp of double = 2^-29 ulp of
// float). Float runs twice: exoleg::sincos as the library calls it (glibc's sincosf on x86-64
// with glibc) and exoleg's own kernel (detail::sincos_own, the firmware's). The bound asserted
// is exoleg::kSincosMaxUlp (2 ulp); the largest error seen is printed (`-s`) and stated in
// core/sincos.hpp.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <limits>
#include <random>
#include <string>

#include "exoleg/core/sincos.hpp"

namespace {

constexpr long double kHalfPiL = 1.570796326794896619231321691639751442L;

struct Worst {
  double ulp = 0.0;
  double x = 0.0;
  long n = 0;
};

/// |value - ref| in units of the last place of `digits`-bit binary numbers at ref.
double ulp_error(long double value, long double ref, int digits) {
  if (ref == 0.0L) return value == 0.0L ? 0.0 : std::numeric_limits<double>::infinity();
  const int e = std::ilogb(ref);
  return static_cast<double>(std::fabs(value - ref) / std::ldexp(1.0L, e - (digits - 1)));
}

/// ulp_error of a float result against a double reference.
double float_ulp_error(float value, double ref) {
  return ulp_error(static_cast<long double>(value), static_cast<long double>(ref), 24);
}

void check(double x, Worst& w) {
  double s, c;
  exoleg::sincos(x, s, c);
  const long double xl = static_cast<long double>(x);
  const double e = std::max(ulp_error(static_cast<long double>(s), std::sin(xl), 53),
                            ulp_error(static_cast<long double>(c), std::cos(xl), 53));
  ++w.n;
  if (!(e <= w.ulp)) {  // also records a NaN
    w.ulp = e;
    w.x = x;
  }
}

/// A float sin/cos under test: exoleg::sincos (what the library calls: glibc's sincosf on
/// x86-64 with glibc, exoleg's kernel elsewhere), exoleg's own kernel, detail::sincos_own
/// (tested on every host, whichever sincos(float) is), or its fused multiply-add kernel.
using FloatSincos = void (*)(float, float&, float&);
void library_float(float x, float& s, float& c) { exoleg::sincos(x, s, c); }
void own_float(float x, float& s, float& c) { exoleg::detail::sincos_own(x, s, c); }
/// The firmware's float kernel (fused multiply-adds; on this host through the C library's exact
/// software fmaf), for |x| <= kSincosReduceMaxF.
void fma_float(float x, float& s, float& c) {
  exoleg::detail::sincos_float_kernel<true>(x, s, c);
}

void check(float x, Worst& w, FloatSincos f = library_float) {
  float s, c;
  f(x, s, c);
  const double xd = static_cast<double>(x);
  const double e = std::max(float_ulp_error(s, std::sin(xd)), float_ulp_error(c, std::cos(xd)));
  ++w.n;
  if (!(e <= w.ulp)) {
    w.ulp = e;
    w.x = static_cast<double>(x);
  }
}

void report(const char* what, const Worst& w) {
  std::printf("sincos %s: max error %.4f ulp at x = %.17g over %ld arguments\n", what, w.ulp, w.x,
              w.n);
  INFO(what << ": max error " << w.ulp << " ulp at x = " << w.x);
  REQUIRE(w.ulp <= exoleg::kSincosMaxUlp);
}

/// The representable numbers nearest to k pi/2 for k = 1..kmax (and the negatives): where the
/// reduction cancels most.
template <class T, class... F>
void near_multiples(long kmax, Worst& w, F... f) {
  for (long k = 1; k <= kmax; ++k) {
    const T x = static_cast<T>(static_cast<long double>(k) * kHalfPiL);
    for (T y : {x, std::nextafter(x, T(0)), std::nextafter(x, T(1e30))}) {
      check(y, w, f...);
      check(T(-y), w, f...);
    }
  }
}

}  // namespace

TEST_CASE("The double reduction's fast two-sum gives Knuth's two-sum's bits where it is taken",
          "[sincos]") {
  using exoleg::detail::kFastTwoSumMin;
  using exoleg::detail::kP2;
  // Largest |k| for |x| <= kSincosReduceMax: |k P2| stays below the branch's threshold.
  const double kmax = std::nearbyint(exoleg::kSincosReduceMax * exoleg::detail::kTwoOverPi) + 1.0;
  REQUIRE(kmax * kP2 < kFastTwoSumMin);
  std::mt19937_64 rng(13u);
  std::uniform_int_distribution<long> k(-static_cast<long>(kmax), static_cast<long>(kmax));
  std::uniform_real_distribution<double> a(kFastTwoSumMin, 0.8);  // |x - k P1| <= pi/4 + margin
  for (int i = 0; i < 2000000; ++i) {
    const double ai = i % 2 == 0 ? a(rng) : -a(rng);
    const double bi = -(static_cast<double>(k(rng)) * kP2);
    double s1, e1, s2, e2;
    exoleg::detail::fast_two_sum(ai, bi, s1, e1);
    exoleg::detail::two_sum(ai, bi, s2, e2);
    REQUIRE(std::memcmp(&s1, &s2, sizeof s1) == 0);
    // Knuth's is exact for any a, b. An exact sum's zero error may differ in sign (+0, -0),
    // which sincos never sees: lo - k P3 is nonzero for k != 0, and for k = 0 the next
    // rl = (hi - r) + lo is +0 for either sign (sincos2's test in test_kernel_trig and the
    // ulp tests run through both branches).
    REQUIRE(e1 == e2);
  }
}

TEST_CASE("sincos double: 10^7 random arguments in [-4 pi, 4 pi] within 2 ulp", "[sincos][slow]") {
  std::mt19937_64 rng(11u);
  std::uniform_real_distribution<double> u(-4.0 * 3.141592653589793, 4.0 * 3.141592653589793);
  Worst w;
  for (int i = 0; i < 10000000; ++i) check(u(rng), w);
  report("double [-4pi, 4pi]", w);
}

TEST_CASE("sincos double: large arguments up to 1e6 rad and the closest multiples of pi/2",
          "[sincos][slow]") {
  std::mt19937_64 rng(12u);
  std::uniform_real_distribution<double> u(-1e6, 1e6);
  Worst w;
  for (int i = 0; i < 1000000; ++i) check(u(rng), w);
  // Every k pi/2 below 2^20 rad (the reduction's range), and beyond it (std:: fallback).
  near_multiples<double>(667544, w);
  for (double x : {1048576.0, std::nextafter(1048576.0, 0.0), std::nextafter(1048576.0, 2e6), 1e7,
                   1e15, 1e300, std::numeric_limits<double>::max()}) {
    check(x, w);
    check(-x, w);
  }
  // Tiny arguments around the sin x = x threshold, and small ones of every binade.
  for (double x = 0x1p-30; x < 1.0; x *= 1.0001) {
    check(x, w);
    check(-x, w);
  }
  report("double large/near k pi/2/tiny", w);
}

// Each float case runs twice: through exoleg::sincos and through exoleg's own kernel.
constexpr struct {
  const char* name;
  FloatSincos f;
} kFloatPaths[] = {{"float", library_float}, {"float own kernel", own_float}};

TEST_CASE("sincos float: 10^7 random arguments in [-4 pi, 4 pi] within 2 ulp", "[sincos][slow]") {
  for (const auto& path : kFloatPaths) {
    std::mt19937 rng(13u);
    std::uniform_real_distribution<float> u(-4.0f * 3.14159265f, 4.0f * 3.14159265f);
    Worst w;
    for (int i = 0; i < 10000000; ++i) check(u(rng), w, path.f);
    report((std::string(path.name) + " [-4pi, 4pi]").c_str(), w);
  }
}

TEST_CASE("sincos float: large arguments up to 1e6 rad and the closest multiples of pi/2",
          "[sincos][slow]") {
  for (const auto& path : kFloatPaths) {
    std::mt19937 rng(14u);
    std::uniform_real_distribution<float> u(-1e6f, 1e6f);
    std::uniform_real_distribution<float> mid(-300.0f, 300.0f);
    Worst w;
    for (int i = 0; i < 1000000; ++i) check(u(rng), w, path.f);
    for (int i = 0; i < 1000000; ++i) check(mid(rng), w, path.f);  // both sides of 256 rad
    near_multiples<float>(667544, w, path.f);
    for (float x : {256.0f, std::nextafter(256.0f, 0.0f), std::nextafter(256.0f, 1e3f), 1e7f,
                    1e30f, std::numeric_limits<float>::max()}) {
      check(x, w, path.f);
      check(-x, w, path.f);
    }
    for (float x = 0x1p-20f; x < 1.0f; x *= 1.001f) {
      check(x, w, path.f);
      check(-x, w, path.f);
    }
    report((std::string(path.name) + " large/near k pi/2/tiny").c_str(), w);
  }
}

TEST_CASE("sincos float, fused multiply-add kernel (the Cortex-M4F's): within 2 ulp", "[sincos]") {
  std::mt19937 rng(16u);
  std::uniform_real_distribution<float> u(-4.0f * 3.14159265f, 4.0f * 3.14159265f);
  std::uniform_real_distribution<float> wide(-exoleg::kSincosReduceMaxF, exoleg::kSincosReduceMaxF);
  Worst w;
  for (int i = 0; i < 4000000; ++i) check(u(rng), w, fma_float);
  for (int i = 0; i < 1000000; ++i) check(wide(rng), w, fma_float);
  for (long k = 1; k <= 163; ++k) {  // every k pi/2 inside the kernel's range, both neighbours
    float x = static_cast<float>(static_cast<long double>(k) * kHalfPiL);
    for (int j = 0; j < 64; ++j) x = std::nextafter(x, 0.0f);
    for (int j = 0; j < 129; ++j, x = std::nextafter(x, 1e30f)) {
      check(x, w, fma_float);
      check(-x, w, fma_float);
    }
  }
  for (float x = 0x1p-13f; x < 1.0f; x *= 1.001f) {
    check(x, w, fma_float);
    check(-x, w, fma_float);
  }
  report("float fma kernel", w);
}

namespace {
/// sin(+-0) = +-0, cos(+-0) = 1, NaN for infinities and NaN, sin x = x for the tiniest, and
/// never outside [-1, 1], for a sincos of T.
template <class T, class F>
void check_special_values(F sincos_fn) {
  const T inf = std::numeric_limits<T>::infinity();
  const T nan = std::numeric_limits<T>::quiet_NaN();
  T s, c;
  sincos_fn(T(0), s, c);
  CHECK(s == T(0));
  CHECK(!std::signbit(s));
  CHECK(c == T(1));
  sincos_fn(T(-0.0), s, c);
  CHECK(s == T(0));
  CHECK(std::signbit(s));  // sin(-0) = -0
  CHECK(c == T(1));
  for (T x : {inf, -inf, nan, -nan}) {
    sincos_fn(x, s, c);
    CHECK(std::isnan(s));
    CHECK(std::isnan(c));
  }
  const T tiny = std::numeric_limits<T>::denorm_min();
  sincos_fn(tiny, s, c);
  CHECK(s == tiny);
  CHECK(c == T(1));
  sincos_fn(-std::numeric_limits<T>::min(), s, c);
  CHECK(s == -std::numeric_limits<T>::min());
  // Never outside [-1, 1], also where the polynomials meet (near odd multiples of pi/4).
  std::mt19937 rng(15u);
  std::uniform_real_distribution<double> u(-1e4, 1e4);
  for (int i = 0; i < 200000; ++i) {
    sincos_fn(static_cast<T>(u(rng)), s, c);
    REQUIRE(std::fabs(s) <= T(1));
    REQUIRE(std::fabs(c) <= T(1));
  }
}
}  // namespace

TEMPLATE_TEST_CASE("sincos: exact special values", "[sincos]", float, double) {
  check_special_values<TestType>([](TestType x, TestType& s, TestType& c) {
    exoleg::sincos(x, s, c);
  });
}

TEST_CASE("sincos float, exoleg's own kernel: exact special values", "[sincos]") {
  check_special_values<float>(own_float);
}
