#include "commands/integrator.hpp"

#include "exoleg/sim/dormand_prince.hpp"
#include "exoleg/sim/taylor.hpp"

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
// Without SUNDIALS the tolerances and budget are those of the Dormand-Prince integrators
// (the same values as CvodeOptions'); check_integrator_name refuses CVODE.
IntegratorChoice::IntegratorChoice()
    : rk4_step(Rk4Options<double>{}.step),
      rtol(Dopri5Options<double>{}.rtol),
      atol(Dopri5Options<double>{}.atol),
      max_steps(Dopri5Options<double>{}.max_steps),
      initial_step(Dopri5Options<double>{}.initial_step) {}
#endif

TaylorOptions<double> taylor_options(const IntegratorChoice& choice) {
  TaylorOptions<double> o;
  o.rtol = choice.rtol;
  o.atol = choice.atol;
  o.max_steps = choice.max_steps;
  o.order = choice.taylor_order;
  return o;
}

void check_integrator_name(const std::string& name) {
  if (name != "rk4" && name != "cvode-bdf" && name != "cvode-adams" && name != "dopri5" &&
      name != "dop853" && name != "taylor") {
    throw UsageError("--integrator: '" + name + "' is not one of " + kIntegratorNames);
  }
#ifndef EXOLEG_CLI_WITH_CVODE
  if (name == "cvode-bdf" || name == "cvode-adams") {
    throw UsageError("--integrator " + name +
                     ": this exoleg was built without SUNDIALS (EXOLEG_WITH_SUNDIALS=OFF); use "
                     "rk4, dopri5, dop853 or taylor");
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
  } else if (choice.name == "dopri5" || choice.name == "dop853") {
    DormandPrinceOptions<double> o;
    o.rtol = choice.rtol;
    o.atol = choice.atol;
    o.max_steps = choice.max_steps;
    o.initial_step = choice.initial_step;
    o.min_step = choice.min_step;
    if (choice.name == "dopri5") {
      const Dopri5Options<double> d{o};
      sim = linear != nullptr ? simulate_linear(model, *linear, problem, d)
                              : simulate(model, problem, d);
    } else {
      const Dop853Options<double> d{o};
      sim = linear != nullptr ? simulate_linear(model, *linear, problem, d)
                              : simulate(model, problem, d);
    }
  } else if (choice.name == "taylor") {
    if (linear != nullptr) {
      throw UsageError("--integrator taylor expands the nonlinear model only; the linear model "
                       "takes rk4, dopri5, dop853 or CVODE");
    }
    sim = simulate(model, problem, taylor_options(choice));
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
