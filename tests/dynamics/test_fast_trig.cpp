// FastTrig against double-precision std::sin/std::cos over the whole range.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>
#include <utility>
#include <vector>

#include "exoleg/core/constants.hpp"
#include "exoleg/dynamics/fast_trig.hpp"

namespace {

// Error budget of the float fast path against the exact value: the polynomials (the float fits
// of core/sincos.hpp) are within ~1 ulp of 1 (6e-8) on [-pi/4, pi/4] without the compensation
// terms; the rounding of r adds about as much again. 2.5e-7 is ~4 ulp(1): tight enough to catch
// a wrong coefficient or a reduction bug (which give errors of 1e-5 and more).
constexpr double kFloatTol = 2.5e-7;

/// The largest error seen and where (one REQUIRE per test case keeps 10^7 samples fast).
struct Worst {
  double error = 0.0;
  double x = 0.0;
};

template <class Scalar, class Policy = exoleg::FastTrig>
void check_against_double(Scalar x, Worst& worst) {
  Scalar s;
  Scalar c;
  Policy::sincos(x, s, c);
  const double xd = static_cast<double>(x);
  const double e = std::max(std::abs(static_cast<double>(s) - std::sin(xd)),
                            std::abs(static_cast<double>(c) - std::cos(xd)));
  if (!(e <= worst.error)) {  // also records a NaN
    worst.error = e;
    worst.x = xd;
  }
}

void require_within(const Worst& worst, double tol) {
  INFO("largest |error| " << worst.error << " at x = " << worst.x);
  REQUIRE(worst.error <= tol);
}

}  // namespace

// The Cortex-M4F's arithmetic: its fused multiply-adds are std::fma here (exact in software).
TEST_CASE("FastTrig float: a fine grid on [-2pi, 2pi] and random values up to 8192 rad",
          "[fast_trig]") {
  using P = exoleg::FastTrig;
  // 4e6 points on [-2pi, 2pi] (spacing 3e-6 rad: every quadrant boundary region is visited).
  Worst worst;
  const int n = 4000000;
  for (int i = 0; i <= n; ++i) {
    check_against_double<float, P>(
        static_cast<float>(-exoleg::kTwoPi + 2 * exoleg::kTwoPi * i / n), worst);
  }
  std::mt19937 rng(7u);
  std::uniform_real_distribution<double> wide(-exoleg::kFastTrigMaxArg, exoleg::kFastTrigMaxArg);
  for (int i = 0; i < 2000000; ++i) {
    check_against_double<float, P>(static_cast<float>(wide(rng)), worst);
  }
  // Quadrant boundaries: multiples of pi/4 and their float neighbours.
  for (int k = -10430; k <= 10430; ++k) {
    const float x = static_cast<float>(k * 0.78539816339744830962);
    check_against_double<float, P>(x, worst);
    check_against_double<float, P>(std::nextafter(x, 1e9f), worst);
    check_against_double<float, P>(std::nextafter(x, -1e9f), worst);
  }
  require_within(worst, kFloatTol);
}

TEST_CASE("FastTrig double: float accuracy (it is a float policy)", "[fast_trig]") {
  std::mt19937 rng(8u);
  std::uniform_real_distribution<double> wide(-exoleg::kFastTrigMaxArg, exoleg::kFastTrigMaxArg);
  Worst worst;
  for (int i = 0; i < 1000000; ++i) check_against_double(wide(rng), worst);
  require_within(worst, 1e-7);
}

TEST_CASE("FastTrig outside the fast range and non-finite: exactly std", "[fast_trig]") {
  const float inf = std::numeric_limits<float>::infinity();
  for (float x : {8192.5f, -8192.5f, 1e5f, -3e7f, 1e30f, std::numeric_limits<float>::max()}) {
    float s;
    float c;
    exoleg::FastTrig::sincos(x, s, c);
    REQUIRE(s == std::sin(x));
    REQUIRE(c == std::cos(x));
  }
  for (float x : {inf, -inf, std::numeric_limits<float>::quiet_NaN()}) {
    float s = 0.0f;
    float c = 0.0f;
    exoleg::FastTrig::sincos(x, s, c);
    REQUIRE(std::isnan(s));
    REQUIRE(std::isnan(c));
  }
}

TEST_CASE("FastTrig: sin^2 + cos^2 = 1 and odd/even symmetry", "[fast_trig]") {
  std::mt19937 rng(9u);
  std::uniform_real_distribution<float> d(-100.0f, 100.0f);
  for (int i = 0; i < 100000; ++i) {
    const float x = d(rng);
    float s;
    float c;
    float sn;
    float cn;
    exoleg::FastTrig::sincos(x, s, c);
    exoleg::FastTrig::sincos(-x, sn, cn);
    REQUIRE(std::abs(s * s + c * c - 1.0f) <= 5e-7f);
    REQUIRE(sn == -s);
    REQUIRE(cn == c);
  }
}

TEMPLATE_TEST_CASE("FastTrig::sincos2 is two FastTrig::sincos, bit for bit", "[fast_trig]", float,
                   double) {
  // The pair shares its constants' loads and one range check; it must not change a bit, inside
  // the range, across its edge (|x1| + |x2| > 8192: each angle alone) and for non-finite ones.
  using S = TestType;
  const S inf = std::numeric_limits<S>::infinity();
  const S nan = std::numeric_limits<S>::quiet_NaN();
  std::mt19937 rng(21u);
  std::uniform_real_distribution<double> small(-10.0, 10.0);
  std::uniform_real_distribution<double> large(-9000.0, 9000.0);
  std::vector<std::pair<S, S>> pairs = {{S(0), S(-0.0)}, {S(8000), S(100)}, {S(5000), S(-4000)},
                                        {S(1e5), S(0.5)}, {S(0.5), nan},   {inf, S(1)},
                                        {-inf, nan}};
  for (int i = 0; i < 200000; ++i) {
    auto& d = i % 4 == 0 ? large : small;
    pairs.emplace_back(static_cast<S>(d(rng)), static_cast<S>(d(rng)));
  }
  const auto same = [](S a, S b) {
    return std::memcmp(&a, &b, sizeof a) == 0 || (std::isnan(a) && std::isnan(b));
  };
  for (const auto& [x1, x2] : pairs) {
    S s1, c1, s2, c2, t1, d1, t2, d2;
    exoleg::FastTrig::sincos2(x1, x2, s1, c1, s2, c2);
    exoleg::FastTrig::sincos(x1, t1, d1);
    exoleg::FastTrig::sincos(x2, t2, d2);
    INFO("x1 = " << x1 << ", x2 = " << x2);
    REQUIRE(same(s1, t1));
    REQUIRE(same(c1, d1));
    REQUIRE(same(s2, t2));
    REQUIRE(same(c2, d2));
  }
}
