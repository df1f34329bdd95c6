// exoleg CLI: what `simulate` and `reproduce` share — the trajectory as CSV, the integrator
// statistics as JSON, running an integrator chosen by name, and writing a file atomically.
#pragma once

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <sstream>
#include <string>

#include "cli_common.hpp"
#include "exoleg/sim/simulate.hpp"
#ifdef EXOLEG_CLI_WITH_CVODE
#include "exoleg/sim/cvode.hpp"
#endif

namespace exoleg::cli {

/// The CSV header of a trajectory (SI units, radians).
inline constexpr const char* kTrajectoryHeader = "t,theta1,omega1,theta2,omega2,tau1,tau2,energy";

/// One CSV row per output time; `prefix` (e.g. "2,0,") is written before each row.
inline void write_trajectory_csv(std::ostream& out, const Trajectory<double>& tr,
                                 const std::string& prefix = "") {
  char buf[512];
  for (std::size_t i = 0; i < tr.size(); ++i) {
    const State<double>& x = tr.state[i];
    const int n = std::snprintf(
        buf, sizeof buf, "%.10g,%.15g,%.15g,%.15g,%.15g,%.10g,%.10g,%.15g\n", tr.time[i], x(0),
        x(1), x(2), x(3), tr.torque[i](0), tr.torque[i](1), tr.energy[i]);
    out << prefix;
    out.write(buf, n);
  }
}

inline nlohmann::json stats_json(const IntegratorStats& s) {
  return {{"method", s.method},
          {"steps", s.steps},
          {"rhs_evals", s.rhs_evals},
          {"jacobian_evals", s.jacobian_evals},
          {"fd_jacobian_rhs_evals", s.fd_jacobian_rhs_evals},
          {"linear_setups", s.linear_setups},
          {"error_test_failures", s.error_test_failures},
          {"nonlinear_iterations", s.nonlinear_iterations},
          {"nonlinear_failures", s.nonlinear_failures},
          {"last_step", s.last_step},
          {"t_reached", s.t_reached}};
}

/// Which integrator a run uses and its settings, as the CLI options give them.
struct IntegratorChoice {
  std::string name = "cvode-bdf";  ///< cvode-bdf | cvode-adams | rk4
  double rk4_step = 0.001;
  double rtol = 1e-8;
  double atol = 1e-10;
  long max_steps = 1000000;
  double initial_step = 0.0;
};

/// The CLI option that corresponds to a library field of the simulation API.
inline std::string simulation_option_of(const std::string& field) {
  if (field == "initial_state") return "--state";
  if (field == "torque") return "--torque";
  if (field == "t_end") return "--t-end";
  if (field == "dt_out") return "--dt-out";
  if (field == "rk4_step") return "--rk4-step";
  if (field == "rtol") return "--rtol";
  if (field == "atol") return "--atol";
  if (field == "max_steps") return "--max-steps";
  if (field == "initial_step") return "--initial-step";
  return field;
}

/// Runs a simulation of the leg, or of the linear model `linear` when it is given; throws
/// UsageError for rejected input and RunFailure (exit 3) with the integrator's flag name, time
/// reached and message when it stops early.
inline Simulation<double> run_simulation(const LegModeld& model,
                                         const SimulationProblem<double>& problem,
                                         const IntegratorChoice& choice,
                                         const LinearDynamics<double>* linear = nullptr) {
  Simulation<double> sim;
  if (choice.name == "rk4") {
    const Rk4Options<double> o{choice.rk4_step};
    sim = linear != nullptr ? simulate_linear(model, *linear, problem, o)
                            : simulate(model, problem, o);
  } else if (choice.name == "cvode-bdf" || choice.name == "cvode-adams") {
#ifdef EXOLEG_CLI_WITH_CVODE
    CvodeOptions o;
    o.method = choice.name == "cvode-bdf" ? CvodeMethod::bdf : CvodeMethod::adams;
    o.rtol = choice.rtol;
    o.atol = choice.atol;
    o.max_steps = choice.max_steps;
    o.initial_step = choice.initial_step;
    sim = linear != nullptr ? simulate_linear(model, *linear, problem, o)
                            : simulate(model, problem, o);
#else
    throw UsageError(
        "--integrator " + choice.name +
        ": this exoleg was built without SUNDIALS (EXOLEG_WITH_SUNDIALS=OFF); use rk4");
#endif
  } else {
    throw UsageError("--integrator: '" + choice.name +
                     "' is not one of cvode-bdf, cvode-adams, rk4");
  }
  if (sim.status == SimulationStatus::invalid_input) {
    Error named = sim.input_error;
    const std::string option = simulation_option_of(named.field);
    named.field = option.c_str();
    throw UsageError(to_string(named));
  }
  if (sim.status == SimulationStatus::integrator_failure) {
    throw RunFailure(std::string(sim.stats.method) + " failed: " + to_string(sim.failure));
  }
  return sim;
}

/// Writes `content` to `path` through a temporary file in the same directory and a rename, so
/// that a failure never leaves a partial file. Throws RunFailure.
inline void write_file_atomically(const std::string& path, const std::string& content) {
  std::string tmpl = path + ".tmp-XXXXXX";
  const int fd = ::mkstemp(tmpl.data());
  if (fd < 0) {
    throw RunFailure("cannot create a file next to '" + path + "': " + std::strerror(errno));
  }
  const char* p = content.data();
  std::size_t left = content.size();
  while (left > 0) {
    const ssize_t n = ::write(fd, p, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      const int err = errno;
      ::close(fd);
      ::unlink(tmpl.c_str());
      throw RunFailure("cannot write '" + path + "': " + std::strerror(err));
    }
    p += n;
    left -= static_cast<std::size_t>(n);
  }
  // mkstemp creates the file 0600; give it the usual permissions of a data file.
  ::fchmod(fd, 0644);
  if (::close(fd) != 0 || std::rename(tmpl.c_str(), path.c_str()) != 0) {
    const int err = errno;
    ::unlink(tmpl.c_str());
    throw RunFailure("cannot write '" + path + "': " + std::strerror(err));
  }
}

}  // namespace exoleg::cli
