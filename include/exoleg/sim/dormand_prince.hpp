// exoleg: adaptive explicit Runge-Kutta integrators of Dormand and Prince.
//
//   Dopri5Stepper, Dop853Stepper   one step of DOPRI5 (order 5(4)) or DOP853 (order 8(5,3)),
//                                  with its error estimate and dense output
//   integrate_dormand_prince()     the adaptive driver: initial step, PI step-size control,
//                                  dense output on a grid, step budget and minimum step
//   DormandPrinceRun, integrate_dormand_prince_lanes()   the same driver as a run object,
//                                  and N runs advanced side by side (their steps together)
//   simulate(model, problem, Dopri5Options | Dop853Options)   the simulation API of
//                                  sim/simulate.hpp (also simulate_linear)
//   simulate_pair()                two simulations side by side, each as simulate() gives it
//                                  (what simulate_batch runs its cases with, two at a time)
//
// References: Hairer, Norsett, Wanner, "Solving Ordinary Differential Equations I", 2nd ed.
// (HNW I): sec. II.4 (error norm, eq. 4.11; step-size choice, eq. 4.12-4.13; the starting
// step, "Starting Step Size"), II.5 (DOPRI5, Table 5.2), II.6 (dense output), II.10 (DOP853),
// and IV.2 / Gustafsson's PI control as Hairer's codes apply it ("Lund stabilisation",
// parameter beta). The coefficients are in sim/dormand_prince_tableau.hpp.
//
// The steppers and the driver are header-only, templated on the scalar and the state type (a
// fixed-size Eigen vector), allocation-free and noexcept when the right-hand side is: they can
// run in a control loop. The simulate() overloads are the desktop API (they allocate the
// trajectory), as for RK4 and CVODE.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "exoleg/core/config.hpp"  // EXOLEG_FLATTEN, EXOLEG_HOT_CALL
#include "exoleg/sim/dormand_prince_tableau.hpp"
#include "exoleg/sim/simulate.hpp"

namespace exoleg {

namespace detail {

/// sqrt(mean((e_i / sk_i)^2)) with sk_i = atol + rtol max(|x0_i|, |x1_i|): HNW I, eq. II.4.11.
/// 1 / sk is formed apart from e (it needs the states only, which are ready before the last
/// stage that e needs): on the chain from the last stage to the next step, a multiplication.
template <class Scalar, class StateT>
Scalar scaled_rms(const StateT& e, const StateT& x0, const StateT& x1, Scalar rtol,
                  Scalar atol) noexcept {
  const StateT sk = (x0.cwiseAbs().cwiseMax(x1.cwiseAbs()) * rtol).array() + atol;
  const StateT inv_sk = sk.cwiseInverse();
  return std::sqrt(e.cwiseProduct(inv_sk).squaredNorm() / static_cast<Scalar>(e.size()));
}

/// y += h sum_j A[R][j] k[j] over j < J (in increasing j; J = sizeof...(J)), at compile time:
/// each term with a zero coefficient vanishes and the others take their coefficient as a
/// constant (a runtime loop over the tableau tested every coefficient and loaded it). The
/// sum is the same, term for term and in the same order, as the loop's.
template <const auto& A, int R, int J, class StateT, class Scalar>
inline void add_term(StateT& y, const StateT* k, Scalar h) noexcept {
  if constexpr (A[R][J] != 0.0) y += (h * static_cast<Scalar>(A[R][J])) * k[J];
}
template <const auto& A, int R, class StateT, class Scalar, int... J>
inline void add_row(StateT& y, const StateT* k, Scalar h,
                    std::integer_sequence<int, J...>) noexcept {
  (add_term<A, R, J>(y, k, h), ...);
}
/// y += sum_j W[j] k[j] over the nonzero weights W[j] (a 1-D row: error and dense weights).
template <const auto& W, int J, class StateT>
inline void add_weight(StateT& y, const StateT* k) noexcept {
  using Scalar = typename StateT::Scalar;
  if constexpr (W[J] != 0.0) y += static_cast<Scalar>(W[J]) * k[J];
}
template <const auto& W, class StateT, int... J>
inline void add_weights(StateT& y, const StateT* k, std::integer_sequence<int, J...>) noexcept {
  (add_weight<W, J>(y, k), ...);
}
/// fn(std::integral_constant<int, i>) for i = First, ..., Last - 1, unrolled.
template <int First, class Fn, int... I>
inline void for_each_index(Fn& fn, std::integer_sequence<int, I...>) {
  (fn(std::integral_constant<int, First + I>{}), ...);
}
template <int First, int Last, class Fn>
inline void for_each_index(Fn&& fn) {
  for_each_index<First>(fn, std::make_integer_sequence<int, Last - First>{});
}

/// The stages of an explicit Runge-Kutta step with first same as last, written once for
/// DOPRI5 and DOP853 (Derived: Dopri5Stepper or Dop853Stepper, whose members k, x0, x1 and h it
/// fills; A, C: the method's tableau; kLast: the index of the stage f(t + h, x1)). Derived adds
/// its error estimate (`error`) and dense output.
template <class Derived, class Scalar, class StateT, const auto& A, const auto& C, int kLast>
struct ExplicitStages {
  /// One step of size h from (t, x) with first stage k1 = f(t, x); returns the error estimate
  /// in the norm of HNW I eq. II.4.11 (accept the step when <= 1), and leaves the new state in
  /// x1 and its derivative (the next first stage) in k[kLast]. It is step_lanes() with one lane.
  template <class F>
  Scalar step(F&& f, Scalar t, const StateT& x, const StateT& k1, Scalar h, Scalar rtol,
              Scalar atol) noexcept(noexcept(f(t, x))) {
    Derived* st[1] = {static_cast<Derived*>(this)};
    std::remove_reference_t<F>* fp[1] = {&f};
    const StateT* xp[1] = {&x};
    const StateT* kp[1] = {&k1};
    Scalar err;
    step_lanes<1>(st, fp, &t, xp, kp, &h, &rtol, &atol, &err);
    return err;
  }

  /// One step in each of N independent lanes (lane l: stepper st[l], right-hand side f[l],
  /// from (t[l], x[l]) with first stage k1[l], size h[l], tolerances rtol[l], atol[l]; its
  /// error estimate to err[l]), stage by stage: the N evaluations of a stage do not depend on
  /// each other, so the processor overlaps them (sim/lockstep.hpp). Each lane's arithmetic is
  /// that of a step of its own, operation for operation.
  template <std::size_t N, class F>
  EXOLEG_FLATTEN static void step_lanes(Derived* const* st, F* const* f, const Scalar* t,
                                        const StateT* const* x, const StateT* const* k1,
                                        const Scalar* hs, const Scalar* rtol, const Scalar* atol,
                                        Scalar* err) noexcept(noexcept((*f[0])(t[0], *x[0]))) {
    for (std::size_t l = 0; l < N; ++l) {
      st[l]->h = hs[l];
      st[l]->x0 = *x[l];
      st[l]->k[0] = *k1[l];
    }
    for_each_index<1, kLast>([&](auto stage) {
      constexpr int s = decltype(stage)::value;
      StateT y[N];
      for (std::size_t l = 0; l < N; ++l) {
        y[l] = *x[l];
        add_row<A, s>(y[l], st[l]->k, hs[l], std::make_integer_sequence<int, s>{});
      }
      for (std::size_t l = 0; l < N; ++l) {
        st[l]->k[s] = (*f[l])(t[l] + static_cast<Scalar>(C[s]) * hs[l], y[l]);
      }
    });
    for (std::size_t l = 0; l < N; ++l) {
      st[l]->x1 = *x[l];
      add_row<A, kLast>(st[l]->x1, st[l]->k, hs[l], std::make_integer_sequence<int, kLast>{});
    }
    for (std::size_t l = 0; l < N; ++l) st[l]->k[kLast] = (*f[l])(t[l] + hs[l], st[l]->x1);
    for (std::size_t l = 0; l < N; ++l) err[l] = st[l]->error(rtol[l], atol[l]);
  }

  /// f(t + h, x1) of the last step: the first stage of the next one.
  [[nodiscard]] const StateT& last_stage() const noexcept {
    return static_cast<const Derived*>(this)->k[kLast];
  }
};

}  // namespace detail

/// One step of DOPRI5, the Dormand-Prince 5(4) pair (HNW I, Table II.5.2): 7 stages, the 7th
/// being f(t + h, x1) (first same as last: it is the next step's first stage), local
/// extrapolation (the 5th-order solution is propagated), an embedded 4th-order error estimate
/// and a continuous extension of order 4 (HNW I, sec. II.6) that needs no further evaluation.
/// Fixed size and allocation-free; `f(t, x)` returns dx/dt [state units / s].
template <class Scalar, class StateT>
struct Dopri5Stepper
    : detail::ExplicitStages<Dopri5Stepper<Scalar, StateT>, Scalar, StateT, tableau::kDopri5A,
                             tableau::kDopri5C, 6> {
  static constexpr int kOrder = 5;              ///< order of the propagated solution
  static constexpr int kErrorOrder = 4;         ///< order of the embedded solution
  static constexpr int kEvalsPerStep = 6;       ///< new rhs evaluations per step (FSAL)
  static constexpr int kEvalsPerDense = 0;      ///< extra evaluations for dense output
  static constexpr double kDefaultBeta = 0.04;  ///< Hairer's DOPRI5 default (PI control)
  static constexpr double kFacMin = 0.2;        ///< smallest step ratio h_new / h
  static constexpr double kFacMax = 10.0;       ///< largest step ratio h_new / h
  static constexpr const char* kName = "dopri5";
  static constexpr const char* kFlagPrefix = "DOPRI5";  ///< of the failure flags

  StateT k[7];           ///< the stages of the last step (k[6] = f(t + h, x1))
  StateT x0;             ///< the state at the start of the last step
  StateT x1;             ///< the state at its end
  Scalar h = Scalar(0);  ///< its size [s]
  StateT r[5];           ///< dense output coefficients (HNW I, sec. II.6; Hairer's rcont1..5)

  /// The error estimate of the last step (the embedded 4th-order solution's difference) in
  /// the norm of HNW I eq. II.4.11.
  [[nodiscard]] Scalar error(Scalar rtol, Scalar atol) const noexcept {
    StateT e = StateT::Zero();
    detail::add_weights<tableau::kDopri5E>(e, k, std::make_integer_sequence<int, 7>{});
    e *= h;
    return detail::scaled_rms(e, x0, x1, rtol, atol);
  }

  /// Prepares the dense output of the last step (no evaluation of f for DOPRI5).
  template <class F>
  void prepare_dense(F&& /*f*/, Scalar /*t*/) noexcept {
    r[0] = x0;
    r[1] = x1 - x0;
    r[2] = h * k[0] - r[1];
    r[3] = r[1] - h * k[6] - r[2];
    StateT d = StateT::Zero();
    for (int j = 0; j < 7; ++j) {
      if (tableau::kDopri5D[j] != 0.0) d += static_cast<Scalar>(tableau::kDopri5D[j]) * k[j];
    }
    r[4] = h * d;
  }

  /// The continuous extension at t0 + theta h, theta in [0, 1] (after prepare_dense()).
  [[nodiscard]] StateT dense(Scalar theta) const noexcept {
    const Scalar theta1 = Scalar(1) - theta;
    return r[0] + theta * (r[1] + theta1 * (r[2] + theta * (r[3] + theta1 * r[4])));
  }
};

/// One step of DOP853, Dormand and Prince's 8th-order method with Hairer's 5th- and 3rd-order
/// error estimators (HNW I, sec. II.10): 12 stages plus f(t + h, x1) (first same as last), and
/// a continuous extension of order 7 that costs 3 more evaluations, made only for the steps
/// that contain an output time. Fixed size and allocation-free.
template <class Scalar, class StateT>
struct Dop853Stepper
    : detail::ExplicitStages<Dop853Stepper<Scalar, StateT>, Scalar, StateT, tableau::kDop853A,
                             tableau::kDop853C, 12> {
  static constexpr int kOrder = 8;
  static constexpr int kErrorOrder = 7;  ///< the exponent of the step-size control is 1/8
  static constexpr int kEvalsPerStep = 12;
  static constexpr int kEvalsPerDense = 3;
  static constexpr double kDefaultBeta = 0.04;  ///< PI control (Hairer's code: 0)
  static constexpr double kFacMin = 0.333;
  static constexpr double kFacMax = 6.0;
  static constexpr const char* kName = "dop853";
  static constexpr const char* kFlagPrefix = "DOP853";

  StateT k[16];  ///< stages: 0..11 of the step, 12 = f(t + h, x1), 13..15 of the dense output
  StateT x0;
  StateT x1;
  Scalar h = Scalar(0);
  StateT r[7];  ///< dense output coefficients (Hairer's rcont1..8 without x0)

  /// The error estimate of the last step: Hairer's combination of the 5th- and 3rd-order
  /// estimates, err = |h| e5^2 / sqrt(n (e5^2 + 0.01 e3^2)) with e5, e3 the scaled 2-norms.
  [[nodiscard]] Scalar error(Scalar rtol, Scalar atol) const noexcept {
    StateT e5 = StateT::Zero();
    detail::add_weights<tableau::kDop853E5>(e5, k, std::make_integer_sequence<int, 12>{});
    StateT e3 = StateT::Zero();
    detail::add_weights<tableau::kDop853E3>(e3, k, std::make_integer_sequence<int, 12>{});
    const StateT sk = (x0.cwiseAbs().cwiseMax(x1.cwiseAbs()) * rtol).array() + atol;
    const Scalar n5 = e5.cwiseQuotient(sk).squaredNorm();
    const Scalar n3 = e3.cwiseQuotient(sk).squaredNorm();
    Scalar deno = n5 + Scalar(0.01) * n3;
    if (!(deno > Scalar(0))) deno = Scalar(1);
    return std::abs(h) * n5 / std::sqrt(deno * static_cast<Scalar>(x0.size()));
  }

  /// Evaluates the 3 extra stages and the coefficients of the 7th-order dense output of the
  /// last step, which started at t [s].
  template <class F>
  void prepare_dense(F&& f, Scalar t) noexcept(noexcept(f(t, x0))) {
    using tableau::kDop853A;
    for (int s = 13; s < 16; ++s) {
      StateT y = x0;
      for (int j = 0; j < s; ++j) {
        if (kDop853A[s][j] != 0.0) y += (h * static_cast<Scalar>(kDop853A[s][j])) * k[j];
      }
      k[s] = f(t + static_cast<Scalar>(tableau::kDop853C[s]) * h, y);
    }
    r[0] = x1 - x0;
    r[1] = h * k[0] - r[0];
    r[2] = r[0] - h * k[12] - r[1];
    for (int i = 0; i < 4; ++i) {
      StateT d = StateT::Zero();
      for (int j = 0; j < 16; ++j) {
        if (tableau::kDop853D[i][j] != 0.0)
          d += static_cast<Scalar>(tableau::kDop853D[i][j]) * k[j];
      }
      r[3 + i] = h * d;
    }
  }

  /// The continuous extension at t0 + theta h, theta in [0, 1] (after prepare_dense()).
  [[nodiscard]] StateT dense(Scalar theta) const noexcept {
    const Scalar theta1 = Scalar(1) - theta;
    return x0 +
           theta *
               (r[0] +
                theta1 *
                    (r[1] +
                     theta * (r[2] +
                              theta1 * (r[3] + theta * (r[4] + theta1 * (r[5] + theta * r[6]))))));
  }
};

/// Settings of an adaptive Dormand-Prince run (Dopri5Options, Dop853Options).
template <class Scalar>
struct DormandPrinceOptions {
  /// Relative tolerance, allowed [10 eps, 0.1] (eps of Scalar: 2.2e-16 for double, 1.2e-7
  /// for float). The default is 1e-8 in double and 1e-5 in float.
  Scalar rtol = Scalar(sizeof(Scalar) >= 8 ? 1e-8 : 1e-5);
  /// Absolute tolerance [rad, rad/s], allowed (0, 1]; default 1e-10 in double, 1e-7 in float.
  Scalar atol = Scalar(sizeof(Scalar) >= 8 ? 1e-10 : 1e-7);
  /// Budget of attempted steps (accepted and rejected) for the whole run, allowed [1, 1e9].
  long max_steps = 1000000;
  Scalar initial_step = Scalar(0);  ///< first step [s]; 0: estimated (HNW I, sec. II.4)
  Scalar max_step = Scalar(0);      ///< largest step [s]; 0: the whole run. Allowed [0, t_end]
  /// Smallest step [s] the control may ask for; 0: only the round-off limit (a step shorter
  /// than 10 eps |t|). The last step, shortened to end at t_end, is exempt. Allowed [0, t_end].
  Scalar min_step = Scalar(0);
  /// Lund stabilisation of the step-size control (Gustafsson's PI controller as in Hairer's
  /// codes: h_new = h err^-(1/q - 0.75 beta) err_old^beta, q the error order + 1); a negative
  /// value selects the method's default, 0.04 for both (Hairer's codes: 0.04 for DOPRI5, 0 for
  /// DOP853; with 0.04 DOP853 rejects half as many steps on the leg). Allowed [-1, 0.2].
  Scalar beta = Scalar(-1);
  Scalar safety = Scalar(0.9);  ///< safety factor of the step-size control, allowed [0.5, 1)
};

/// DOPRI5 options (simulate() dispatches on the type).
template <class Scalar>
struct Dopri5Options : DormandPrinceOptions<Scalar> {};
/// DOP853 options.
template <class Scalar>
struct Dop853Options : DormandPrinceOptions<Scalar> {};

namespace detail {
/// The stepper of a Dormand-Prince options type (Dopri5Options, Dop853Options) for the state
/// of N joints; no `type` for any other, so that the simulate() overloads below take these two
/// only.
template <class Options, int N = 2>
struct DormandPrinceMethod {};
template <class Scalar, int N>
struct DormandPrinceMethod<Dopri5Options<Scalar>, N> {
  using type = Dopri5Stepper<Scalar, JointState<Scalar, N>>;
};
template <class Scalar, int N>
struct DormandPrinceMethod<Dop853Options<Scalar>, N> {
  using type = Dop853Stepper<Scalar, JointState<Scalar, N>>;
};
template <class Options, int N = 2>
using DormandPrinceStepper = typename DormandPrinceMethod<Options, N>::type;
}  // namespace detail

/// How a driver run ended. The flags are those of Hairer's codes (IDID).
enum class DormandPrinceStatus : std::int8_t {
  complete = 1,         ///< reached t_end
  too_much_work = -2,   ///< max_steps attempted steps used up
  step_too_small = -3,  ///< the step fell below min_step or the round-off limit
};

/// The kind of failure a status is (Errc::ok for complete).
constexpr Errc to_errc(DormandPrinceStatus s) noexcept {
  switch (s) {
    case DormandPrinceStatus::complete: return Errc::ok;
    case DormandPrinceStatus::too_much_work: return Errc::too_much_work;
    case DormandPrinceStatus::step_too_small: return Errc::step_too_small;
  }
  return Errc::integrator_failed;
}

/// What a driver run did.
template <class Scalar>
struct DormandPrinceResult {
  DormandPrinceStatus status = DormandPrinceStatus::complete;
  Scalar t_reached = Scalar(0);    ///< time of the last accepted step [s]
  Scalar last_step = Scalar(0);    ///< size of the last accepted step [s]
  Scalar failed_step = Scalar(0);  ///< the step that was too small (step_too_small) [s]
  long steps = 0;                  ///< accepted steps
  long rejected_steps = 0;         ///< rejected steps (error test failures)
  long rhs_evals = 0;              ///< evaluations of f, the initial-step estimate included
  std::size_t outputs = 0;         ///< output times written
};

namespace detail {

/// The starting step of HNW I, sec. II.4 ("Starting Step Size", Hairer's HINIT): an explicit
/// Euler step of size h0 = 0.01 |x0| / |f0| estimates the second derivative, and
/// h = (0.01 / max(|f0|, |f'|))^(1/order), both norms scaled as the error. One evaluation of f.
template <class Scalar, class StateT, class F>
Scalar initial_step(F&& f, Scalar t, const StateT& x, const StateT& f0, int order, Scalar hmax,
                    Scalar rtol, Scalar atol) noexcept(noexcept(f(t, x))) {
  const StateT sk = (x.cwiseAbs() * rtol).array() + atol;
  const Scalar dnf = f0.cwiseQuotient(sk).squaredNorm();
  const Scalar dny = x.cwiseQuotient(sk).squaredNorm();
  Scalar h = (dnf <= Scalar(1e-10) || dny <= Scalar(1e-10)) ? Scalar(1e-6)
                                                            : std::sqrt(dny / dnf) * Scalar(0.01);
  if (h > hmax) h = hmax;
  const StateT f1 = f(t + h, StateT(x + h * f0));
  const Scalar der2 = (f1 - f0).cwiseQuotient(sk).norm() / h;
  const Scalar der12 = der2 > std::sqrt(dnf) ? der2 : std::sqrt(dnf);
  const Scalar h1 = der12 <= Scalar(1e-15)
                        ? (h * Scalar(1e-3) > Scalar(1e-6) ? h * Scalar(1e-3) : Scalar(1e-6))
                        : std::pow(Scalar(0.01) / der12, Scalar(1) / static_cast<Scalar>(order));
  Scalar out = Scalar(100) * h;
  if (h1 < out) out = h1;
  if (hmax < out) out = hmax;
  return out;
}

}  // namespace detail

/// One adaptive run between its steps: the state integrate_dormand_prince() keeps, and the
/// driver's logic split at the step itself (prepare() before it, finish() after it), so that
/// runs can also advance side by side (integrate_dormand_prince_lanes). Allocation-free; the
/// stepper, f, the sink, the output times and the options must outlive the run.
template <class Stepper, class Scalar, class StateT, class F, class Sink>
struct DormandPrinceRun {
  static constexpr bool kNoexcept =
      noexcept(std::declval<F&>()(Scalar(0), std::declval<const StateT&>())) &&
      noexcept(std::declval<Sink&>()(Scalar(0), std::declval<const StateT&>()));

  Stepper& stepper;
  F& f;
  Sink& sink;
  const Scalar* out_times;
  std::size_t n_out;
  const DormandPrinceOptions<Scalar>& o;
  Scalar t_end;
  DormandPrinceResult<Scalar> res{};
  std::size_t next = 0;
  /// The smallest and largest step ratio h_new / h (the stepper's constants).
  static constexpr Scalar fac_min = static_cast<Scalar>(Stepper::kFacMin);
  static constexpr Scalar fac_max = static_cast<Scalar>(Stepper::kFacMax);
  Scalar beta{}, expo1{}, safe{}, hmax{}, log_min_facold{}, log_facold{};
  Scalar t{}, h{};
  StateT x{}, k1{};
  bool reject = false;
  bool last = false;
  long attempts = 0;

  DormandPrinceRun(Stepper& st, F& fn, Sink& sk, Scalar end, const Scalar* times, std::size_t n,
                   const DormandPrinceOptions<Scalar>& opt) noexcept
      : stepper(st), f(fn), sink(sk), out_times(times), n_out(n), o(opt), t_end(end) {}

  /// Writes the outputs at or before t0, evaluates f(t0, x0) and the starting step. False when
  /// there is nothing to integrate (t_end <= t0).
  bool start(Scalar t0, const StateT& x0) noexcept(kNoexcept) {
    res.t_reached = t0;
    while (next < n_out && out_times[next] <= t0) sink(out_times[next++], x0);
    res.outputs = next;
    if (!(t_end > t0)) return false;
    beta = o.beta < Scalar(0) ? static_cast<Scalar>(Stepper::kDefaultBeta) : o.beta;
    expo1 = Scalar(1) / static_cast<Scalar>(Stepper::kErrorOrder + 1) - beta * Scalar(0.75);
    safe = o.safety;
    hmax = o.max_step > Scalar(0) ? o.max_step : t_end - t0;
    t = t0;
    x = x0;
    k1 = f(t, x);
    res.rhs_evals = 1;
    h = o.initial_step;
    if (!(h > Scalar(0))) {
      h = detail::initial_step(f, t, x, k1, Stepper::kOrder, hmax, o.rtol, o.atol);
      res.rhs_evals += 1;
    }
    if (h > hmax) h = hmax;
    // log of the previous accepted error (Hairer's facold, at least 1e-4): the PI factor
    // err^expo1 / facold^beta is one exp of logs, and err's log serves the next step too.
    log_min_facold = std::log(Scalar(1e-4));
    log_facold = log_min_facold;
    return true;
  }

  /// Before an attempt: false (status set) when the step budget is spent or the step is too
  /// small; else the attempt is counted and h fixed (the last step ends at t_end).
  bool prepare() noexcept {
    if (attempts >= o.max_steps) {
      res.status = DormandPrinceStatus::too_much_work;
      return false;
    }
    const Scalar eps = std::numeric_limits<Scalar>::epsilon();
    if (!(Scalar(0.1) * h > std::abs(t) * eps) || h < o.min_step) {
      res.status = DormandPrinceStatus::step_too_small;
      res.failed_step = h;
      return false;
    }
    last = false;
    if (t + Scalar(1.01) * h >= t_end) {
      h = t_end - t;
      last = true;
    }
    ++attempts;
    return true;
  }

  /// After the attempt's step (its error estimate err): accepts it (outputs, first same as
  /// last) or rejects it, and chooses the next step. False when the run is complete.
  bool finish(Scalar err) noexcept(kNoexcept) {
    res.rhs_evals += Stepper::kEvalsPerStep;
    using std::isfinite;
    Scalar hnew;
    if (!isfinite(err)) {
      reject = true;
      ++res.rejected_steps;
      h = h * fac_min;
      return true;
    }
    // Hairer's PI control h_new = h / fac, fac = err^expo1 / facold^beta / safe clamped to
    // [1 / kFacMax, 1 / kFacMin], computed as the step ratio 1 / fac (no division: the control
    // is on the dependency chain from one step's last stage to the next step's second).
    const Scalar log_err = std::log(err);  // err = 0: -inf, and the ratio +inf is clamped below
    Scalar ratio = safe * std::exp(beta * log_facold - expo1 * log_err);
    if (ratio < fac_min) ratio = fac_min;
    if (ratio > fac_max) ratio = fac_max;
    hnew = h * ratio;
    if (err <= Scalar(1)) {
      log_facold = log_err > log_min_facold ? log_err : log_min_facold;
      ++res.steps;
      const Scalar t_new = last ? t_end : t + h;
      if (next < n_out && out_times[next] <= t_new) {
        bool dense_ready = false;
        while (next < n_out && out_times[next] <= t_new) {
          const Scalar ts = out_times[next++];
          if (ts == t_new) {
            sink(ts, stepper.x1);
          } else {
            if (!dense_ready) {
              stepper.prepare_dense(f, t);
              res.rhs_evals += Stepper::kEvalsPerDense;
              dense_ready = true;
            }
            sink(ts, stepper.dense((ts - t) / h));
          }
        }
        res.outputs = next;
      }
      x = stepper.x1;
      k1 = stepper.last_stage();  // f(t + h, x1): the next first stage (FSAL)
      t = t_new;
      res.t_reached = t;
      res.last_step = h;
      if (last) return false;
      if (hnew > hmax) hnew = hmax;
      if (reject && hnew > h) hnew = h;
      reject = false;
    } else {
      // err > 1 here: h_new = h / min(err^expo1 / safe, 1 / kFacMin).
      const Scalar shrink = safe * std::exp(-expo1 * log_err);
      hnew = h * (shrink > fac_min ? shrink : fac_min);
      reject = true;
      ++res.rejected_steps;
    }
    h = hnew;
    return true;
  }

  /// The prepared attempt's step on its own, then finish(). False when the run has ended.
  bool step_and_finish() noexcept(kNoexcept) {
    return finish(stepper.step(f, t, x, k1, h, o.rtol, o.atol));
  }

  /// One attempt on its own: prepare(), the step, finish(). False when the run has ended.
  bool attempt() noexcept(kNoexcept) { return prepare() && step_and_finish(); }
};

/// Integrates xdot = f(t, x) from (t0, x0) to t_end > t0 with an adaptive Dormand-Prince
/// method (Stepper: Dopri5Stepper or Dop853Stepper) and writes the state at each of the
/// `n_out` output times (increasing, in [t0, t_end]) through `sink(t, x)`.
///
/// Step-size control (HNW I, sec. II.4, with Hairer's PI "Lund stabilisation"): a step is
/// accepted when err <= 1 (err from Stepper::step); the next step is
/// h err^-(1/q - 0.75 beta) err_prev^beta / safety, its ratio to h clamped to [kFacMin,
/// kFacMax], never above max_step, and not larger than h right after a rejection; a rejected
/// step is retried with h err^-(1/q) / safety (not below kFacMin h). q = kErrorOrder + 1.
/// A non-finite error estimate (the right-hand side gave NaN or infinity) rejects the step and
/// divides it by 1/kFacMin. Output times inside a step come from the continuous extension: the
/// step is never shortened to hit an output time (only the last step ends at t_end exactly).
/// Stops with too_much_work after max_steps attempted steps, with step_too_small when the
/// control asks for a step below min_step or 10 eps |t|. Allocation-free; noexcept when f and
/// sink are.
template <class Stepper, class Scalar, class StateT, class F, class Sink>
DormandPrinceResult<Scalar> integrate_dormand_prince(
    Stepper& stepper, F&& f, Scalar t0, const StateT& x0, Scalar t_end, const Scalar* out_times,
    std::size_t n_out, const DormandPrinceOptions<Scalar>& o,
    Sink&& sink) noexcept(noexcept(f(t0, x0)) && noexcept(sink(t0, x0))) {
  DormandPrinceRun<Stepper, Scalar, StateT, std::remove_reference_t<F>,
                   std::remove_reference_t<Sink>>
      run(stepper, f, sink, t_end, out_times, n_out, o);
  if (run.start(t0, x0)) {
    while (run.attempt()) {
    }
  }
  return run.res;
}

/// Checks the options of an adaptive run against a (valid) problem. Fields: "rtol", "atol",
/// "max_steps", "initial_step", "max_step", "min_step", "beta", "safety".
template <class Scalar, int N>
Error validate(const DormandPrinceOptions<Scalar>& o,
               const SimulationProblem<Scalar, N>& p) noexcept {
  if (Error e = detail::check_tolerances(o.rtol, o.atol, o.max_steps)) return e;
  const double t_end = static_cast<double>(p.t_end);
  if (Error e = detail::check_range("initial_step", o.initial_step, 0.0, t_end, "s")) return e;
  if (Error e = detail::check_range("max_step", o.max_step, 0.0, t_end, "s")) return e;
  if (Error e = detail::check_range("min_step", o.min_step, 0.0, t_end, "s")) return e;
  if (Error e = detail::check_range("beta", o.beta, -1.0, 0.2, "")) return e;
  return detail::check_range("safety", o.safety, 0.5, 0.999, "");
}

namespace detail {

/// The right-hand side of the full model from its coefficients, built once.
template <class Scalar>
struct ModelDerivative {
  DynamicsCoefficients<Scalar> k;
  EXOLEG_FLATTEN State<Scalar> operator()(const State<Scalar>& x,
                                          const Vector2<Scalar>& tau) const noexcept {
    return state_derivative(k, x, tau);
  }
};

/// One Dormand-Prince simulation in its phases: set up (the checks and the output grid),
/// integrated (alone, or as a lane of integrate_dormand_prince_lanes), finished (statistics
/// and the failure report). Holds references into itself: built in place, never moved.
/// `Model` (a LegModel, or a LegChain of N joints) validates the problem and gives the energy
/// column.
template <class Scalar, class S, class Derivative, class Model = LegModel<Scalar>, int N = 2>
struct DormandPrinceJob {
  using StateN = JointState<Scalar, N>;
  /// f(t, x) = derivative(x, tau(t, x)).
  struct Rhs {
    const Derivative* derivative;
    const TorqueInput<Scalar, N>* torque;
    EXOLEG_HOT_CALL StateN operator()(Scalar t, const StateN& x) const {
      return (*derivative)(x, torque->at(t, x));
    }
  };
  /// Records one output time in the trajectory.
  struct Sink {
    Trajectory<Scalar, N>* out;
    const Model* model;
    const TorqueInput<Scalar, N>* torque;
    void operator()(Scalar t, const StateN& x) const {
      detail::record(*out, *model, t, x, torque->at(t, x));
    }
  };
  using Run = exoleg::DormandPrinceRun<S, Scalar, StateN, Rhs, Sink>;

  const Model& model;
  const SimulationProblem<Scalar, N>& problem;
  const DormandPrinceOptions<Scalar>& options;
  Derivative derivative;
  Simulation<Scalar, N> sim;
  std::vector<Scalar> times;
  S stepper;
  Rhs rhs;
  Sink sink;
  Run run;
  bool running = false;  ///< started and not yet ended

  DormandPrinceJob(const Model& m, Derivative d, const SimulationProblem<Scalar, N>& p,
                   const DormandPrinceOptions<Scalar>& o)
      : model(m),
        problem(p),
        options(o),
        derivative(std::move(d)),
        times(detail::start_simulation(sim, m, p, o, S::kName)),
        rhs{&derivative, &p.torque},
        sink{&sim.trajectory, &m, &p.torque},
        run(stepper, rhs, sink, p.t_end, times.data(), times.size(), o) {
    if (sim.status != SimulationStatus::invalid_input) {
      running = run.start(Scalar(0), p.initial_state);
    }
  }
  DormandPrinceJob(const DormandPrinceJob&) = delete;
  DormandPrinceJob& operator=(const DormandPrinceJob&) = delete;

  /// Runs the integration to its end (when it has not ended yet).
  void integrate() {
    if (running) {
      while (run.attempt()) {
      }
    }
    running = false;
  }

  /// The simulation with its statistics and, when the integrator failed, the report.
  Simulation<Scalar, N> finish() {
    if (sim.status == SimulationStatus::invalid_input) return std::move(sim);
    const DormandPrinceResult<Scalar>& r = run.res;
    sim.stats.steps = r.steps;
    sim.stats.error_test_failures = r.rejected_steps;
    sim.stats.rhs_evals = r.rhs_evals;
    sim.stats.last_step = static_cast<double>(r.last_step);
    sim.stats.t_reached = static_cast<double>(r.t_reached);
    if (r.status != DormandPrinceStatus::complete) {
      sim.status = SimulationStatus::integrator_failure;
      sim.failure.code = to_errc(r.status);
      sim.failure.flag = static_cast<int>(r.status);
      sim.failure.t_reached = static_cast<double>(r.t_reached);
      char text[200];
      if (r.status == DormandPrinceStatus::too_much_work) {
        sim.failure.flag_name = std::string(S::kFlagPrefix) + "_TOO_MUCH_WORK";
        std::snprintf(
            text, sizeof text,
            "the budget of max_steps = %ld attempted steps is used up before t_end = %.6g s",
            options.max_steps, static_cast<double>(problem.t_end));
      } else {
        sim.failure.flag_name = std::string(S::kFlagPrefix) + "_STEP_TOO_SMALL";
        std::snprintf(text, sizeof text,
                      "the step size %.3g s is below the minimum (min_step = %.3g s, or 10 eps "
                      "|t| at round-off): the solution is not smooth there, or diverges",
                      static_cast<double>(r.failed_step), static_cast<double>(options.min_step));
      }
      sim.failure.message = text;
    }
    return std::move(sim);
  }
};

template <class Scalar, class Stepper, class Derivative, class Model, int N>
Simulation<Scalar, N> simulate_dormand_prince(const Model& model, const Derivative& derivative,
                                              const SimulationProblem<Scalar, N>& problem,
                                              const DormandPrinceOptions<Scalar>& options) {
  DormandPrinceJob<Scalar, Stepper, Derivative, Model, N> job(model, derivative, problem,
                                                              options);
  job.integrate();
  return job.finish();
}

}  // namespace detail

/// Simulates the full nonlinear model (paper eq. 27) with DOPRI5 (Dopri5Options) or DOP853
/// (Dop853Options), float or double. Fails (status integrator_failure) with flag
/// DOPRI5_TOO_MUCH_WORK / DOP853_TOO_MUCH_WORK (-2) when max_steps attempted steps are spent,
/// DOPRI5_STEP_TOO_SMALL / DOP853_STEP_TOO_SMALL (-3) when the step falls below min_step or the
/// round-off limit (also what a right-hand side that keeps returning NaN ends in); the failure
/// names the time reached. Statistics: steps (accepted), error_test_failures (rejected steps),
/// rhs_evals, last_step, t_reached.
template <class Scalar, class Options, class Stepper = detail::DormandPrinceStepper<Options>>
Simulation<Scalar> simulate(const LegModel<Scalar>& model, const SimulationProblem<Scalar>& problem,
                            const Options& options) {
  return detail::simulate_dormand_prince<Scalar, Stepper>(
      model, detail::ModelDerivative<Scalar>{coefficients(model)}, problem, options);
}

/// A linear model (LinearDynamics, as simulate_linear() of sim/simulate.hpp) with DOPRI5 or
/// DOP853.
template <class Scalar, class Options, class Stepper = detail::DormandPrinceStepper<Options>>
Simulation<Scalar> simulate_linear(const LegModel<Scalar>& model,
                                   const LinearDynamics<Scalar>& linear,
                                   const SimulationProblem<Scalar>& problem,
                                   const Options& options) {
  if (Error e = validate(linear)) return detail::rejected<Scalar>(e, Stepper::kName);
  return detail::simulate_dormand_prince<Scalar, Stepper>(
      model,
      [&linear](const State<Scalar>& x, const Vector2<Scalar>& tau) noexcept {
        return linear.derivative(x, tau);
      },
      problem, options);
}

/// Simulates a leg of N joints (LegChain: the 3-link hip-knee-ankle leg, model/chain.hpp) with
/// DOPRI5 or DOP853, float or double; failures and statistics as for the 2-link leg above.
/// The right-hand side is the chain's closed form for N = 3 (ChainDerivative).
template <class Scalar, int N, class Options,
          class Stepper = detail::DormandPrinceStepper<Options, N>>
Simulation<Scalar, N> simulate(const LegChain<Scalar, N>& chain,
                               const SimulationProblem<Scalar, N>& problem,
                               const Options& options) {
  return detail::simulate_dormand_prince<Scalar, Stepper>(
      chain, detail::ChainDerivative<Scalar, N>(chain), problem, options);
}

}  // namespace exoleg
