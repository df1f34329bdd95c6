#include "commands/integrator.hpp"

#include <string_view>

namespace exoleg::cli {

IntegratorKind integrator_kind(const std::string& name) {
  const Result<IntegratorKind> k = integrator_from_name(name);
  if (k.ok()) return k.value();
  if (k.error().code == Errc::unsupported) {
    throw UsageError("--integrator " + name +
                     ": this exoleg was built without SUNDIALS (EXOLEG_WITH_SUNDIALS=OFF); use "
                     "rk4, dopri5, dop853 or taylor");
  }
  throw UsageError("--integrator: '" + name + "' is not one of " + kIntegratorNames);
}

void reject_run_input(const Error& e) {
  if (e.code == Errc::unsupported && e.field != nullptr && std::string_view(e.field) == "linear") {
    throw UsageError("--integrator taylor expands the nonlinear model only; the linear model "
                     "takes rk4, dopri5, dop853 or CVODE");
  }
  if (e.code == Errc::unsupported && e.field != nullptr &&
      std::string_view(e.field) == "integrator") {
    throw UsageError("--integrator taylor takes the 2-link leg only (its series are of the "
                     "2-link closed form); with --links 3 use rk4, dopri5, dop853 or CVODE");
  }
  throw UsageError(describe(e));
}

namespace {
/// A run's result, or the CLI's error: UsageError for rejected input (naming the option,
/// option_of_field), RunFailure (exit 3) for an integrator that stopped early.
template <int N>
Simulation<double, N> checked(Simulation<double, N> sim) {
  if (sim.status == SimulationStatus::invalid_input) reject_run_input(sim.input_error);
  if (sim.status == SimulationStatus::integrator_failure) {
    throw RunFailure(std::string(sim.stats.method) + " failed: " + to_string(sim.failure));
  }
  return sim;
}
}  // namespace

Simulation<double> run_simulation(const LegModeld& model, const SimulationProblem<double>& problem,
                                  const IntegratorChoice& choice,
                                  const LinearDynamics<double>* linear) {
  return checked(exoleg::simulate(model, problem, integrator_kind(choice.name), choice, linear));
}

Simulation<double, 3> run_simulation(const LegChain<double, 3>& chain,
                                     const SimulationProblem<double, 3>& problem,
                                     const IntegratorChoice& choice) {
  return checked(exoleg::simulate(chain, problem, integrator_kind(choice.name), choice));
}

}  // namespace exoleg::cli
