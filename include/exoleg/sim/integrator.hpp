// exoleg: the integrator chosen by name, with one set of settings: the one mapping from a
// name ("dop853") and the settings of a run (IntegratorSettings) to the options struct of the
// integrator (Rk4Options, Dopri5Options, Dop853Options, TaylorOptions, CvodeOptions) and its
// simulate() overload. The CLI's simulate, reproduce and batch and the Python extension call it.
//
//   integrator_from_name("dop853")  -> IntegratorKind::dop853 (or an Error)
//   simulate(model, problem, kind, settings [, linear]) -> Simulation<double>
//   visit_integrator(kind, settings, f) -> f(the kind's options), e.g. simulate_batch
//
// CVODE exists only where SUNDIALS does: the exoleg::cvode target defines EXOLEG_WITH_CVODE=1
// for everything that links it (cmake/components.cmake), and only then does this header
// include sim/cvode.hpp. Without it the CVODE kinds still have their names, and
// integrator_from_name() rejects them (Errc::unsupported). Double precision (the desktop API).
#pragma once

#include <cstdint>
#include <string_view>
#include <type_traits>

#include "exoleg/core/error.hpp"
#include "exoleg/sim/dormand_prince.hpp"
#include "exoleg/sim/simulate.hpp"
#include "exoleg/sim/taylor.hpp"

#ifndef EXOLEG_WITH_CVODE
#define EXOLEG_WITH_CVODE 0
#endif
#if EXOLEG_WITH_CVODE
#include "exoleg/sim/cvode.hpp"
#endif

namespace exoleg {

/// The integrators simulate() offers (in the order of kIntegratorNames).
enum class IntegratorKind : std::uint8_t {
  cvode_bdf = 0,    ///< SUNDIALS CVODE, BDF with Newton (stiff), sim/cvode.hpp
  cvode_adams = 1,  ///< SUNDIALS CVODE, Adams-Moulton (non-stiff), sim/cvode.hpp
  rk4 = 2,          ///< fixed-step RK4, sim/simulate.hpp
  dopri5 = 3,       ///< Dormand-Prince 5(4), sim/dormand_prince.hpp
  dop853 = 4,       ///< Dormand-Prince 8(5,3), sim/dormand_prince.hpp
  taylor = 5,       ///< Taylor series of adaptive order, sim/taylor.hpp (constant torque only)
};

/// Whether this build has CVODE (SUNDIALS): EXOLEG_WITH_CVODE.
inline constexpr bool kHaveCvode = EXOLEG_WITH_CVODE != 0;

/// Every kind, in order, and the names of all of them (whether built or not), comma separated.
inline constexpr IntegratorKind kIntegratorKinds[] = {
    IntegratorKind::cvode_bdf, IntegratorKind::cvode_adams, IntegratorKind::rk4,
    IntegratorKind::dopri5,    IntegratorKind::dop853,      IntegratorKind::taylor};
inline constexpr const char* kIntegratorNames =
    "cvode-bdf, cvode-adams, rk4, dopri5, dop853, taylor";

/// The default integrator: CVODE BDF with SUNDIALS, RK4 without.
inline constexpr IntegratorKind kDefaultIntegrator =
    kHaveCvode ? IntegratorKind::cvode_bdf : IntegratorKind::rk4;

/// The name of a kind ("cvode-bdf", "cvode-adams", "rk4", "dopri5", "dop853", "taylor"): the
/// CLI's --integrator value and IntegratorStats::method of its runs.
constexpr const char* integrator_name(IntegratorKind k) noexcept {
  switch (k) {
    case IntegratorKind::cvode_bdf: return "cvode-bdf";
    case IntegratorKind::cvode_adams: return "cvode-adams";
    case IntegratorKind::rk4: return "rk4";
    case IntegratorKind::dopri5: return "dopri5";
    case IntegratorKind::dop853: return "dop853";
    case IntegratorKind::taylor: return "taylor";
  }
  return "";
}

/// Whether a kind is built into this exoleg (the CVODE kinds only with SUNDIALS).
constexpr bool integrator_available(IntegratorKind k) noexcept {
  return kHaveCvode || (k != IntegratorKind::cvode_bdf && k != IntegratorKind::cvode_adams);
}

/// The kind of a name. Errors (field "integrator"): unknown_name when `name` is none of
/// kIntegratorNames; unsupported when it names CVODE and this build has no SUNDIALS (value:
/// the kind's number).
constexpr Result<IntegratorKind> integrator_from_name(std::string_view name) noexcept {
  for (const IntegratorKind k : kIntegratorKinds) {
    if (name != integrator_name(k)) continue;
    if (!integrator_available(k)) {
      return Error{Errc::unsupported, "integrator", static_cast<double>(k), 0.0, 0.0, ""};
    }
    return k;
  }
  return Error{Errc::unknown_name, "integrator", 0.0, 0.0, 0.0, ""};
}

/// The settings of a run, whichever integrator it uses (each takes the ones it has); the
/// defaults are the library's option structs'. Fields are named as the Errors of the
/// integrators' validate() name them (the CLI maps them to --rk4-step, --rtol, ...).
struct IntegratorSettings {
  double rk4_step = Rk4Options<double>{}.step;  ///< largest RK4 step [s]
  /// Relative and absolute [rad, rad/s] tolerances of the adaptive integrators (CVODE's,
  /// Dormand-Prince's and Taylor's defaults are the same values).
  double rtol = DormandPrinceOptions<double>{}.rtol;
  double atol = DormandPrinceOptions<double>{}.atol;
  /// Step budget of the run (CVODE: internal steps; Dormand-Prince: attempted steps; Taylor:
  /// steps).
  long max_steps = DormandPrinceOptions<double>{}.max_steps;
  double initial_step = DormandPrinceOptions<double>{}.initial_step;  ///< [s]; 0: estimated
  double min_step = DormandPrinceOptions<double>{}.min_step;  ///< [s] (dopri5, dop853 only)
  int taylor_order = TaylorOptions<double>{}.order;  ///< 0: from the tolerance (taylor only)

  /// Checks the settings that kind `k` uses against a (valid) problem, as that integrator's
  /// validate(options, problem) does (the same Error, fields "rk4_step", "rtol", "atol",
  /// "max_steps", "initial_step", "min_step", "taylor_order"); a default Error when valid.
  /// Errors of integrator_from_name for a kind not built.
  template <int N>
  [[nodiscard]] Error validate(IntegratorKind k, const SimulationProblem<double, N>& problem) const;
};

namespace detail {
/// `o` with the settings every adaptive integrator takes: the tolerances and the step budget.
template <class Options>
Options with_tolerances(Options o, const IntegratorSettings& s) noexcept {
  o.rtol = s.rtol;
  o.atol = s.atol;
  o.max_steps = s.max_steps;
  return o;
}
}  // namespace detail

/// The options struct of each kind with these settings.
inline Rk4Options<double> rk4_options(const IntegratorSettings& s) noexcept {
  return Rk4Options<double>{s.rk4_step};
}
inline DormandPrinceOptions<double> dormand_prince_options(const IntegratorSettings& s) noexcept {
  DormandPrinceOptions<double> o = detail::with_tolerances(DormandPrinceOptions<double>{}, s);
  o.initial_step = s.initial_step;
  o.min_step = s.min_step;
  return o;
}
inline TaylorOptions<double> taylor_options(const IntegratorSettings& s) noexcept {
  TaylorOptions<double> o = detail::with_tolerances(TaylorOptions<double>{}, s);
  o.order = s.taylor_order;
  return o;
}
#if EXOLEG_WITH_CVODE
inline CvodeOptions cvode_options(IntegratorKind k, const IntegratorSettings& s) noexcept {
  CvodeOptions o = detail::with_tolerances(CvodeOptions{}, s);
  o.method = k == IntegratorKind::cvode_adams ? CvodeMethod::adams : CvodeMethod::bdf;
  o.initial_step = s.initial_step;
  return o;
}
#endif

/// Calls f with the options struct of kind `k` built from `s` (Rk4Options<double>,
/// Dopri5Options<double>, Dop853Options<double>, TaylorOptions<double>, CvodeOptions) and
/// returns what f returns; every overload of f must return the same type R. The one place a
/// kind becomes its options. Precondition: integrator_available(k) (else returns R{}).
template <class F>
auto visit_integrator(IntegratorKind k, const IntegratorSettings& s, F&& f)
    -> decltype(f(Rk4Options<double>{})) {
  switch (k) {
    case IntegratorKind::rk4: return f(rk4_options(s));
    case IntegratorKind::dopri5: return f(Dopri5Options<double>{dormand_prince_options(s)});
    case IntegratorKind::dop853: return f(Dop853Options<double>{dormand_prince_options(s)});
    case IntegratorKind::taylor: return f(taylor_options(s));
    case IntegratorKind::cvode_bdf:
    case IntegratorKind::cvode_adams:
#if EXOLEG_WITH_CVODE
      return f(cvode_options(k, s));
#else
      break;
#endif
  }
  return decltype(f(Rk4Options<double>{})){};
}

namespace detail {
/// Errc::unsupported, field "integrator", for a kind that does not take a leg of N joints
/// (taylor: its series are of the 2-link leg's closed form only); a default Error otherwise.
template <int N>
constexpr Error check_integrator_joints(IntegratorKind k) noexcept {
  if (N != 2 && k == IntegratorKind::taylor) {
    return Error{Errc::unsupported, "integrator", 0.0, 0.0, 0.0, ""};
  }
  return Error{};
}
}  // namespace detail

template <int N>
Error IntegratorSettings::validate(IntegratorKind k,
                                   const SimulationProblem<double, N>& problem) const {
  if (!integrator_available(k)) return integrator_from_name(integrator_name(k)).error();
  if (Error e = detail::check_integrator_joints<N>(k)) return e;
  return visit_integrator(k, *this, [&problem](const auto& o) -> Error {
    using exoleg::validate;
    if constexpr (N != 2 && std::is_same_v<std::decay_t<decltype(o)>, TaylorOptions<double>>) {
      return Error{Errc::unsupported, "integrator", 0.0, 0.0, 0.0, ""};
    } else {
      return validate(o, problem);
    }
  });
}

/// Simulates the leg (or, when `linear` is given, that linear model of it; simulate_linear)
/// with integrator `k` and settings `s`: the kind's simulate() overload with its options
/// (visit_integrator). The result's error() is the one Error of a failed run: the kind's
/// rejection of the model, problem or settings (as its own simulate() reports it), or its
/// failure (too_much_work, step_too_small, nonfinite_state, integrator_failed). Before the
/// run: Errc::unsupported, field "integrator", when k is not built (CVODE without SUNDIALS);
/// Errc::unsupported, field "linear", for taylor with a linear model (its series are of the
/// nonlinear model only).
inline Simulation<double> simulate(const LegModeld& model, const SimulationProblem<double>& problem,
                                   IntegratorKind k, const IntegratorSettings& s,
                                   const LinearDynamics<double>* linear = nullptr) {
  if (!integrator_available(k)) {
    return detail::rejected<double>(integrator_from_name(integrator_name(k)).error(),
                                    integrator_name(k));
  }
  if (linear != nullptr && k == IntegratorKind::taylor) {
    return detail::rejected<double>(Error{Errc::unsupported, "linear", 0.0, 0.0, 0.0, ""},
                                    integrator_name(k));
  }
  return visit_integrator(k, s, [&](const auto& o) {
    if constexpr (std::is_same_v<std::decay_t<decltype(o)>, TaylorOptions<double>>) {
      return simulate(model, problem, o);
    } else {
      return linear != nullptr ? simulate_linear(model, *linear, problem, o)
                               : simulate(model, problem, o);
    }
  });
}

/// Simulates a leg of N joints (LegChain: the 3-link hip-knee-ankle leg, model/chain.hpp) with
/// integrator `k` and settings `s`, as the 2-link simulate() above; every kind but taylor
/// (Errc::unsupported, field "integrator": its series are of the 2-link closed form only).
template <int N>
Simulation<double, N> simulate(const LegChain<double, N>& chain,
                               const SimulationProblem<double, N>& problem, IntegratorKind k,
                               const IntegratorSettings& s) {
  if (!integrator_available(k)) {
    return detail::rejected<double, N>(integrator_from_name(integrator_name(k)).error(),
                                       integrator_name(k));
  }
  if (Error e = detail::check_integrator_joints<N>(k)) {
    return detail::rejected<double, N>(e, integrator_name(k));
  }
  return visit_integrator(k, s, [&](const auto& o) -> Simulation<double, N> {
    if constexpr (std::is_same_v<std::decay_t<decltype(o)>, TaylorOptions<double>>) {
      return detail::rejected<double, N>(detail::check_integrator_joints<N>(k),
                                         integrator_name(k));
    } else {
      return simulate(chain, problem, o);
    }
  });
}

}  // namespace exoleg
