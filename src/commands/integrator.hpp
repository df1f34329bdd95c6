// exoleg CLI: the integrator of a run chosen by name (`simulate`, `reproduce`, `batch`): its
// --integrator value beside the library's settings (sim/integrator.hpp: the one mapping from a
// name to an integrator and its options), and the CLI's messages for its errors.
#pragma once

#include <string>

#include "common/cli.hpp"
#include "exoleg/sim/integrator.hpp"

namespace exoleg::cli {

/// The integrators the tool offers (all the library's names), and the default: CVODE BDF
/// when built with SUNDIALS, RK4 without.
using exoleg::kIntegratorNames;
inline constexpr const char* kDefaultIntegrator = integrator_name(exoleg::kDefaultIntegrator);

/// Which integrator a run uses (--integrator) and its settings (--rk4-step, --rtol, ...); the
/// defaults are the library's (IntegratorSettings).
struct IntegratorChoice : IntegratorSettings {
  std::string name = kDefaultIntegrator;  ///< one of kIntegratorNames
};

/// The kind of an --integrator value; throws UsageError unless it is one of kIntegratorNames
/// built into this exoleg.
IntegratorKind integrator_kind(const std::string& name);

/// Throws UsageError unless `name` is one of kIntegratorNames (built into this exoleg).
inline void check_integrator_name(const std::string& name) { (void)integrator_kind(name); }

/// Throws the UsageError of a run's rejected input `e` (a problem's, a model's or the
/// integrator settings'): describe(e), naming the option, or for Errc::unsupported the
/// integrator that does not take a linear model or a 3-link leg (taylor) and the ones that do.
[[noreturn]] void reject_run_input(const Error& e);

/// Runs a simulation of the leg, or of the linear model `linear` when it is given (the
/// library's simulate(model, problem, kind, settings, linear)); throws UsageError for rejected
/// input (naming the option, option_of_field) and RunFailure (exit 3) with the integrator's
/// flag name, time reached and message when it stops early.
Simulation<double> run_simulation(const LegModeld& model, const SimulationProblem<double>& problem,
                                  const IntegratorChoice& choice,
                                  const LinearDynamics<double>* linear = nullptr);

/// The same for the 3-link leg (--links 3); taylor is refused (UsageError: its series are of
/// the 2-link leg only).
Simulation<double, 3> run_simulation(const LegChain<double, 3>& chain,
                                     const SimulationProblem<double, 3>& problem,
                                     const IntegratorChoice& choice);

}  // namespace exoleg::cli
