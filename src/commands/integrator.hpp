// exoleg CLI: running an integrator chosen by name (`simulate`, `reproduce`), with its
// defaults taken from the library's option structs (Rk4Options, CvodeOptions).
#pragma once

#include <string>

#include "common/cli.hpp"
#include "exoleg/sim/simulate.hpp"
#include "exoleg/sim/taylor.hpp"

namespace exoleg::cli {

/// The integrators the tool offers, and the default: CVODE BDF when built with SUNDIALS.
inline constexpr const char* kIntegratorNames =
    "cvode-bdf, cvode-adams, rk4, dopri5, dop853, taylor";
#ifdef EXOLEG_CLI_WITH_CVODE
inline constexpr const char* kDefaultIntegrator = "cvode-bdf";
#else
inline constexpr const char* kDefaultIntegrator = "rk4";
#endif

/// Which integrator a run uses and its settings; the defaults are the library's.
struct IntegratorChoice {
  IntegratorChoice();
  std::string name = kDefaultIntegrator;  ///< cvode-bdf | cvode-adams | rk4 | dopri5 | dop853 |
                                          ///< taylor
  double rk4_step;                        ///< Rk4Options<double>{}.step [s]
  double rtol;                            ///< CvodeOptions{}.rtol (dopri5/dop853: the same)
  double atol;                            ///< CvodeOptions{}.atol (dopri5/dop853: the same)
  long max_steps;                         ///< CvodeOptions{}.max_steps (dopri5/dop853: attempts)
  double initial_step;                    ///< CvodeOptions{}.initial_step [s]
  double min_step = 0.0;                  ///< DormandPrinceOptions{}.min_step [s] (dopri5/dop853)
  int taylor_order = 0;                   ///< TaylorOptions{}.order (0: from the tolerance)
};

/// The library's TaylorOptions with the run's tolerances, budget and order.
TaylorOptions<double> taylor_options(const IntegratorChoice& choice);

/// Throws UsageError unless `name` is one of kIntegratorNames (built into this exoleg).
void check_integrator_name(const std::string& name);

/// Runs a simulation of the leg, or of the linear model `linear` when it is given; throws
/// UsageError for rejected input (naming the option, option_of_field) and RunFailure (exit 3)
/// with the integrator's flag name, time reached and message when it stops early.
Simulation<double> run_simulation(const LegModeld& model, const SimulationProblem<double>& problem,
                                  const IntegratorChoice& choice,
                                  const LinearDynamics<double>* linear = nullptr);

}  // namespace exoleg::cli
