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

Simulation<double> run_simulation(const LegModeld& model, const SimulationProblem<double>& problem,
                                  const IntegratorChoice& choice,
                                  const LinearDynamics<double>* linear) {
  const IntegratorKind kind = integrator_kind(choice.name);
  Simulation<double> sim = exoleg::simulate(model, problem, kind, choice, linear);
  if (sim.status == SimulationStatus::invalid_input) {
    const Error& e = sim.input_error;
    if (e.code == Errc::unsupported && std::string_view(e.field) == "linear") {
      throw UsageError("--integrator taylor expands the nonlinear model only; the linear model "
                       "takes rk4, dopri5, dop853 or CVODE");
    }
    throw UsageError(describe(e));
  }
  if (sim.status == SimulationStatus::integrator_failure) {
    throw RunFailure(std::string(sim.stats.method) + " failed: " + to_string(sim.failure));
  }
  return sim;
}

}  // namespace exoleg::cli
