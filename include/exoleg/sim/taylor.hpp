// exoleg: the leg's equations of motion integrated by Taylor series (desktop and batch).
//
//   TaylorSeries<S>::expand(k, x, tau, p)   the Taylor coefficients of the solution through x
//                                           to order p (allocation-free, noexcept)
//   simulate(model, problem, TaylorOptions<S>{...})   a whole run, float or double
//
// Method: the Taylor series method (E. Hairer, S. P. Norsett, G. Wanner, "Solving Ordinary
// Differential Equations I", 2nd ed., sec. I.8 and II.13 (with automatic differentiation);
// A. Jorba and M. Zou, "A software package for the numerical integration of ODEs by means of
// high-order Taylor methods", Experimental Mathematics 14 (2005) 99-117). Each step expands the
// solution through the current state x = [t1, w1, t2, w2] to order p by the recurrences of
// automatic differentiation (A. Griewank and A. Walther, "Evaluating Derivatives", 2nd ed.,
// 2008, ch. 13: products are Cauchy products; sin and cos of an angle theta with theta' = w
// follow from s' = c w, c' = -s w) applied to the model's equations (paper eq. 18-20, 26-27,
// corrected as in docs/model.md, errata 1-3). With the normalized coefficients
// y[n] = y^(n)(t0) / n!:
//   theta[n + 1] = w[n] / (n + 1),   w[n + 1] = a[n] / (n + 1)   (a: the accelerations),
//   s[m] = (1/m) sum_{i<m} w[i] c[m-1-i],   c[m] = -(1/m) sum_{i<m} w[i] s[m-1-i]
// for theta1, theta2 and theta1 + theta2 (whose cos is G's), and the series of
// M(q) a = tau - c - G - B qd solved order by order: M[0] a[n] = r[n] - sum_{j>=1} M[j] a[n-j]
// with M[j] = cos(t2)[j] [[k2, k4], [k4, 0]] (M is linear in cos t2), a1 and a2 side by side by
// Cramer's rule (each from its Schur complement of M[0], computed once per step). The Coriolis
// terms use h sin(t2) w2 = -h d/dt cos(t2): c1 = h (e * v)[n] with
// e[j] = (j + 1) cos(t2)[j + 1] = -(w2 * sin t2)[j] and v = 2 w1 + w2;
// c2 = h (sin t2 * w1 * w1)[n]. One expansion costs ~5.3 p^2 multiply-adds.
// Speed. The expansion is a chain: order n needs a[n - 1]. Every sum adds its newest terms
// (those of a[n - 1]) last, so only ~12 operations of each order wait for the previous one
// (next_order). Measurements: docs/benchmarks.md, "taylor".
//
// Step size (Jorba and Zou, sec. 3.2, with the tolerance in the radius): with
// tol_c = atol + rtol |x_c(t0)| per component and r_j = max_c |x_c[j]| / tol_c,
// h = safety min(r_p^(-1/p), r_{p-1}^(-1/(p-1))): the last two terms of the series are below
// the tolerance (where a symmetry zeroes both, the last two nonvanishing ones: `step`). No
// step is rejected (the coefficients do not depend on h); h is capped by max_step. Dense
// output is the series itself: every output time inside a step is the polynomial evaluated
// there (the step is never shortened to hit it), the last step included.
// Order p: `order`, or by default, with tol = max(rtol, atol), 12 for tol >= 1e-8, 16 for
// tol >= 1e-11 and 20 below: on the leg's release the fastest of the unrolled orders
// (8, 12, 16, 20) at those tolerances (docs/benchmarks.md, "taylor"; Jorba and Zou's rule for
// a cost that grows as p^2, ceil(-ln(tol) / 2) + 1, gives 8 at 1e-6, where 8 takes about twice
// the steps of 12).
//
// Only a constant torque (TorqueInput::constant): a torque law of time and state would need
// its own Taylor series; such problems are rejected with an error that names DOP853, which
// takes any law. Like every backend the run is deterministic: the batch (sim/batch.hpp) gives
// the same bits on any number of threads.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "exoleg/core/config.hpp"  // EXOLEG_FLATTEN
#include "exoleg/core/sincos.hpp"
#include "exoleg/dynamics/coefficients.hpp"
#include "exoleg/dynamics/dynamics.hpp"
#include "exoleg/sim/simulate.hpp"

namespace exoleg {

inline constexpr int kTaylorMinOrder = 4;   ///< smallest order of the series
inline constexpr int kTaylorMaxOrder = 30;  ///< largest order (the arrays' size)

/// Settings of a Taylor-series run.
template <class Scalar>
struct TaylorOptions {
  /// Relative tolerance, allowed [10 eps, 0.1]; default 1e-8 in double, 1e-5 in float.
  Scalar rtol = Scalar(sizeof(Scalar) >= 8 ? 1e-8 : 1e-5);
  /// Absolute tolerance [rad, rad/s], allowed (0, 1]; default 1e-10 in double, 1e-7 in float.
  Scalar atol = Scalar(sizeof(Scalar) >= 8 ? 1e-10 : 1e-7);
  /// Order p of the series, allowed 0 (from the tolerance) or [kTaylorMinOrder,
  /// kTaylorMaxOrder].
  int order = 0;
  long max_steps = 1000000;   ///< budget of steps for the whole run, allowed [1, 1e9]
  Scalar max_step = Scalar(0);  ///< largest step [s]; 0: the whole run. Allowed [0, t_end]
  Scalar safety = Scalar(0.9);  ///< factor on the step from the radius, allowed [0.1, 1]
};

/// Checks Taylor options against a (valid) problem, in this order. Fields: "rtol", "atol",
/// "max_steps" (detail::check_tolerances, as for Dormand-Prince), "taylor_order" (0, or the
/// order in [kTaylorMinOrder, kTaylorMaxOrder]), "max_step", "safety", and Errc::unsupported
/// "torque.law" (a problem with a torque law: the series of a law is not known; use dop853).
template <class Scalar>
Error validate(const TaylorOptions<Scalar>& o, const SimulationProblem<Scalar>& p) noexcept {
  if (Error e = detail::check_tolerances(o.rtol, o.atol, o.max_steps)) return e;
  if (o.order != 0 && (o.order < kTaylorMinOrder || o.order > kTaylorMaxOrder)) {
    return Error{Errc::out_of_range, "taylor_order",
                 static_cast<double>(o.order), static_cast<double>(kTaylorMinOrder),
                 static_cast<double>(kTaylorMaxOrder), ""};
  }
  if (Error e = detail::check_range("max_step", o.max_step, 0.0, static_cast<double>(p.t_end),
                                    "s"))
    return e;
  if (Error e = detail::check_range("safety", o.safety, 0.1, 1.0, "")) return e;
  if (p.torque.law) {
    // The series of a torque law of (t, x) is not known: only a constant torque.
    return Error{Errc::unsupported, "torque.law", 0.0, 0.0, 0.0, ""};  // use dop853
  }
  return Error{};
}

/// The order a run uses: options.order, or 12, 16 or 20 by tol = max(rtol, atol) (>= 1e-8,
/// >= 1e-11, below; see the file comment).
template <class Scalar>
int taylor_order(const TaylorOptions<Scalar>& o) noexcept {
  if (o.order != 0) return o.order;
  const double tol = static_cast<double>(std::max(o.rtol, o.atol));
  return tol >= 1e-8 ? 12 : (tol >= 1e-11 ? 16 : 20);
}

namespace detail {

/// Two scalars with lane-by-lane +, * and a scalar times both ([0], [1] for the lanes).
template <class Scalar>
struct PlainPair {
  Scalar v[2];
  PlainPair() = default;
  constexpr PlainPair(Scalar a, Scalar b) noexcept : v{a, b} {}
  constexpr Scalar operator[](int i) const noexcept { return v[i]; }
  friend PlainPair operator-(const PlainPair& a, const PlainPair& b) noexcept {
    return PlainPair(a.v[0] - b.v[0], a.v[1] - b.v[1]);
  }
  PlainPair& operator+=(const PlainPair& o) noexcept {
    v[0] += o.v[0];
    v[1] += o.v[1];
    return *this;
  }
  friend PlainPair operator*(const PlainPair& a, const PlainPair& b) noexcept {
    return PlainPair(a.v[0] * b.v[0], a.v[1] * b.v[1]);
  }
  friend PlainPair operator*(const Scalar& a, const PlainPair& b) noexcept {
    return PlainPair(a * b.v[0], a * b.v[1]);
  }
};

/// The pair type of TaylorSeries: SSE2's two double lanes where available (sincos.hpp's V2d).
template <class Scalar>
struct TaylorPair {
  using type = PlainPair<Scalar>;
};
#if defined(__SSE2__) && defined(__GNUC__)
template <>
struct TaylorPair<double> {
  using type = V2d;
};
#endif

/// The recurrences of the expansion (file comment) on the scalar type L with the pair type P
/// (TaylorSeries: L = Scalar, P = TaylorPair<Scalar>::type); the pair's operations are lane
/// by lane, the same IEEE operations as on two scalars.
template <class L, class P>
struct TaylorRecurrence {
  using Pair = P;
  static constexpr int kSize = kTaylorMaxOrder + 1;
  L t1[kSize]{}, w1[kSize]{}, t2[kSize]{}, w2[kSize]{};  ///< [rad], [rad/s] per power of h [s]
  int order = 0;

  /// The series of the intermediate quantities (see the file comment).
  struct Work {
    Pair cs1[kSize], cs2[kSize], cs12[kSize];  ///< (cos, sin) of theta1, theta2, theta1 + theta2
    Pair acc[kSize];                           ///< (a1, a2) [rad/s^2]
    Pair es[kSize];      ///< (e, sin t2), e[j] = (j + 1) cos(t2)[j + 1]
    Pair vq[kSize];      ///< (2 w1 + w2, w1 * w1)
    L w12[kSize];        ///< w1 + w2
    L tau[2];            ///< [N m]
    Pair uv;             ///< (M12 / M22, M12 / M11) of M[0]
    Pair inv_schur;      ///< 1 / (M11 - M12^2 / M22), 1 / (M22 - M12^2 / M11) [1/(kg m^2)]
  };

  /// Order 0: the state x = (theta1, w1, theta2, w2) [rad, rad/s], the torque [N m], the
  /// sines and cosines of theta1 and theta2 (exoleg::sincos2), the sum angle's by the
  /// angle-sum identities, and M[0]'s two Schur complements (Cramer's rule for M[0] a = r, as
  /// dynamics.hpp's solve_mass_matrix(M, r), with a1 and a2 independent of each other).
  void start(Work& w, const DynamicsCoefficients<L>& k, const L (&x)[4], const L (&tau)[2],
             const L& s1, const L& c1, const L& s2, const L& c2, int p) noexcept {
    order = p;
    t1[0] = x[0];
    w1[0] = x[1];
    t2[0] = x[2];
    w2[0] = x[3];
    w.w12[0] = w1[0] + w2[0];
    w.tau[0] = tau[0];
    w.tau[1] = tau[1];
    w.cs1[0] = Pair{c1, s1};
    w.cs2[0] = Pair{c2, s2};
    w.cs12[0] = Pair{c1 * c2 - s1 * s2, s1 * c2 + c1 * s2};
    const L m11 = k.k1 + k.k2 * c2;
    const L m12 = k.k3 + k.k4 * c2;
    const L u = m12 / k.k5;
    const L v = m12 / m11;
    w.uv = Pair{u, v};
    w.inv_schur = Pair{splat<L>(1) / (m11 - u * m12), splat<L>(1) / (k.k5 - v * m12)};
  }

  /// Orders 0 .. p - 1 after start(): 8, 12, 16 and 20 fully unrolled (the loops' bounds
  /// known at compile time: ~1.5x fewer instructions), the others with run-time bounds; both
  /// give the same bits (tested).
  void run(Work& w, const DynamicsCoefficients<L>& k, int p) noexcept {
    switch (p) {
      case 8:
        unrolled(w, k, std::make_integer_sequence<int, 8>{});
        break;
      case 12:
        unrolled(w, k, std::make_integer_sequence<int, 12>{});
        break;
      case 16:
        unrolled(w, k, std::make_integer_sequence<int, 16>{});
        break;
      case 20:
        unrolled(w, k, std::make_integer_sequence<int, 20>{});
        break;
      default:
        for (int n = 0; n < p; ++n) next_order(w, k, n);
        break;
    }
  }

  template <int... N>
  void unrolled(Work& w, const DynamicsCoefficients<L>& k,
                std::integer_sequence<int, N...> /*orders*/) noexcept {
    (next_order(w, k, std::integral_constant<int, N>{}), ...);
  }

  /// S = sum_{i=0}^{n} w[i] (cos, sin)[n - i] of an angle with rate w: (cos, sin)[n + 1] =
  /// (-S_sin, S_cos) / (n + 1). The newest term (i = n: the rate from the last order's
  /// accelerations) is added last, so that the older terms' sum runs while it is computed.
  template <class N>
  static Pair rate_sum(const L* w, const Pair* cs, N n) noexcept {
    Pair sum = w[0] * cs[n];
    for (int i = 1; i <= n; ++i) sum += w[i] * cs[n - i];
    return sum;
  }
  static Pair sincos_next(const Pair& sum, const L& inv_m) noexcept {
    return Pair{sum[1], sum[0]} * Pair{-inv_m, inv_m};  // (-sum w s, sum w c) / (n + 1)
  }

  /// Order n: the accelerations a[n], hence theta[n + 1] and w[n + 1]. N: int, or
  /// std::integral_constant (the unrolled orders: the same operations in the same order).
  /// Every sum adds the terms of the newest coefficients (those that depend on a[n - 1]) last:
  /// the chain from a[n - 1] to a[n], which bounds the expansion's speed, is then ~12
  /// operations long whatever n.
  template <class N>
  void next_order(Work& w, const DynamicsCoefficients<L>& k, N n) noexcept {
    const L inv_m = splat<L>(1) / splat<L>(n + 1);
    // sin and cos of the three angles to order n + 1 (they need w up to n).
    const Pair s2 = rate_sum(w2, w.cs2, n);
    w.cs1[n + 1] = sincos_next(rate_sum(w1, w.cs1, n), inv_m);
    w.cs2[n + 1] = sincos_next(s2, inv_m);
    w.cs12[n + 1] = sincos_next(rate_sum(w.w12, w.cs12, n), inv_m);
    // Coriolis: c1 = h (e * v)[n], c2 = h (sin t2 * (w1 * w1))[n], with
    // e[n] = (n + 1) cos(t2)[n + 1] = -(w2 * sin t2)[n] = -S_sin; w1 * w1 by its symmetry, its
    // newest term 2 w1[0] w1[n] last.
    L q = w1[0] * w1[0];  // n = 0
    if (n > 0) {
      q = splat<L>(0);
      for (int j = (n - 1) / 2; j >= 1; --j) q += w1[j] * w1[n - j];
      q += q;
      if (n % 2 == 0) q += w1[n / 2] * w1[n / 2];
      q += (w1[0] + w1[0]) * w1[n];
    }
    w.es[n] = Pair{-s2[1], w.cs2[n][1]};
    w.vq[n] = Pair{splat<L>(2) * w1[n] + w2[n], q};
    // (e * v, sin t2 * w1 w1)[n] lane by lane: the two newest terms (e[n] v[0], e[0] v[n]) last.
    Pair cor = w.es[0] * w.vq[n];  // n = 0: the only term
    if (n > 0) {
      Pair late = w.es[n] * w.vq[0];
      if (n > 1) {
        Pair mid = w.es[1] * w.vq[n - 1];
        for (int j = 2; j < n; ++j) mid += w.es[j] * w.vq[n - j];
        late += mid;
      }
      cor += late;
    }
    // r = tau - c - G - B qd at order n (tau only at order 0).
    const L g12 = k.g2 * w.cs12[n][0];
    L r1 = -((k.g1 * w.cs1[n][0] + g12) + k.b1 * w1[n] + k.h * cor[0]);
    L r2 = -((g12 + k.b2 * w2[n]) + k.h * cor[1]);
    if (n == 0) {
      r1 += w.tau[0];
      r2 += w.tau[1];
    }
    // r - sum_{j>=1} M[j] a[n - j], M[j] = cos(t2)[j] [[k2, k4], [k4, 0]]: the newest term
    // (j = 1) last.
    if (n > 0) {
      Pair m = w.cs2[n][0] * w.acc[0];
      for (int j = n - 1; j >= 1; --j) m += w.cs2[j][0] * w.acc[n - j];
      r1 -= k.k2 * m[0] + k.k4 * m[1];
      r2 -= k.k4 * m[0];
    }
    // M[0] a = r: a1 and a2 side by side, each from its Schur complement (Cramer's rule).
    const Pair d = Pair{r1, r2} - w.uv * Pair{r2, r1};
    const Pair a = d * w.inv_schur;
    w.acc[n] = a;
    const Pair wn = d * (w.inv_schur * Pair{inv_m, inv_m});  // w[n + 1] = a[n] / (n + 1)
    t1[n + 1] = w1[n] * inv_m;
    t2[n + 1] = w2[n] * inv_m;
    w1[n + 1] = wn[0];
    w2[n + 1] = wn[1];
    w.w12[n + 1] = wn[0] + wn[1];
  }
};

}  // namespace detail

/// The Taylor coefficients of the leg's motion through one state (see the file comment):
/// theta_i[n], w_i[n] for n = 0..p, i.e. x(t0 + h) = sum_n x[n] h^n, in the members t1, w1,
/// t2, w2 [rad, rad/s per power of h in s] and order. Fixed size, no allocation. The
/// recurrences are a private base (detail::TaylorRecurrence): of it only the coefficients and
/// the order are public.
template <class Scalar>
struct TaylorSeries
    : private detail::TaylorRecurrence<Scalar, typename detail::TaylorPair<Scalar>::type> {
  /// Two numbers handled together (cos and sin of one angle, the two accelerations): a
  /// two-lane SSE2 register for double with GCC/Clang, else a plain pair; the recurrences'
  /// sums run over both lanes at once (the same IEEE operations lane by lane).
  using Pair = typename detail::TaylorPair<Scalar>::type;
  using Base = detail::TaylorRecurrence<Scalar, Pair>;
  using Base::kSize;
  using Base::order;  ///< p: the coefficients 0..p are set
  using Base::t1;     ///< theta1[n] [rad / s^n]
  using Base::t2;     ///< theta2[n] [rad / s^n]
  using Base::w1;     ///< omega1[n] [rad/s / s^n]
  using Base::w2;     ///< omega2[n] [rad/s / s^n]

  /// Expands the solution through x [rad, rad/s] under the constant torque tau [N m] to order
  /// p in [kTaylorMinOrder, kTaylorMaxOrder] (clamped into it). k: a valid model's
  /// coefficients (M positive definite). Non-finite inputs give non-finite coefficients (the
  /// driver stops on them). Orders 8, 12, 16 and 20 run fully unrolled (TaylorRecurrence::run).
  EXOLEG_FLATTEN void expand(const DynamicsCoefficients<Scalar>& k, const State<Scalar>& x,
                             const Vector2<Scalar>& tau, int p) noexcept {
    p = std::clamp(p, kTaylorMinOrder, kTaylorMaxOrder);
    typename Base::Work w;
    begin(w, k, x, tau, p);
    this->run(w, k, p);
  }

  /// expand() with run-time loop bounds for every order (the reference the tests compare the
  /// unrolled orders with, bit for bit).
  void expand_generic(const DynamicsCoefficients<Scalar>& k, const State<Scalar>& x,
                      const Vector2<Scalar>& tau, int p) noexcept {
    p = std::clamp(p, kTaylorMinOrder, kTaylorMaxOrder);
    typename Base::Work w;
    begin(w, k, x, tau, p);
    for (int n = 0; n < p; ++n) this->next_order(w, k, n);
  }

  /// The state at t0 + dt [s] (Horner's scheme on the four series).
  [[nodiscard]] State<Scalar> at(const Scalar& dt) const noexcept {
    const int p = this->order;
    Scalar a = this->t1[p], b = this->w1[p], c = this->t2[p], d = this->w2[p];
    for (int n = p - 1; n >= 0; --n) {  // four independent chains in one loop
      a = a * dt + this->t1[n];
      b = b * dt + this->w1[n];
      c = c * dt + this->t2[n];
      d = d * dt + this->w2[n];
    }
    return State<Scalar>(a, b, c, d);
  }

  /// The step [s] at which the last two nonvanishing terms of the last four are below the
  /// tolerance (file comment), times `safety`; +inf when the series is constant (the leg at
  /// rest in an equilibrium), NaN when a coefficient is not finite. Why four: from rest at
  /// the horizontal without friction the series of every component has the period-4 pattern
  /// t^0, t^1 or t^2, t^5 or t^6, ... (two of every four coefficients vanish exactly), and the
  /// last two terms alone would both be 0.
  [[nodiscard]] Scalar step(const Scalar& rtol, const Scalar& atol,
                            const Scalar& safety) const noexcept {
    const Scalar* series[4] = {this->t1, this->w1, this->t2, this->w2};
    Scalar tol[4];
    for (int c = 0; c < 4; ++c) tol[c] = atol + rtol * std::abs(series[c][0]);
    // r_j = max_c |x_c[j]| / tol_c, for j from the order down.
    auto ratio = [&series, &tol](int j) noexcept {
      Scalar r = Scalar(0);
      for (int c = 0; c < 4; ++c) {
        const Scalar v = std::abs(series[c][j]) / tol[c];
        if (!(v <= r)) r = v;  // also takes a NaN
      }
      return r;
    };
    // log h = min over the terms used of -log(r_j) / j: two logarithms and one exponential
    // (two calls of pow cost ~2.5x as many instructions).
    Scalar log_h = std::numeric_limits<Scalar>::infinity();
    int used = 0;
    for (int j = this->order; j >= 1 && used < 2; --j) {
      if (j < this->order - 3 && used > 0) break;  // one term among the last four: enough
      const Scalar r = ratio(j);
      if (!std::isfinite(r)) return std::numeric_limits<Scalar>::quiet_NaN();
      if (r > Scalar(0)) {
        log_h = std::min(log_h, -std::log(r) / static_cast<Scalar>(j));
        ++used;
      }
    }
    return safety * std::exp(log_h);
  }

 private:
  /// Order 0 of one series (TaylorRecurrence::start), its trigonometry by exoleg::sincos2.
  void begin(typename Base::Work& w, const DynamicsCoefficients<Scalar>& k,
             const State<Scalar>& x, const Vector2<Scalar>& tau, int p) noexcept {
    Scalar s1, c1, s2, c2;
    exoleg::sincos2(x(0), x(2), s1, c1, s2, c2);
    const Scalar xs[4] = {x(0), x(1), x(2), x(3)};
    const Scalar taus[2] = {tau(0), tau(1)};
    this->start(w, k, xs, taus, s1, c1, s2, c2, p);
  }
};

namespace detail {

/// One Taylor-series run between its steps (what simulate() keeps): set up, prepare() and
/// advance() around each expansion, finish(). Holds references to its inputs: built in place.
template <class Scalar>
struct TaylorRun {
  const LegModel<Scalar>& model;
  const TaylorOptions<Scalar>& options;
  Simulation<Scalar> sim;
  std::vector<Scalar> times;
  DynamicsCoefficients<Scalar> k{};
  Vector2<Scalar> tau = Vector2<Scalar>::Zero();
  int order = 0;
  Scalar t_end{}, hmax{};
  TaylorSeries<Scalar> series;
  Scalar t = Scalar(0), h = Scalar(0);
  State<Scalar> x = State<Scalar>::Zero();
  std::size_t next = 0;
  long steps = 0;
  bool running = false;

  /// Checks the inputs and writes the outputs at t = 0.
  TaylorRun(const LegModel<Scalar>& m, const SimulationProblem<Scalar>& problem,
            const TaylorOptions<Scalar>& o)
      : model(m), options(o) {
    times = start_simulation(sim, m, problem, o, "taylor");
    if (sim.status == SimulationStatus::invalid_input) return;
    k = coefficients(m);
    tau = problem.torque.constant;
    order = taylor_order(o);
    t_end = problem.t_end;
    hmax = o.max_step > Scalar(0) ? o.max_step : t_end;
    x = problem.initial_state;
    while (next < times.size() && times[next] <= t) {
      record(sim.trajectory, m, times[next++], x, tau);
    }
    running = t < t_end;
  }
  TaylorRun(const TaylorRun&) = delete;
  TaylorRun& operator=(const TaylorRun&) = delete;

  /// Before a step: false when the run has ended, or (failure TAYLOR_TOO_MUCH_WORK) when its
  /// budget is spent; then the caller expands `series` through x.
  bool prepare() {
    if (!running) return false;
    if (steps >= options.max_steps) {
      sim.status = SimulationStatus::integrator_failure;
      sim.failure.code = Errc::too_much_work;
      sim.failure.flag = -2;
      sim.failure.flag_name = "TAYLOR_TOO_MUCH_WORK";
      char text[160];
      std::snprintf(text, sizeof text,
                    "the budget of max_steps = %ld steps is used up before t_end = %.6g s",
                    options.max_steps, static_cast<double>(t_end));
      sim.failure.message = text;
      running = false;
      return false;
    }
    return true;
  }

  /// After the expansion: the step, the outputs inside it, the new state (failure
  /// TAYLOR_NONFINITE when the series is not finite).
  void advance() {
    h = std::min(series.step(options.rtol, options.atol, options.safety), hmax);
    if (!(h > Scalar(0))) {  // NaN: the series is not finite
      sim.status = SimulationStatus::integrator_failure;
      sim.failure.code = Errc::nonfinite_state;
      sim.failure.flag = -4;
      sim.failure.flag_name = "TAYLOR_NONFINITE";
      sim.failure.message =
          "the Taylor series of the motion became NaN or infinite (a diverging motion)";
      running = false;
      return;
    }
    ++steps;
    const Scalar t_next = t + h < t_end ? t + h : t_end;
    while (next < times.size() && times[next] <= t_next) {
      const Scalar ts = times[next++];
      record(sim.trajectory, model, ts, series.at(ts - t), tau);
    }
    x = series.at(t_next - t);
    t = t_next;
    running = t < t_end;
  }

  /// The simulation with its statistics.
  Simulation<Scalar> finish() {
    if (sim.status == SimulationStatus::invalid_input) return std::move(sim);
    sim.stats.steps = steps;
    sim.stats.rhs_evals = steps;
    sim.stats.last_step = static_cast<double>(h);
    sim.stats.t_reached = static_cast<double>(t);
    if (sim.status == SimulationStatus::integrator_failure) {
      sim.failure.t_reached = static_cast<double>(t);
    }
    return std::move(sim);
  }
};

}  // namespace detail

/// Simulates the full nonlinear model (paper eq. 27) by Taylor series, float or double, under
/// the problem's constant torque (a torque law is rejected: validate()). Fails (status
/// integrator_failure) with flag TAYLOR_TOO_MUCH_WORK (-2) when max_steps steps are spent and
/// TAYLOR_NONFINITE (-4) when the series stops being finite (a diverging motion); the failure
/// names the time reached. Statistics: steps, rhs_evals (one series expansion per step: each is
/// the right-hand side and its first p - 1 derivatives), last_step, t_reached.
template <class Scalar>
Simulation<Scalar> simulate(const LegModel<Scalar>& model, const SimulationProblem<Scalar>& problem,
                            const TaylorOptions<Scalar>& options) {
  detail::TaylorRun<Scalar> run(model, problem, options);
  while (run.prepare()) {
    run.series.expand(run.k, run.x, run.tau, run.order);
    run.advance();
  }
  return run.finish();
}

}  // namespace exoleg
