// exoleg: the dynamics of many states, or of many legs, at once: the lanes of SIMD registers
// hold one state (and its leg) each, and the ISA is chosen at run time (core/isa.hpp).
//
//   forward_dynamics_batch(k, n, q, qd, tau, qdd)     qdd_i = M^-1 (tau - c - G - B qd)
//   inverse_dynamics_batch(k, n, q, qd, qdd, tau)     tau_i = M qdd + c + G + B qd
//   total_energy_batch(k, n, q, qd, energy)           E_i = T + V
//   forward/inverse_dynamics_batch(k3, ...)           the 3-link leg's (ThreeLinkCoefficients,
//   total_energy_batch(k3, ...)                       dynamics/chain.hpp), rows of 3
//   (sim/batch_step.hpp: rk4_step_batch, the RK4 step of each row, 2 and 3 links, on the same
//   machinery)
//
// `k` is one leg's coefficients (every row that leg: a sweep over states) or a pointer to n of
// them (row i the leg k[i]: a population, each lane its own subject). The arrays are rows of
// interleaved numbers (array of structures, the layout of std::vector<Vector2<Scalar>>, of
// NumPy's (n, 2) and of a log): q, qd, tau, qdd hold 2 numbers a row [rad], [rad/s], [N m],
// [rad/s^2], x and x_next 4 ([t1, w1, t2, w2] [rad, rad/s]), u 2 [N m], energy 1 [J]; an
// output may be the array of an input (each block of rows is read before it is written). The
// kernels load a block of W rows, turn it into W lanes by shuffles in registers (W = 2, 4, 8
// doubles: simd_lanes(simd_isa())), evaluate, and store it back; the last n mod W rows go
// through a padded block. Measured against the same kernel reading a structure of arrays (one
// array a number, no shuffles; docs/benchmarks.md, "Batches"): the rows cost 2-10 % more, so
// the one layout is the users' own.
//
// The equations are the library's own, not a copy: each block evaluates DynamicsKernel's
// forward dynamics (dynamics/kernel.hpp: dynamics.hpp's mass_matrix_cos, bias_torque and
// Cramer's rule), dynamics.hpp's inverse_dynamics and total_energy and kernel_rk4.hpp's RK4 step
// with the scalar Lanes<W> (core/lanes.hpp), whose sincos is core/sincos.hpp's double kernel
// lane by lane. Accuracy against the scalar double functions: every output within 2 ulp of
// theirs or 1e-15 of its scale (the fused multiply-adds of AVX2 and AVX-512 round differently;
// tests/dynamics/test_batch.cpp checks every ISA the machine runs, each forced). float rows are
// evaluated in double lanes and rounded once at the store: within half an ulp of the double
// result, i.e. closer to the exact value than the scalar float functions (tested against them
// at their own accuracy).
//
// The ISA's code: each entry point (detail::run_avx2 ...) carries its target attribute and
// flattens what it calls, and the block bodies are always inlined into it (EXOLEG_BLOCK_INLINE),
// so that an optimized build has the whole evaluation in that ISA's instructions. What an entry
// point still calls out of line (an unoptimized or size-optimized build: -O0, or -Os in
// Python's extension) is compiled for the baseline; it agrees with the entry point on the
// ABI because a Lanes is an array of doubles, whose ABI is the same for every ISA
// (core/lanes.hpp), so it computes the same numbers, only slower. tests/dynamics runs the
// batches at -O2, tests/batch (simulate_batch's RK4 lanes) at the build's -O0.
//
// Allocation-free and noexcept (tests/dynamics/test_batch.cpp counts allocations). Rows of any
// values are evaluated as the scalar functions evaluate them (NaN in, NaN out); validating
// inputs is the caller's (the Python layer checks finiteness before the call).
#pragma once

#include <cstddef>
#include <cstring>
#include <type_traits>
#include <utility>

#include "exoleg/core/isa.hpp"
#include "exoleg/core/lanes.hpp"
#include "exoleg/dynamics/dynamics.hpp"
#include "exoleg/dynamics/kernel.hpp"

#if defined(__GNUC__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wpsabi"
#endif

/// A batch's block body (a lambda) inlined into its ISA's entry point before anything else:
/// GCC's flatten alone leaves a lambda it meets through a template call out of line (and
/// everything inside it then compiled for the baseline, twice the instructions).
#define EXOLEG_BLOCK_INLINE __attribute__((always_inline))

namespace exoleg {
namespace detail {

/// f(a.c, b.c) for each coefficient c of a leg (the 2-link's and the 3-link's): how the
/// batches gather legs into lanes.
template <class A, class B, class F>
EXOLEG_SINCOS_INLINE void for_each_coefficient(DynamicsCoefficients<A>& a,
                                               const DynamicsCoefficients<B>& b, F&& f) noexcept {
  f(a.k1, b.k1);
  f(a.k2, b.k2);
  f(a.k3, b.k3);
  f(a.k4, b.k4);
  f(a.k5, b.k5);
  f(a.h, b.h);
  f(a.g1, b.g1);
  f(a.g2, b.g2);
  f(a.b1, b.b1);
  f(a.b2, b.b2);
}
template <class A, class B, class F>
EXOLEG_SINCOS_INLINE void for_each_coefficient(ThreeLinkCoefficients<A>& a,
                                               const ThreeLinkCoefficients<B>& b, F&& f) noexcept {
  f(a.K1, b.K1);
  f(a.K2, b.K2);
  f(a.K3, b.K3);
  f(a.h2, b.h2);
  f(a.h3, b.h3);
  f(a.h23, b.h23);
  f(a.g1, b.g1);
  f(a.g2, b.g2);
  f(a.g3, b.g3);
  for (Eigen::Index j = 0; j < 3; ++j) f(a.b(j), b.b(j));
  f(a.A1, b.A1);
  f(a.A2, b.A2);
  f(a.A3, b.A3);
  f(a.inv_A1, b.inv_A1);
}

/// The rows' coefficients (Coef: DynamicsCoefficients or ThreeLinkCoefficients): one leg for
/// all (PerLeg false) or one a row.
template <template <class> class Coef, class Scalar, bool PerLeg>
struct BatchLegs {
  const Coef<Scalar>* k;

  /// The coefficients of rows [i0, i0 + W) in lanes (row i0 + count - 1 in the lanes past
  /// `count`, a padded block's; one leg: the same in every lane).
  template <int W>
  EXOLEG_SINCOS_INLINE Coef<Lanes<W>> lanes(std::size_t i0, std::size_t count) const noexcept {
    using L = Lanes<W>;
    Coef<L> out{};
    for (int j = 0; j < W; ++j) {
      const std::size_t r =
          static_cast<std::size_t>(j) < count ? i0 + static_cast<std::size_t>(j) : i0 + count - 1;
      const Coef<Scalar>& c = PerLeg ? k[r] : *k;
      for_each_coefficient(
          out, c, [j](L& o, const Scalar& x) noexcept { o.v[j] = static_cast<double>(x); });
    }
    return out;
  }
};

/// Lanes i of the even (odd) entries of a ++ b: deinterleaves two vectors of pairs.
template <class V, std::size_t... I>
EXOLEG_SINCOS_INLINE V even_of(const V& a, const V& b,
                               std::index_sequence<I...> /*lanes*/) noexcept {
  return __builtin_shufflevector(a, b, (2 * I)...);
}
template <class V, std::size_t... I>
EXOLEG_SINCOS_INLINE V odd_of(const V& a, const V& b,
                              std::index_sequence<I...> /*lanes*/) noexcept {
  return __builtin_shufflevector(a, b, (2 * I + 1)...);
}
/// The first (second) half of the interleaving a0 b0 a1 b1 ... of two vectors of W lanes.
template <class V, std::size_t W, std::size_t... I>
EXOLEG_SINCOS_INLINE V interleave_lo(const V& a, const V& b, std::index_sequence<I...>) noexcept {
  return __builtin_shufflevector(a, b, ((I % 2) * W + I / 2)...);
}
template <class V, std::size_t W, std::size_t... I>
EXOLEG_SINCOS_INLINE V interleave_hi(const V& a, const V& b, std::index_sequence<I...>) noexcept {
  return __builtin_shufflevector(a, b, ((I % 2) * W + W / 2 + I / 2)...);
}

/// The S numbers of each of W rows (row-major) as S vectors of lanes: S contiguous loads, then
/// shuffles (double, S = 1, 2, 4); element by element otherwise (float, with a conversion, and
/// the 3-link leg's rows of 3 and 6).
template <int W, int S, class Scalar>
EXOLEG_SINCOS_INLINE void load_rows(const Scalar* p,
                                    Lanes<W> (&out)[static_cast<std::size_t>(S)]) noexcept {
  using V = typename Lanes<W>::V;
  if constexpr (std::is_same_v<Scalar, double> && (S == 1 || S == 2 || S == 4)) {
    V v[static_cast<std::size_t>(S)];
    // One unaligned load a vector (a single memcpy of the S vectors becomes 16-byte copies
    // through the stack, whose wide reloads then miss the store forwarding).
    for (int j = 0; j < S; ++j) std::memcpy(&v[j], p + j * W, sizeof(V));
    constexpr auto lanes = std::make_index_sequence<static_cast<std::size_t>(W)>{};
    if constexpr (S == 1) {
      out[0].set(v[0]);
    } else if constexpr (S == 2) {
      out[0].set(even_of(v[0], v[1], lanes));
      out[1].set(odd_of(v[0], v[1], lanes));
    } else {
      static_assert(S == 4, "rows of 1, 2 or 4 numbers");
      const V e01 = even_of(v[0], v[1], lanes);
      const V o01 = odd_of(v[0], v[1], lanes);
      const V e23 = even_of(v[2], v[3], lanes);
      const V o23 = odd_of(v[2], v[3], lanes);
      out[0].set(even_of(e01, e23, lanes));
      out[2].set(odd_of(e01, e23, lanes));
      out[1].set(even_of(o01, o23, lanes));
      out[3].set(odd_of(o01, o23, lanes));
    }
  } else {
    for (int c = 0; c < S; ++c) {
      for (int i = 0; i < W; ++i) out[c].v[i] = static_cast<double>(p[i * S + c]);
    }
  }
}

/// The inverse of load_rows: S vectors of W lanes into W rows of S numbers (float: each lane
/// rounded once).
template <int W, int S, class Scalar>
EXOLEG_SINCOS_INLINE void store_rows(const Lanes<W> (&in)[static_cast<std::size_t>(S)],
                                     Scalar* p) noexcept {
  using V = typename Lanes<W>::V;
  if constexpr (std::is_same_v<Scalar, double> && (S == 1 || S == 2 || S == 4)) {
    constexpr auto lanes = std::make_index_sequence<static_cast<std::size_t>(W)>{};
    constexpr std::size_t kW = static_cast<std::size_t>(W);
    V v[static_cast<std::size_t>(S)];
    if constexpr (S == 1) {
      v[0] = in[0].vec();
    } else if constexpr (S == 2) {
      v[0] = interleave_lo<V, kW>(in[0].vec(), in[1].vec(), lanes);
      v[1] = interleave_hi<V, kW>(in[0].vec(), in[1].vec(), lanes);
    } else {
      static_assert(S == 4, "rows of 1, 2 or 4 numbers");
      // The inverse of load_rows' two levels: (c0, c2) -> e01, e23; (c1, c3) -> o01, o23.
      const V e01 = interleave_lo<V, kW>(in[0].vec(), in[2].vec(), lanes);
      const V e23 = interleave_hi<V, kW>(in[0].vec(), in[2].vec(), lanes);
      const V o01 = interleave_lo<V, kW>(in[1].vec(), in[3].vec(), lanes);
      const V o23 = interleave_hi<V, kW>(in[1].vec(), in[3].vec(), lanes);
      v[0] = interleave_lo<V, kW>(e01, o01, lanes);
      v[1] = interleave_hi<V, kW>(e01, o01, lanes);
      v[2] = interleave_lo<V, kW>(e23, o23, lanes);
      v[3] = interleave_hi<V, kW>(e23, o23, lanes);
    }
    for (int j = 0; j < S; ++j) std::memcpy(p + j * W, &v[j], sizeof(V));
  } else {
    for (int c = 0; c < S; ++c) {
      for (int i = 0; i < W; ++i) p[i * S + c] = static_cast<Scalar>(in[c].v[i]);
    }
  }
}

/// Rows [i0, i0 + count) of an array of S numbers a row into a padded block of W rows (the
/// rows past `count` copies of the last).
template <int W, int S, class Scalar>
EXOLEG_SINCOS_INLINE void pad_rows(const Scalar* p, std::size_t count,
                                   Scalar (&block)[static_cast<std::size_t>(W * S)]) noexcept {
  constexpr std::size_t kS = static_cast<std::size_t>(S);
  for (std::size_t i = 0; i < static_cast<std::size_t>(W); ++i) {
    const std::size_t r = i < count ? i : count - 1;
    for (std::size_t c = 0; c < kS; ++c) block[i * kS + c] = p[r * kS + c];
  }
}

/// The one loop of every batch: f(legs, i0, count, load, store) for each block of W rows,
/// where load<S>(array) gives a block's lanes of an input of S numbers a row and
/// store<S>(lanes, array) writes an output's. Full blocks read and write the arrays in place,
/// the last one (n mod W rows) a padded copy.
template <int W, class F>
EXOLEG_SINCOS_INLINE void for_each_block(std::size_t n, F&& f) noexcept {
  const std::size_t kW = static_cast<std::size_t>(W);
  std::size_t i0 = 0;
  for (; i0 + kW <= n; i0 += kW) {
    f(i0, kW);
  }
  if (i0 < n) f(i0, n - i0);
}

/// A block's input of S numbers a row: its lanes (in place for a full block, through a padded
/// copy for the last).
template <int W, int S, class Scalar>
EXOLEG_SINCOS_INLINE void load_block(const Scalar* a, std::size_t i0, std::size_t count,
                                     Lanes<W> (&out)[static_cast<std::size_t>(S)]) noexcept {
  const Scalar* p = a + i0 * static_cast<std::size_t>(S);
  if (count == static_cast<std::size_t>(W)) {
    load_rows<W, S>(p, out);
  } else {
    Scalar block[static_cast<std::size_t>(W * S)];
    pad_rows<W, S>(p, count, block);
    load_rows<W, S>(block, out);
  }
}
/// A block's output of S numbers a row (the first `count` rows of the lanes).
template <int W, int S, class Scalar>
EXOLEG_SINCOS_INLINE void store_block(const Lanes<W> (&in)[static_cast<std::size_t>(S)], Scalar* a,
                                      std::size_t i0, std::size_t count) noexcept {
  Scalar* p = a + i0 * static_cast<std::size_t>(S);
  if (count == static_cast<std::size_t>(W)) {
    store_rows<W, S>(in, p);
  } else {
    Scalar block[static_cast<std::size_t>(W * S)];
    store_rows<W, S>(in, block);
    for (std::size_t i = 0; i < count * static_cast<std::size_t>(S); ++i) p[i] = block[i];
  }
}

/// The lanes of N inputs as a joint vector.
template <int W, int N>
EXOLEG_SINCOS_INLINE JointVector<Lanes<W>, N> vector_of(
    const Lanes<W> (&a)[static_cast<std::size_t>(N)]) noexcept {
  JointVector<Lanes<W>, N> v;
  for (int i = 0; i < N; ++i) v(i) = a[i];
  return v;
}

/// The trigonometry of a block's angles q that M and the bias need: the 2-link kernel's or the
/// 3-link kernel's (dynamics/kernel.hpp), one sincos per angle.
template <class L>
EXOLEG_SINCOS_INLINE JointTrig<L> joint_trig_lanes(const DynamicsCoefficients<L>& /*leg*/,
                                                   const Vector2<L>& q) noexcept {
  using K = DynamicsKernel<L, LanesTrig>;
  return K::joint_trig_of(K::trig_of(q));
}
template <class L>
EXOLEG_SINCOS_INLINE ThreeLinkTrig<L> joint_trig_lanes(const ThreeLinkCoefficients<L>& /*leg*/,
                                                       const JointVector<L, 3>& q) noexcept {
  using K = ThreeLinkKernel<L, LanesTrig>;
  return K::joint_trig_of(K::trig_of(q));
}

// What a dynamics batch evaluates on a block: `prepare` makes what the evaluation takes from a
// block's coefficients (once for one leg), `apply` evaluates it on the lanes of the inputs.
/// qdd = forward dynamics (the kernels of dynamics/kernel.hpp: 2 or 3 links).
struct ForwardDynamicsEval {
  static constexpr int kInputs = 3;  // q, qd, tau
  static constexpr bool kScalarOutput = false;
  template <class L>
  EXOLEG_SINCOS_INLINE static DynamicsKernel<L, LanesTrig> prepare(
      const DynamicsCoefficients<L>& k) noexcept {
    return DynamicsKernel<L, LanesTrig>::make(k);
  }
  template <class L>
  EXOLEG_SINCOS_INLINE static ThreeLinkKernel<L, LanesTrig> prepare(
      const ThreeLinkCoefficients<L>& k) noexcept {
    return ThreeLinkKernel<L, LanesTrig>::make(k);
  }
  template <class Kernel, class V>
  EXOLEG_SINCOS_INLINE static V apply(const Kernel& kernel, const V& q, const V& qd,
                                      const V& tau) noexcept {
    return kernel.forward_dynamics(Kernel::trig_of(q), qd, tau);
  }
};
/// tau = inverse dynamics (dynamics.hpp's and dynamics/chain.hpp's inverse_dynamics).
struct InverseDynamicsEval {
  static constexpr int kInputs = 3;  // q, qd, qdd
  static constexpr bool kScalarOutput = false;
  template <class K>
  EXOLEG_SINCOS_INLINE static const K& prepare(const K& k) noexcept {
    return k;
  }
  template <class K, class V>
  EXOLEG_SINCOS_INLINE static V apply(const K& k, const V& q, const V& qd, const V& qdd) noexcept {
    return V(exoleg::inverse_dynamics(k, joint_trig_lanes(k, q), qd, qdd));
  }
};
/// T + V (dynamics.hpp's total_energy; the 3-link leg's closed form of dynamics/chain.hpp,
/// from the 3-link kernel's trigonometry).
struct TotalEnergyEval {
  static constexpr int kInputs = 2;  // q, qd
  static constexpr bool kScalarOutput = true;
  template <class K>
  EXOLEG_SINCOS_INLINE static const K& prepare(const K& k) noexcept {
    return k;
  }
  template <class L>
  EXOLEG_SINCOS_INLINE static L apply(const DynamicsCoefficients<L>& k, const Vector2<L>& q,
                                      const Vector2<L>& qd, const Vector2<L>& /*unused*/) noexcept {
    return exoleg::total_energy(k, q, qd);
  }
  template <class L>
  EXOLEG_SINCOS_INLINE static L apply(const ThreeLinkCoefficients<L>& k, const JointVector<L, 3>& q,
                                      const JointVector<L, 3>& qd,
                                      const JointVector<L, 3>& /*unused*/) noexcept {
    const auto a = ThreeLinkKernel<L, LanesTrig>::trig_of(q);
    return detail::three_link_energy_from(k, a.s1, a.c1, a.s2, a.c2, a.s3, a.c3, qd);
  }
};

/// The one skeleton of the dynamics batches: each block's lanes of Eval's inputs (rows of N
/// numbers), the block's coefficients (one leg: prepared once), Eval's result stored (rows of
/// N numbers, or of one).
template <template <class> class Coef, class Scalar, bool PerLeg, int N, class Eval>
struct DynamicsRows {
  BatchLegs<Coef, Scalar, PerLeg> legs;
  std::size_t n;
  const Scalar* in[3];  ///< the inputs (the last null for two)
  Scalar* out;

  template <int W>
  EXOLEG_SINCOS_INLINE void run() const noexcept {
    using L = Lanes<W>;
    constexpr int kOut = Eval::kScalarOutput ? 1 : N;
    const auto one_leg = Eval::prepare(legs.template lanes<W>(0, 1));
    for_each_block<W>(n, [&](std::size_t i0, std::size_t count) EXOLEG_BLOCK_INLINE {
      L a[static_cast<std::size_t>(N)], b[static_cast<std::size_t>(N)],
          c[static_cast<std::size_t>(N)];
      load_block<W, N>(in[0], i0, count, a);
      load_block<W, N>(in[1], i0, count, b);
      if constexpr (Eval::kInputs == 3) {
        load_block<W, N>(in[2], i0, count, c);
      } else {
        for (int i = 0; i < N; ++i) c[i] = L(0.0);  // unused by a two-input evaluation
      }
      const JointVector<L, N> va = vector_of<W, N>(a), vb = vector_of<W, N>(b),
                              vc = vector_of<W, N>(c);
      L r[static_cast<std::size_t>(kOut)];
      if constexpr (PerLeg) {
        const Coef<L> k = legs.template lanes<W>(i0, count);
        store_result(Eval::apply(Eval::prepare(k), va, vb, vc), r);
      } else {
        store_result(Eval::apply(one_leg, va, vb, vc), r);
      }
      store_block<W, kOut>(r, out, i0, count);
    });
  }

 private:
  template <class L>
  EXOLEG_SINCOS_INLINE static void store_result(const L& e, L (&r)[1]) noexcept {
    r[0] = e;
  }
  template <class L>
  EXOLEG_SINCOS_INLINE static void store_result(const JointVector<L, N>& x,
                                                L (&r)[static_cast<std::size_t>(N)]) noexcept {
    for (int i = 0; i < N; ++i) r[i] = x(i);
  }
};

// The entry points of each ISA: the code of `op.run<W>()` compiled for it, every call below
// inlined (flatten), so that the Lanes arithmetic becomes that ISA's instructions.
template <class Op>
EXOLEG_FLATTEN void run_baseline(const Op& op) noexcept {
  op.template run<2>();
}
#if defined(__x86_64__) && defined(__GNUC__)
template <class Op>
__attribute__((target("avx2,fma"), flatten)) void run_avx2(const Op& op) noexcept {
  op.template run<4>();
}
template <class Op>
__attribute__((target("avx512f,avx512dq,avx2,fma"), flatten)) void run_avx512(
    const Op& op) noexcept {
  op.template run<8>();
}
#endif

/// Runs `op` on simd_isa()'s entry point.
template <class Op>
void run_batch(const Op& op) noexcept {
  if (op.n == 0) return;
#if defined(__x86_64__) && defined(__GNUC__)
  switch (simd_isa()) {
    case SimdIsa::avx512:
      run_avx512(op);
      return;
    case SimdIsa::avx2:
      run_avx2(op);
      return;
    case SimdIsa::baseline:
      break;
  }
#endif
  run_baseline(op);
}

}  // namespace detail

/// qdd of n rows [rad/s^2] of one leg: qdd_i = M(q_i)^-1 (tau_i - c - G - B qd_i), rows of 2
/// (q [rad], qd [rad/s], tau [N m]); see the file comment.
template <class Scalar>
void forward_dynamics_batch(const DynamicsCoefficients<Scalar>& k, std::size_t n, const Scalar* q,
                            const Scalar* qd, const Scalar* tau, Scalar* qdd) noexcept {
  detail::run_batch(
      detail::DynamicsRows<DynamicsCoefficients, Scalar, false, 2, detail::ForwardDynamicsEval>{
          {&k}, n, {q, qd, tau}, qdd});
}
/// forward_dynamics_batch with row i of leg k[i] (n coefficients: a population).
template <class Scalar>
void forward_dynamics_batch(const DynamicsCoefficients<Scalar>* k, std::size_t n, const Scalar* q,
                            const Scalar* qd, const Scalar* tau, Scalar* qdd) noexcept {
  detail::run_batch(
      detail::DynamicsRows<DynamicsCoefficients, Scalar, true, 2, detail::ForwardDynamicsEval>{
          {k}, n, {q, qd, tau}, qdd});
}

/// tau of n rows [N m] of one leg: tau_i = M(q_i) qdd_i + c + G + B qd_i (rows of 2: q [rad],
/// qd [rad/s], qdd [rad/s^2]).
template <class Scalar>
void inverse_dynamics_batch(const DynamicsCoefficients<Scalar>& k, std::size_t n, const Scalar* q,
                            const Scalar* qd, const Scalar* qdd, Scalar* tau) noexcept {
  detail::run_batch(
      detail::DynamicsRows<DynamicsCoefficients, Scalar, false, 2, detail::InverseDynamicsEval>{
          {&k}, n, {q, qd, qdd}, tau});
}
/// inverse_dynamics_batch with row i of leg k[i].
template <class Scalar>
void inverse_dynamics_batch(const DynamicsCoefficients<Scalar>* k, std::size_t n, const Scalar* q,
                            const Scalar* qd, const Scalar* qdd, Scalar* tau) noexcept {
  detail::run_batch(
      detail::DynamicsRows<DynamicsCoefficients, Scalar, true, 2, detail::InverseDynamicsEval>{
          {k}, n, {q, qd, qdd}, tau});
}

/// T + V of n rows [J] of one leg (rows of 2: q [rad], qd [rad/s]; energy one a row).
template <class Scalar>
void total_energy_batch(const DynamicsCoefficients<Scalar>& k, std::size_t n, const Scalar* q,
                        const Scalar* qd, Scalar* energy) noexcept {
  detail::run_batch(
      detail::DynamicsRows<DynamicsCoefficients, Scalar, false, 2, detail::TotalEnergyEval>{
          {&k}, n, {q, qd, nullptr}, energy});
}
/// total_energy_batch with row i of leg k[i].
template <class Scalar>
void total_energy_batch(const DynamicsCoefficients<Scalar>* k, std::size_t n, const Scalar* q,
                        const Scalar* qd, Scalar* energy) noexcept {
  detail::run_batch(
      detail::DynamicsRows<DynamicsCoefficients, Scalar, true, 2, detail::TotalEnergyEval>{
          {k}, n, {q, qd, nullptr}, energy});
}

// The 3-link leg (hip, knee, ankle; dynamics/chain.hpp's closed form): rows of 3 numbers.

/// qdd of n rows [rad/s^2] of one 3-link leg: q [rad], qd [rad/s], tau [N m] rows of 3.
template <class Scalar>
void forward_dynamics_batch(const ThreeLinkCoefficients<Scalar>& k, std::size_t n, const Scalar* q,
                            const Scalar* qd, const Scalar* tau, Scalar* qdd) noexcept {
  detail::run_batch(
      detail::DynamicsRows<ThreeLinkCoefficients, Scalar, false, 3, detail::ForwardDynamicsEval>{
          {&k}, n, {q, qd, tau}, qdd});
}
/// The 3-link forward_dynamics_batch with row i of leg k[i].
template <class Scalar>
void forward_dynamics_batch(const ThreeLinkCoefficients<Scalar>* k, std::size_t n, const Scalar* q,
                            const Scalar* qd, const Scalar* tau, Scalar* qdd) noexcept {
  detail::run_batch(
      detail::DynamicsRows<ThreeLinkCoefficients, Scalar, true, 3, detail::ForwardDynamicsEval>{
          {k}, n, {q, qd, tau}, qdd});
}
/// tau of n rows [N m] of one 3-link leg: q [rad], qd [rad/s], qdd [rad/s^2] rows of 3.
template <class Scalar>
void inverse_dynamics_batch(const ThreeLinkCoefficients<Scalar>& k, std::size_t n, const Scalar* q,
                            const Scalar* qd, const Scalar* qdd, Scalar* tau) noexcept {
  detail::run_batch(
      detail::DynamicsRows<ThreeLinkCoefficients, Scalar, false, 3, detail::InverseDynamicsEval>{
          {&k}, n, {q, qd, qdd}, tau});
}
/// The 3-link inverse_dynamics_batch with row i of leg k[i].
template <class Scalar>
void inverse_dynamics_batch(const ThreeLinkCoefficients<Scalar>* k, std::size_t n, const Scalar* q,
                            const Scalar* qd, const Scalar* qdd, Scalar* tau) noexcept {
  detail::run_batch(
      detail::DynamicsRows<ThreeLinkCoefficients, Scalar, true, 3, detail::InverseDynamicsEval>{
          {k}, n, {q, qd, qdd}, tau});
}

/// T + V [J] of n rows of one 3-link leg (q, qd rows of 3 [rad], [rad/s]; energy 1 a row): the
/// closed form's total_energy (dynamics/chain.hpp).
template <class Scalar>
void total_energy_batch(const ThreeLinkCoefficients<Scalar>& k, std::size_t n, const Scalar* q,
                        const Scalar* qd, Scalar* energy) noexcept {
  detail::run_batch(
      detail::DynamicsRows<ThreeLinkCoefficients, Scalar, false, 3, detail::TotalEnergyEval>{
          {&k}, n, {q, qd, nullptr}, energy});
}
/// The 3-link total_energy_batch with row i of leg k[i].
template <class Scalar>
void total_energy_batch(const ThreeLinkCoefficients<Scalar>* k, std::size_t n, const Scalar* q,
                        const Scalar* qd, Scalar* energy) noexcept {
  detail::run_batch(
      detail::DynamicsRows<ThreeLinkCoefficients, Scalar, true, 3, detail::TotalEnergyEval>{
          {k}, n, {q, qd, nullptr}, energy});
}

}  // namespace exoleg

#if defined(__GNUC__)
#pragma GCC diagnostic pop
#endif
