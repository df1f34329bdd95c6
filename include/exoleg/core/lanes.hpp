// exoleg: a scalar that is W doubles at once, one per leg or state, in SIMD registers: what
// the batched kernels (dynamics/batch.hpp, sim/batch_rk4.hpp) instantiate the library's own
// formulas with, so that a batch evaluates the same equations as one call, lane by lane.
//
//   Lanes<W>  W = 2 (SSE2's xmm, NEON), 4 (AVX2's ymm) or 8 (AVX-512's zmm) doubles, or 16 (two
//             registers' worth: two blocks interleaved, rk4_integrate_batch); +, -, *,
//             /, negation like a double; sqrt lane by lane; sin, cos and sincos by
//             core/sincos.hpp's one double kernel (every lane in its Cody-Waite range: one vector
//             evaluation; otherwise lane by lane through exoleg::sincos, the same bits)
//
// A Lanes<W> is a GCC/Clang vector (`vector_size`) wrapped in a class so that Eigen takes it as
// a scalar (the NumTraits below): Vector2<Lanes<4>> holds four legs' joint vectors, and
// exoleg::forward_dynamics(DynamicsCoefficients<Lanes<4>>, ...) evaluates dynamics.hpp's
// formulas for four legs in the width of one register. The code is compiled for the ISA of the
// function it is inlined into: the batch entry points carry the target attributes (avx2 / fma,
// avx512f) and flatten everything below them (dynamics/batch.hpp); compiled anywhere else (the
// baseline), a wide vector is split into the baseline's registers by the compiler.
//
// Arithmetic is IEEE double in every lane (no -ffast-math); the compiler may contract a * b + c
// into a fused multiply-add where the ISA has one (AVX2 + FMA, AVX-512), which changes the
// rounding of a result by at most an ulp of its terms: the batches' contract against the scalar
// path allows it (tests/dynamics/test_batch.cpp). Fixed size, allocation-free, noexcept.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <cstring>

#include "exoleg/core/sincos.hpp"

#if !defined(__GNUC__)
#error "exoleg/core/lanes.hpp needs GCC or Clang vector extensions"
#endif

#if defined(__GNUC__)
// A function that takes or returns a vector wider than the baseline's registers has another
// ABI when compiled with AVX than without; every such function here is inlined into the batch
// entry points (dynamics/batch.hpp), so the note is about code that is never called.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wpsabi"
#endif

namespace exoleg {

namespace detail {
// The vector types of W doubles and of W unsigned 64-bit integers (one specialization a width:
// GCC does not apply a `vector_size` that depends on a template parameter).
template <int W>
struct LaneVectors;
template <>
struct LaneVectors<2> {
  typedef double V __attribute__((vector_size(16)));
  typedef unsigned long long U __attribute__((vector_size(16)));
};
template <>
struct LaneVectors<4> {
  typedef double V __attribute__((vector_size(32)));
  typedef unsigned long long U __attribute__((vector_size(32)));
};
template <>
struct LaneVectors<8> {
  typedef double V __attribute__((vector_size(64)));
  typedef unsigned long long U __attribute__((vector_size(64)));
};
template <>
struct LaneVectors<16> {
  typedef double V __attribute__((vector_size(128)));
  typedef unsigned long long U __attribute__((vector_size(128)));
};
}  // namespace detail

template <int W>
struct Lanes;
template <int W>
void lanes_sincos(const Lanes<W>& x, Lanes<W>& s, Lanes<W>& c) noexcept;

/// W doubles handled as one scalar (see the file comment): a leg or a state per lane.
template <int W>
struct Lanes {
  static_assert(W == 2 || W == 4 || W == 8 || W == 16, "Lanes holds 2, 4, 8 or 16 doubles");
  /// The lanes as a GCC/Clang vector.
  using V = typename detail::LaneVectors<W>::V;
  /// The unsigned 64-bit integer vector of the same width (the lanes' representations).
  using U = typename detail::LaneVectors<W>::U;
  static constexpr int kWidth = W;

  /// The lanes, stored as an array: a structure of W doubles has the same ABI with and without
  /// AVX (in memory, or two SSE halves for W = 2), so that a Lanes passed or returned by value
  /// between the ISA's entry point and a function compiled for the baseline (Eigen's scalar
  /// functors where the optimizer does not inline them: -O0, -Os) means the same bits on both
  /// sides. A vector member would not: its register depends on the ISA (a segfault in Python's
  /// -Os extension, before). The arithmetic works on vec(), which an inlined caller keeps in
  /// registers.
  alignas(8 * W) double v[static_cast<std::size_t>(W)];

  Lanes() noexcept = default;
  /// `x` in every lane (implicit: the formulas write Scalar(2), Scalar(0.5), and 2 * x).
  /// At run time a broadcast of the vector: W stores of x, which a vector load then reads,
  /// stall on their forwarding where x is not a constant (3x the regressor batch's time).
  EXOLEG_SINCOS_INLINE constexpr Lanes(double x) noexcept : v{} {
    if (__builtin_is_constant_evaluated()) {
      for (int i = 0; i < W; ++i) v[i] = x;
    } else {
      set(detail::splat<V>(x));
    }
  }
  EXOLEG_SINCOS_INLINE explicit Lanes(const V& x) noexcept { set(x); }

  /// The lanes as a vector.
  [[nodiscard]] EXOLEG_SINCOS_INLINE V vec() const noexcept {
    V r;
    std::memcpy(&r, v, sizeof r);
    return r;
  }
  /// Sets the lanes from a vector.
  EXOLEG_SINCOS_INLINE void set(const V& x) noexcept { std::memcpy(v, &x, sizeof x); }

  /// Lane i [0, W).
  [[nodiscard]] EXOLEG_SINCOS_INLINE double operator[](std::size_t i) const noexcept {
    return v[i];
  }

  EXOLEG_SINCOS_INLINE friend Lanes operator+(const Lanes& a, const Lanes& b) noexcept {
    return Lanes(a.vec() + b.vec());
  }
  EXOLEG_SINCOS_INLINE friend Lanes operator-(const Lanes& a, const Lanes& b) noexcept {
    return Lanes(a.vec() - b.vec());
  }
  EXOLEG_SINCOS_INLINE friend Lanes operator*(const Lanes& a, const Lanes& b) noexcept {
    return Lanes(a.vec() * b.vec());
  }
  EXOLEG_SINCOS_INLINE friend Lanes operator/(const Lanes& a, const Lanes& b) noexcept {
    return Lanes(a.vec() / b.vec());
  }
  EXOLEG_SINCOS_INLINE friend Lanes operator-(const Lanes& a) noexcept { return Lanes(-a.vec()); }
  EXOLEG_SINCOS_INLINE Lanes& operator+=(const Lanes& b) noexcept {
    set(vec() + b.vec());
    return *this;
  }
  EXOLEG_SINCOS_INLINE Lanes& operator-=(const Lanes& b) noexcept {
    set(vec() - b.vec());
    return *this;
  }
  EXOLEG_SINCOS_INLINE Lanes& operator*=(const Lanes& b) noexcept {
    set(vec() * b.vec());
    return *this;
  }
  EXOLEG_SINCOS_INLINE Lanes& operator/=(const Lanes& b) noexcept {
    set(vec() / b.vec());
    return *this;
  }

  /// The square root of every lane, lane by lane (correctly rounded, as std::sqrt: the same
  /// bits; the regressor's smooth Coulomb sign, ident/batch.hpp).
  EXOLEG_SINCOS_INLINE friend Lanes sqrt(const Lanes& x) noexcept {
    Lanes r;
    for (int i = 0; i < W; ++i) r.v[i] = __builtin_sqrt(x.v[i]);
    return r;
  }

  /// sin x [1] of x [rad] in every lane (lanes_sincos).
  EXOLEG_SINCOS_INLINE friend Lanes sin(const Lanes& x) noexcept {
    Lanes s, c;
    lanes_sincos(x, s, c);
    return s;
  }
  /// cos x [1] of x [rad] in every lane (lanes_sincos).
  EXOLEG_SINCOS_INLINE friend Lanes cos(const Lanes& x) noexcept {
    Lanes s, c;
    lanes_sincos(x, s, c);
    return c;
  }
};

/// sin x and cos x [1] of x [rad] in every lane, each lane the bits of exoleg::sincos(double)
/// (core/sincos.hpp: the one double kernel, within 2 ulp).
template <int W>
EXOLEG_SINCOS_INLINE void lanes_sincos(const Lanes<W>& x, Lanes<W>& s, Lanes<W>& c) noexcept {
  using V = typename Lanes<W>::V;
  using U = typename Lanes<W>::U;
  // Every lane in [2^-27, kSincosReduceMax] (false for NaN), on the representation of |x|:
  // t = bits(|x|) - bits(2^-27) wraps past 2^63 below the range and exceeds the span above it
  // (NaN included), so a lane is outside when span - t borrows or t does (the top bit). Integer
  // arithmetic, not vector comparisons (core/sincos.hpp, any_abs_below: GCC would compare lane
  // by lane).
  constexpr unsigned long long kLow = 0x3e40000000000000ULL;   // 2^-27
  constexpr unsigned long long kHigh = 0x4130000000000000ULL;  // 2^20 = kSincosReduceMax
  const U t = (detail::bits_as<U>(x.v) & detail::splat<U>(~(1ULL << 63))) - detail::splat<U>(kLow);
  const U outside = (detail::splat<U>(kHigh - kLow) - t) | t;
  unsigned long long any = 0;
  for (int i = 0; i < W; ++i) any |= outside[i];
  const unsigned long long all = ~any >> 63;
  if (__builtin_expect(all != 0, 1)) {
    V sv, cv;
    detail::sincos_kernel(x.vec(), sv, cv, detail::kSincosConstants<V, U>);
    s.set(sv);
    c.set(cv);
    return;
  }
  for (int i = 0; i < W; ++i) {
    double si, ci;
    exoleg::sincos(x.v[i], si, ci);
    s.v[i] = si;
    c.v[i] = ci;
  }
}

/// Whether every lane of `a` is non-negative and at most b's (b >= 0 in every lane; false for
/// a negative or NaN lane of a): sim/kernel_rk4.hpp's test of the anchored stages, whether a
/// block's sums of squared shifts d1^2 + d2^2 are all within kAnchorMaxShift^2 (the scalar
/// overload there is a <= b). For non-negative doubles a <= b is bits(a) <= bits(b): a lane
/// fails when bits(b) - bits(a) borrows or a's sign bit is set (integer arithmetic, as
/// lanes_sincos's range test).
template <int W>
EXOLEG_SINCOS_INLINE bool all_at_most(const Lanes<W>& a, const Lanes<W>& b) noexcept {
  using U = typename Lanes<W>::U;
  const U ua = detail::bits_as<U>(a.v);
  const U fail = (detail::bits_as<U>(b.v) - ua) | ua;
  unsigned long long any = 0;
  for (int i = 0; i < W; ++i) any |= fail[i];
  return (any >> 63) == 0;
}

/// The trigonometry policy of a kernel over Lanes (dynamics/kernel.hpp's DynamicsKernel<Lanes<W>,
/// LanesTrig>): Lanes' sincos, each lane that of SincosTrig's exoleg::sincos(double); the RK4
/// step's anchored stages as SincosTrig's (sim/kernel_rk4.hpp).
struct LanesTrig {
  static constexpr bool kAnchoredSteps = true;
  template <int W>
  EXOLEG_SINCOS_INLINE static void sincos(const Lanes<W>& x, Lanes<W>& s, Lanes<W>& c) noexcept {
    lanes_sincos(x, s, c);
  }
  template <int W>
  EXOLEG_SINCOS_INLINE static void sincos2(const Lanes<W>& x1, const Lanes<W>& x2, Lanes<W>& s1,
                                           Lanes<W>& c1, Lanes<W>& s2, Lanes<W>& c2) noexcept {
    lanes_sincos(x1, s1, c1);
    lanes_sincos(x2, s2, c2);
  }
};

}  // namespace exoleg

namespace Eigen {
/// Lanes<W> as an Eigen scalar: real, signed, as cheap as a double per operation.
template <int W>
struct NumTraits<exoleg::Lanes<W>> : NumTraits<double> {
  using Real = exoleg::Lanes<W>;
  using NonInteger = exoleg::Lanes<W>;
  using Nested = exoleg::Lanes<W>;
  using Literal = exoleg::Lanes<W>;
  enum {
    IsComplex = 0,
    IsInteger = 0,
    IsSigned = 1,
    RequireInitialization = 0,
    ReadCost = 1,
    AddCost = 1,
    MulCost = 1
  };
  static Real epsilon() noexcept { return Real(NumTraits<double>::epsilon()); }
  static Real dummy_precision() noexcept { return Real(NumTraits<double>::dummy_precision()); }
  static Real highest() noexcept { return Real(NumTraits<double>::highest()); }
  static Real lowest() noexcept { return Real(NumTraits<double>::lowest()); }
};
namespace internal {
/// No alignment of Eigen's own for arrays of Lanes: each element is aligned by its type (a
/// vector of 16, 32 or 64 bytes), and Eigen's attribute, smaller than that, is an error for
/// Clang.
template <int W, int Size>
struct compute_default_alignment<exoleg::Lanes<W>, Size> {
  enum { value = 0 };
};
}  // namespace internal
}  // namespace Eigen

#if defined(__GNUC__)
#pragma GCC diagnostic pop
#endif
