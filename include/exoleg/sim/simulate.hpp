// exoleg: simulation of the leg over time, one interface for every integrator.
//
//   SimulationProblem (initial state, torque input, end time, output times)
//     -> simulate(model, problem, Rk4Options)      this header, fixed-step RK4, float or double
//     -> simulate(model, problem, CvodeOptions)    sim/cvode.hpp, SUNDIALS CVODE, double
//     -> simulate_linear(model, linear, problem, Rk4Options | CvodeOptions): the same for a
//        linear model (linearize.hpp's LinearDynamics), in absolute coordinates
//     -> Simulation (status, trajectory of times/states/torques/energy, integrator statistics)
//
// This is the desktop API (it allocates the trajectory and holds the torque law in a
// std::function); what a control loop calls is rk4_step() in sim/rk4.hpp. Nothing here
// depends on SUNDIALS.
#pragma once

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "exoleg/core/config.hpp"
#include "exoleg/core/error.hpp"
#include "exoleg/dynamics/chain.hpp"
#include "exoleg/dynamics/dynamics.hpp"
#include "exoleg/linear/linearize.hpp"
#include "exoleg/sim/rk4.hpp"

namespace exoleg {

// Every type below is templated on the number of joints N (2: knee and ankle, the paper's
// leg; 3: hip, knee and ankle, model/chain.hpp), N = 2 by default: a state has 2N entries
// [theta1, omega1, ..., thetaN, omegaN] [rad, rad/s], a torque N [N m].

/// A torque law tau(t, x) [N m] of time [s] and state [rad, rad/s, ...].
template <class Scalar, int N = 2>
using TorqueLaw = std::function<JointVector<Scalar, N>(Scalar, const JointState<Scalar, N>&)>;

/// Its Jacobian d tau / dx [N m/rad, N m s/rad] (N x 2N, state order), for CVODE's Newton
/// matrix.
template <class Scalar, int N = 2>
using TorqueLawJacobian =
    std::function<Eigen::Matrix<Scalar, N, 2 * N>(Scalar, const JointState<Scalar, N>&)>;

/// The joint torques [knee, ankle] [N m] applied during a simulation: a constant, or a law of
/// time and state (a controller). The law is evaluated wherever the integrator evaluates the
/// right-hand side (continuous time, not sampled); a sampled controller is simulated with
/// rk4_step() and a zero-order hold instead.
template <class Scalar, int N = 2>
struct TorqueInput {
  JointVector<Scalar, N> constant = JointVector<Scalar, N>::Zero();  ///< used when `law` is
                                                                     ///< empty [N m]
  TorqueLaw<Scalar, N> law;  ///< replaces `constant` when set
  /// d law / dx. Only CVODE uses it (in its Newton iteration, so it affects the cost, not the
  /// accuracy); when `law` is set and this is empty, CVODE differentiates `law` numerically.
  TorqueLawJacobian<Scalar, N> jacobian;

  /// The torque at time t [s] and state x.
  [[nodiscard]] JointVector<Scalar, N> at(Scalar t, const JointState<Scalar, N>& x) const {
    return law ? law(t, x) : constant;
  }
};

/// What to simulate. Time starts at 0.
template <class Scalar, int N = 2>
struct SimulationProblem {
  JointState<Scalar, N> initial_state = JointState<Scalar, N>::Zero();  ///< x(0) [rad, rad/s]
  TorqueInput<Scalar, N> torque{};
  Scalar t_end = Scalar(10);     ///< end time [s], allowed (0, 1e6]
  Scalar dt_out = Scalar(0.01);  ///< output step [s]: outputs at 0, dt, 2 dt, ..., t_end
  /// When not empty, replaces dt_out: the output times [s], strictly increasing, in [0, t_end].
  std::vector<Scalar> output_times;
};

/// Fixed-step RK4 (Hairer, Norsett, Wanner I, Table 1.2).
template <class Scalar>
struct Rk4Options {
  /// Largest step [s]. Each output interval is split into the fewest equal steps of at most
  /// this size, so that every output time is hit exactly (no interpolation).
  Scalar step = Scalar(0.001);
};

/// Statistics of one run (the CVODE names in brackets; RK4 fills steps, rhs_evals, last_step).
struct IntegratorStats {
  long steps = 0;                  ///< internal steps taken [CVodeGetNumSteps]
  long rhs_evals = 0;              ///< right-hand-side evaluations [CVodeGetNumRhsEvals]
  long jacobian_evals = 0;         ///< analytic Jacobian evaluations [CVodeGetNumJacEvals]
  long fd_jacobian_rhs_evals = 0;  ///< rhs calls for finite-difference Jacobians (0 when the
                                   ///< analytic Jacobian is used) [CVodeGetNumLinRhsEvals]
  long linear_setups = 0;          ///< Newton matrix factorizations [CVodeGetNumLinSolvSetups]
  long error_test_failures = 0;    ///< local error test failures [CVodeGetNumErrTestFails]
  long nonlinear_iterations = 0;   ///< Newton iterations [CVodeGetNumNonlinSolvIters]
  long nonlinear_failures = 0;     ///< Newton convergence failures [CVodeGetNumNonlinSolvConvFails]
  double last_step = 0.0;          ///< size of the last step taken [s]
  double t_reached = 0.0;          ///< time the integrator got to [s]
  const char* method = "";         ///< "rk4", "cvode-bdf" or "cvode-adams"
};

/// The samples of a trajectory, one per output time, all vectors of the same length.
template <class Scalar, int N = 2>
struct Trajectory {
  std::vector<Scalar> time;                       ///< [s]
  std::vector<JointState<Scalar, N>> state;       ///< [rad, rad/s, ...]
  std::vector<JointVector<Scalar, N>> torque;     ///< applied joint torques [N m]
  std::vector<Scalar> energy;           ///< total mechanical energy T + V [J]

  [[nodiscard]] std::size_t size() const noexcept { return time.size(); }
};

/// How a run ended (coarsely; Simulation::error() says why, as an Errc).
enum class SimulationStatus : std::uint8_t {
  complete = 0,            ///< every output time was reached
  invalid_input = 1,       ///< the problem or options were rejected (see Simulation::input_error)
  integrator_failure = 2,  ///< the integrator stopped early (see Simulation::failure)
};

/// Why an integrator stopped early: the kind (`code`, one of Errc's integrator failures, for a
/// program) and the integrator's own report (flag, its name, message: for a person).
struct IntegratorFailure {
  Errc code = Errc::ok;    ///< too_much_work, step_too_small, nonfinite_state or
                           ///< integrator_failed (each backend's flags mapped where it fails)
  int flag = 0;            ///< the integrator's return flag (CVODE's CV_... value; RK4: -1)
  std::string flag_name;   ///< e.g. "CV_TOO_MUCH_WORK", "RK4_NONFINITE_STATE"
  double t_reached = 0.0;  ///< time reached when it stopped [s]
  std::string message;     ///< the integrator's own explanation
};

/// The result of simulate(). Invariant: when `status != complete` the trajectory holds only
/// the outputs reached before the failure (possibly none) and must not be used as a result.
template <class Scalar, int N = 2>
struct Simulation {
  SimulationStatus status = SimulationStatus::complete;
  Error input_error{};          ///< set when status == invalid_input
  IntegratorFailure failure{};  ///< set when status == integrator_failure
  Trajectory<Scalar, N> trajectory;
  IntegratorStats stats;

  [[nodiscard]] bool ok() const noexcept { return status == SimulationStatus::complete; }

  /// Why the run did not complete, as the one vocabulary of failure (the one place a run's
  /// status becomes an Error): a default (falsy) Error when complete; `input_error` when
  /// rejected; for an integrator failure, Error{failure.code, field: the method ("dopri5"),
  /// value: the time reached [s], index: the steps taken (IndexKind::step)}.
  [[nodiscard]] Error error() const noexcept {
    if (status == SimulationStatus::invalid_input) return input_error;
    if (status != SimulationStatus::integrator_failure) return Error{};
    const Errc code = failure.code == Errc::ok ? Errc::integrator_failed : failure.code;
    return at(Error{code, stats.method, failure.t_reached, 0.0, 0.0, "s"}, stats.steps,
              IndexKind::step);
  }
};

inline constexpr double kMaxSimulationTime = 1e6;   ///< [s]
inline constexpr double kMaxOutputPoints = 1e6;     ///< outputs per run (memory: ~64 B each)
inline constexpr double kMaxRk4Steps = 1e8;         ///< RK4 steps per run (time bound)
inline constexpr double kMaxStateMagnitude = 1e6;   ///< |angle| [rad], |speed| [rad/s]
inline constexpr double kMaxTorqueMagnitude = 1e4;  ///< |constant torque| [N m]

namespace detail {

/// The output times of a problem (validated first).
template <class Scalar, int N>
std::vector<Scalar> output_grid(const SimulationProblem<Scalar, N>& p) {
  if (!p.output_times.empty()) return p.output_times;
  // n intervals: the last one may be shorter so that t_end itself is an output. The relative
  // slack keeps t_end = n dt (up to rounding) from adding a zero-length last interval.
  const Scalar ratio = p.t_end / p.dt_out;
  const Scalar slack = ratio * Scalar(16) * std::numeric_limits<Scalar>::epsilon();
  const long n = static_cast<long>(std::ceil(ratio - slack));
  std::vector<Scalar> t;
  t.reserve(static_cast<std::size_t>(n) + 1);
  for (long k = 0; k < n; ++k) t.push_back(static_cast<Scalar>(k) * p.dt_out);
  t.push_back(p.t_end);
  return t;
}

/// The checks the adaptive integrators' options share (dormand_prince.hpp, taylor.hpp): rtol
/// in [10 eps, 0.1], atol in [the smallest normal Scalar, 1] [rad, rad/s], max_steps in
/// [1, 1e9]. Fields "rtol", "atol", "max_steps".
template <class Scalar>
Error check_tolerances(const Scalar& rtol, const Scalar& atol, long max_steps) noexcept {
  const double eps = static_cast<double>(std::numeric_limits<Scalar>::epsilon());
  if (Error e = check_range("rtol", rtol, 10.0 * eps, 0.1, "")) return e;
  if (Error e = check_range("atol", atol, static_cast<double>(std::numeric_limits<Scalar>::min()),
                            1.0, ""))
    return e;
  if (max_steps < 1 || max_steps > 1000000000L) {
    return Error{Errc::out_of_range, "max_steps", static_cast<double>(max_steps), 1.0, 1e9, ""};
  }
  return Error{};
}

/// Appends one output; `m` (a LegModel or a LegChain) gives the energy column.
template <class Model, class Scalar, int N>
void record(Trajectory<Scalar, N>& out, const Model& m, Scalar t, const JointState<Scalar, N>& x,
            const JointVector<Scalar, N>& tau) {
  out.time.push_back(t);
  out.state.push_back(x);
  out.torque.push_back(tau);
  out.energy.push_back(total_energy(m, angles(x), velocities(x)));
}

}  // namespace detail

/// Checks a problem; a default (falsy) Error when it is valid. Fields: "initial_state",
/// "torque", "t_end", "dt_out", "output_times" (the first three of a vector with the entry's
/// index, IndexKind::element).
template <class Scalar, int N>
Error validate(const SimulationProblem<Scalar, N>& p) noexcept {
  for (int i = 0; i < 2 * N; ++i) {
    if (Error e = detail::check_range("initial_state", p.initial_state(i), -kMaxStateMagnitude,
                                      kMaxStateMagnitude, "rad, rad/s"))
      return at(e, i, IndexKind::element);
  }
  for (int i = 0; i < N; ++i) {
    if (Error e = detail::check_range("torque", p.torque.constant(i), -kMaxTorqueMagnitude,
                                      kMaxTorqueMagnitude, "N m"))
      return at(e, i, IndexKind::element);
  }
  if (Error e = detail::check_range("t_end", p.t_end, 1e-9, kMaxSimulationTime, "s")) return e;
  const double t_end = static_cast<double>(p.t_end);
  if (p.output_times.empty()) {
    const double min_dt = t_end / kMaxOutputPoints;
    if (Error e =
            detail::check_range("dt_out", p.dt_out, min_dt > 1e-9 ? min_dt : 1e-9, t_end, "s"))
      return e;
  } else {
    if (static_cast<double>(p.output_times.size()) > kMaxOutputPoints) {
      return Error{
          Errc::out_of_range, "output_times", static_cast<double>(p.output_times.size()), 1.0,
          kMaxOutputPoints,   "points"};
    }
    double previous = -1.0;  // the first time may be 0
    for (std::size_t i = 0; i < p.output_times.size(); ++i) {
      const Scalar& ts = p.output_times[i];
      const auto element = static_cast<long>(i);
      const double t = static_cast<double>(ts);
      // Strictly increasing inside [0, t_end]: the allowed interval of each time starts just
      // after the previous one.
      const double lo = previous < 0.0 ? 0.0 : previous;
      if (Error e = detail::check_range("output_times", ts, lo, t_end, "s")) {
        return at(e, element, IndexKind::element);
      }
      if (previous >= 0.0 && t <= previous) {
        return at(Error{Errc::out_of_range, "output_times", t, previous, t_end, "s"}, element,
                  IndexKind::element);
      }
      previous = t;
    }
  }
  return Error{};
}

/// Checks RK4 options against a (valid) problem. Field: "rk4_step", allowed
/// [max(1e-9, t_end / 1e8), 1] s.
template <class Scalar, int N>
Error validate(const Rk4Options<Scalar>& o, const SimulationProblem<Scalar, N>& p) noexcept {
  const double min_step = static_cast<double>(p.t_end) / kMaxRk4Steps;
  return detail::check_range("rk4_step", o.step, min_step > 1e-9 ? min_step : 1e-9, 1.0, "s");
}

namespace detail {

/// A run that did not start: status invalid_input with the error.
template <class Scalar, int N = 2>
Simulation<Scalar, N> rejected(const Error& e, const char* method) {
  Simulation<Scalar, N> sim;
  sim.stats.method = method;
  sim.status = SimulationStatus::invalid_input;
  sim.input_error = e;
  return sim;
}

/// The start every backend shares: validates the model, the problem and the backend's options
/// (`validate(options, problem)`, found by argument-dependent lookup), names the method, and
/// reserves one trajectory entry per output time. Returns the output times, or an empty list
/// with `sim.status = invalid_input` and the error when an input is rejected.
template <class Model, class Scalar, int N, class Options>
std::vector<Scalar> start_simulation(Simulation<Scalar, N>& sim, const Model& model,
                                     const SimulationProblem<Scalar, N>& problem,
                                     const Options& options, const char* method) {
  sim.stats.method = method;
  Error e = validate(model);
  if (!e) e = validate(problem);
  if (!e) e = validate(options, problem);
  if (e) {
    sim.status = SimulationStatus::invalid_input;
    sim.input_error = e;
    return {};
  }
  std::vector<Scalar> times = output_grid(problem);
  Trajectory<Scalar, N>& out = sim.trajectory;
  out.time.reserve(times.size());
  out.state.reserve(times.size());
  out.torque.reserve(times.size());
  out.energy.reserve(times.size());
  return times;
}

}  // namespace detail

inline constexpr double kMaxLinearModelEntry = 1e12;  ///< |entry| of A, B, xdot0, x0, u0

/// Checks a linear model before it is simulated: every entry of A, B, xdot0, x0 and u0 finite
/// and of magnitude at most 1e12 (mixed SI units). Field "linear_model".
template <class Scalar>
Error validate(const LinearDynamics<Scalar>& l) noexcept {
  const Scalar* blocks[] = {l.A.data(), l.B.data(), l.xdot0.data(), l.x0.data(), l.u0.data()};
  const int sizes[] = {16, 8, 4, 4, 2};
  for (int b = 0; b < 5; ++b) {
    for (int i = 0; i < sizes[b]; ++i) {
      if (Error e = detail::check_range("linear_model", blocks[b][i], -kMaxLinearModelEntry,
                                        kMaxLinearModelEntry, ""))
        return e;
    }
  }
  return Error{};
}

namespace detail {

/// The fewest equal RK4 steps of at most `step` [s] in an output interval [s] (at least one),
/// and their size h [s]: the grid of every fixed-step RK4 run (simulate_rk4, and the lanes of
/// simulate_batch, sim/batch.hpp).
template <class Scalar>
long rk4_substeps(const Scalar& interval, const Scalar& step, Scalar& h) noexcept {
  const Scalar ratio = interval / step;
  const Scalar slack = ratio * Scalar(16) * std::numeric_limits<Scalar>::epsilon();
  long n = static_cast<long>(std::ceil(ratio - slack));
  if (n < 1) n = 1;
  h = interval / static_cast<Scalar>(n);
  return n;
}

/// The RK4 loop both simulate() and simulate_linear() run: `derivative(x, tau)` is the plant's
/// xdot; `model` validates the problem and gives the energy column.
template <class Model, class Scalar, int N, class Derivative>
Simulation<Scalar, N> simulate_rk4(const Model& model, const Derivative& derivative,
                                   const SimulationProblem<Scalar, N>& problem,
                                   const Rk4Options<Scalar>& options) {
  using StateN = JointState<Scalar, N>;
  using TorqueN = JointVector<Scalar, N>;
  Simulation<Scalar, N> sim;
  const std::vector<Scalar> times = detail::start_simulation(sim, model, problem, options, "rk4");
  if (sim.status == SimulationStatus::invalid_input) return sim;
  Trajectory<Scalar, N>& out = sim.trajectory;

  const TorqueInput<Scalar, N>& torque = problem.torque;
  // The input argument of rk4_step is unused: the torque is part of the right-hand side.
  auto rhs = [&derivative, &torque](Scalar t, const StateN& x, const TorqueN&) {
    return StateN(derivative(x, torque.at(t, x)));
  };
  const TorqueN unused = TorqueN::Zero();
  Scalar t = Scalar(0);
  StateN x = problem.initial_state;
  for (const Scalar t_out : times) {
    const Scalar interval = t_out - t;
    if (interval > Scalar(0)) {
      Scalar h;
      const long n = rk4_substeps(interval, options.step, h);
      StateN next = x;
      for (long i = 0; i < n; ++i) {
        next = rk4_step(rhs, t + static_cast<Scalar>(i) * h, next, unused, h);
      }
      sim.stats.steps += n;
      sim.stats.last_step = static_cast<double>(h);
      // A finite state whose energy overflows (speeds beyond ~1e154 rad/s: a diverging motion
      // from an extreme but valid start, found by fuzz/fuzz_simulation.cpp) is no result either:
      // every recorded output is finite.
      using std::isfinite;
      if (!all_finite(next) ||
          !isfinite(static_cast<double>(total_energy(model, angles(next), velocities(next))))) {
        sim.status = SimulationStatus::integrator_failure;
        sim.failure.code = Errc::nonfinite_state;
        sim.failure.flag = -1;
        sim.failure.flag_name = "RK4_NONFINITE_STATE";
        sim.failure.t_reached = static_cast<double>(t);
        char interval_text[96];
        std::snprintf(interval_text, sizeof interval_text, "between t = %.6g s and t = %.6g s",
                      static_cast<double>(t), static_cast<double>(t_out));
        sim.failure.message = std::string("the state or its energy became NaN or infinite ") +
                              interval_text + " (a non-finite torque, or a diverging motion)";
        break;
      }
      x = next;
      t = t_out;
    }
    detail::record(out, model, t, x, torque.at(t, x));
  }
  sim.stats.rhs_evals = 4 * sim.stats.steps;
  sim.stats.t_reached = static_cast<double>(t);
  return sim;
}

}  // namespace detail

/// Simulates xdot = f(x, tau(t, x)) (the full nonlinear model, paper eq. 27 solved as a 2x2
/// system) with fixed-step RK4, in float or double.
/// Fails (status integrator_failure, flag_name "RK4_NONFINITE_STATE") if the state stops being
/// finite, e.g. because a torque law returned NaN; the failure names the last good time.
template <class Scalar>
Simulation<Scalar> simulate(const LegModel<Scalar>& model, const SimulationProblem<Scalar>& problem,
                            const Rk4Options<Scalar>& options) {
  return detail::simulate_rk4(
      model,
      [&model](const State<Scalar>& x, const Vector2<Scalar>& tau) noexcept {
        return state_derivative(model, x, tau);
      },
      problem, options);
}

namespace detail {
/// The right-hand side xdot(x, tau) of a leg of N joints (LegChain), built once: the generic
/// chain functions (dynamics/chain.hpp) ...
template <class Scalar, int N>
struct ChainDerivative {
  explicit ChainDerivative(const LegChain<Scalar, N>& c) : chain(c) {}
  LegChain<Scalar, N> chain;
  JointState<Scalar, N> operator()(const JointState<Scalar, N>& x,
                                   const JointVector<Scalar, N>& tau) const noexcept {
    return state_derivative(chain, x, tau);
  }
};
/// ... and for N = 3 the closed form (ThreeLinkCoefficients, its constants computed once).
template <class Scalar>
struct ChainDerivative<Scalar, 3> {
  explicit ChainDerivative(const LegChain<Scalar, 3>& c) : k(coefficients(c)) {}
  ThreeLinkCoefficients<Scalar> k;
  JointState<Scalar, 3> operator()(const JointState<Scalar, 3>& x,
                                   const JointVector<Scalar, 3>& tau) const noexcept {
    return state_derivative(k, x, tau);
  }
};
}  // namespace detail

/// Simulates a leg of N joints (LegChain: the 3-link hip-knee-ankle leg, model/chain.hpp) with
/// fixed-step RK4, float or double; the problem's states have 2N entries, its torques N;
/// failures as for the 2-link leg.
template <class Scalar, int N>
Simulation<Scalar, N> simulate(const LegChain<Scalar, N>& chain,
                               const SimulationProblem<Scalar, N>& problem,
                               const Rk4Options<Scalar>& options) {
  return detail::simulate_rk4(chain, detail::ChainDerivative<Scalar, N>(chain), problem, options);
}

/// Simulates a linear model, xdot = xdot0 + A (x - x0) + B (tau(t, x) - u0) (LinearDynamics of
/// linearize.hpp: the exact linearization or the paper-style one), with fixed-step RK4. States,
/// torques and output times are absolute, as for simulate(); `model` is the leg the linear
/// model approximates: the problem is validated against it, and the energy column is its
/// T + V [J] at the linear model's state (so that it shows how far the linear motion is from
/// one the leg could make). A linear model that is not finite is rejected (validate() above).
template <class Scalar>
Simulation<Scalar> simulate_linear(const LegModel<Scalar>& model,
                                   const LinearDynamics<Scalar>& linear,
                                   const SimulationProblem<Scalar>& problem,
                                   const Rk4Options<Scalar>& options) {
  if (Error e = validate(linear)) return detail::rejected<Scalar>(e, "rk4");
  return detail::simulate_rk4(
      model,
      [&linear](const State<Scalar>& x, const Vector2<Scalar>& tau) noexcept {
        return linear.derivative(x, tau);
      },
      problem, options);
}

#if EXOLEG_HAS_EXCEPTIONS
/// One readable line for an integrator failure: "CV_TOO_MUCH_WORK at t = 0.01 s: ...".
inline std::string to_string(const IntegratorFailure& f) {
  char t[32];
  std::snprintf(t, sizeof t, "%.6g", f.t_reached);
  return f.flag_name + " at t = " + t + " s: " + f.message;
}

/// Thrown by require_complete() when an integrator stopped early.
class IntegrationError : public std::runtime_error {
 public:
  explicit IntegrationError(IntegratorFailure f)
      : std::runtime_error("integration failed: " + to_string(f)), failure_(std::move(f)) {}
  [[nodiscard]] const IntegratorFailure& failure() const noexcept { return failure_; }

 private:
  IntegratorFailure failure_;
};

/// Throws InvalidInput (rejected problem) or IntegrationError (early stop) unless the run is
/// complete; returns the simulation otherwise.
template <class Scalar, int N>
Simulation<Scalar, N> require_complete(Simulation<Scalar, N> sim) {
  if (sim.status == SimulationStatus::invalid_input) throw InvalidInput(sim.input_error);
  if (sim.status == SimulationStatus::integrator_failure) throw IntegrationError(sim.failure);
  return sim;
}
#endif

}  // namespace exoleg
