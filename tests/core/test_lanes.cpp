// Lanes<W> (core/lanes.hpp), the batches' scalar: its sincos is exoleg::sincos(double) lane by
// lane, bit for bit (every lane in the kernel's range, or some lane outside it: the cold
// lanes), and all_at_most is a <= b in every lane for the anchored stages' sums of squares.
// (Compiled for the baseline: the wide vectors are split into its registers; the batches'
// ISA code is tested in tests/dynamics/test_dynamics_batch.cpp.)
#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>

#include "exoleg/core/lanes.hpp"

using namespace exoleg;

namespace {

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

template <int W>
void check_sincos_lanes() {
  std::mt19937 rng(17u);
  std::uniform_real_distribution<double> angle(-50.0, 50.0);
  const double inf = std::numeric_limits<double>::infinity();
  const double cold[] = {1e-30, 0.0, -0.0, 3e6, -inf, std::numeric_limits<double>::quiet_NaN()};
  int mismatches = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    Lanes<W> x;
    for (int i = 0; i < W; ++i) x.v[i] = angle(rng);
    // One block in four has a cold lane.
    if (trial % 4 == 0) x.v[trial % W] = cold[(trial / 4) % 6];
    Lanes<W> s, c;
    lanes_sincos(x, s, c);
    for (int i = 0; i < W; ++i) {
      double si, ci;
      exoleg::sincos(x[static_cast<std::size_t>(i)], si, ci);
      mismatches += !same_bits(s[static_cast<std::size_t>(i)], si) ||
                    !same_bits(c[static_cast<std::size_t>(i)], ci);
    }
  }
  CHECK(mismatches == 0);
}

}  // namespace

TEST_CASE("Lanes' sincos is exoleg::sincos in every lane, bit for bit", "[lanes]") {
  check_sincos_lanes<2>();
  check_sincos_lanes<4>();
  check_sincos_lanes<8>();
}

TEST_CASE("Lanes arithmetic is IEEE double lane by lane", "[lanes]") {
  Lanes<4> a, b;
  for (int i = 0; i < 4; ++i) {
    a.v[i] = 1.0 + i;
    b.v[i] = 0.1 * (i + 1);
  }
  const Lanes<4> r = (a * b + a) / b - Lanes<4>(2.0);
  for (int i = 0; i < 4; ++i) {
    const double x = 1.0 + i, y = 0.1 * (i + 1);
    CHECK(same_bits(r.v[i], (x * y + x) / y - 2.0));
  }
  CHECK(same_bits(Lanes<8>(-0.0)[5], -0.0));
}

TEST_CASE("all_at_most holds when every non-negative lane is at most the bound", "[lanes]") {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const Lanes<4> bound(1.0 / 1024.0);
  auto lanes = [](double a, double b, double c, double d) {
    Lanes<4> l;
    l.v[0] = a;
    l.v[1] = b;
    l.v[2] = c;
    l.v[3] = d;
    return l;
  };
  CHECK(all_at_most(lanes(0.0, 1e-300, 1.0 / 2048.0, 1.0 / 1024.0), bound));
  CHECK_FALSE(all_at_most(lanes(0.0, 0.0, 0.0, std::nextafter(1.0 / 1024.0, 1.0)), bound));
  CHECK_FALSE(all_at_most(lanes(0.0, nan, 0.0, 0.0), bound));
  CHECK_FALSE(all_at_most(lanes(-nan, 0.0, 0.0, 0.0), bound));
  CHECK_FALSE(all_at_most(lanes(0.0, 0.0, std::numeric_limits<double>::infinity(), 0.0), bound));
  // A negative lane fails (never a sum of squares): the stage then takes the full sincos.
  CHECK_FALSE(all_at_most(lanes(0.0, -1e-3, 0.0, 0.0), bound));
}
