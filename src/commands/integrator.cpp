#include "commands/integrator.hpp"

#ifdef EXOLEG_CLI_WITH_CVODE
#include "exoleg/sim/cvode.hpp"
#endif

namespace exoleg::cli {

#ifdef EXOLEG_CLI_WITH_CVODE
IntegratorChoice::IntegratorChoice()
    : rk4_step(Rk4Options<double>{}.step),
      rtol(CvodeOptions{}.rtol),
      atol(CvodeOptions{}.atol),
      max_steps(CvodeOptions{}.max_steps),
      initial_step(CvodeOptions{}.initial_step) {}
#else
// Without SUNDIALS the CVODE settings are never used (check_integrator_name refuses CVODE).
IntegratorChoice::IntegratorChoice()
    : rk4_step(Rk4Options<double>{}.step), rtol(0), atol(0), max_steps(1), initial_step(0) {}
#endif

void check_integrator_name(const std::string& name) {
  if (name != "rk4" && name != "cvode-bdf" && name != "cvode-adams") {
    throw UsageError("--integrator: '" + name + "' is not one of " + kIntegratorNames);
  }
#ifndef EXOLEG_CLI_WITH_CVODE
  if (name != "rk4") {
    throw UsageError(
        "--integrator " + name +
        ": this exoleg was built without SUNDIALS (EXOLEG_WITH_SUNDIALS=OFF); use rk4");
  }
#endif
}

Simulation<double> run_simulation(const LegModeld& model, const SimulationProblem<double>& problem,
                                  const IntegratorChoice& choice,
                                  const LinearDynamics<double>* linear) {
  check_integrator_name(choice.name);
  Simulation<double> sim;
  if (choice.name == "rk4") {
    const Rk4Options<double> o{choice.rk4_step};
    sim = linear != nullptr ? simulate_linear(model, *linear, problem, o)
                            : simulate(model, problem, o);
  } else {
#ifdef EXOLEG_CLI_WITH_CVODE
    CvodeOptions o;
    o.method = choice.name == "cvode-bdf" ? CvodeMethod::bdf : CvodeMethod::adams;
    o.rtol = choice.rtol;
    o.atol = choice.atol;
    o.max_steps = choice.max_steps;
    o.initial_step = choice.initial_step;
    sim = linear != nullptr ? simulate_linear(model, *linear, problem, o)
                            : simulate(model, problem, o);
#endif
  }
  if (sim.status == SimulationStatus::invalid_input) throw UsageError(describe(sim.input_error));
  if (sim.status == SimulationStatus::integrator_failure) {
    throw RunFailure(std::string(sim.stats.method) + " failed: " + to_string(sim.failure));
  }
  return sim;
}

}  // namespace exoleg::cli
