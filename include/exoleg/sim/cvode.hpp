// exoleg: the SUNDIALS CVODE backend of simulate() (component exoleg::cvode, SUNDIALS 6.4).
//
// CVODE's variable-order, variable-step BDF method (the family of MATLAB's ode15s, which the
// paper used) or Adams-Moulton method, with a dense Newton matrix built from the analytic
// Jacobian of the model (state_jacobians(...).A, linearize.hpp), never finite differences of
// the right-hand side. Outputs come from CVODE's interpolant (CV_NORMAL mode), so output times
// do not shorten the internal steps. References: Hindmarsh et al., "SUNDIALS: Suite of
// nonlinear and differential/algebraic equation solvers", ACM TOMS 31 (2005); the CVODE 6.4
// user guide (sec. 4.5 "User-callable functions").
//
// Desktop only (double, allocates, uses SUNDIALS): the only header of exoleg that includes
// SUNDIALS. Every SUNDIALS object is owned by a unique_ptr with the matching destructor.
#pragma once

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <limits>
#include <memory>
#include <string>
#include <type_traits>
#include <utility>

#include "exoleg/linear/chain_jacobians.hpp"
#include "exoleg/linear/linearize.hpp"
#include "exoleg/sim/simulate.hpp"

static_assert(std::is_same_v<realtype, double>, "exoleg::cvode needs SUNDIALS built for double");

namespace exoleg {

/// CVODE's linear multistep family.
enum class CvodeMethod : std::uint8_t {
  bdf,    ///< backward differentiation formulas, orders 1-5 (stiff problems; ode15s-like)
  adams,  ///< Adams-Moulton, orders 1-12 (non-stiff problems)
};

/// Options of a CVODE run.
struct CvodeOptions {
  CvodeMethod method = CvodeMethod::bdf;
  double rtol = 1e-8;   ///< relative tolerance, allowed [0, 0.1]
  double atol = 1e-10;  ///< absolute tolerance [rad, rad/s], allowed (0, 1]
  /// Budget of internal steps for the whole run, allowed [1, 1e9]. (CVODE's own mxstep counts
  /// the steps towards one output time; exoleg sets it to what is left of this budget before
  /// each output, so a run stops with CV_TOO_MUCH_WORK once `max_steps` steps are spent.)
  long max_steps = 1000000;
  double initial_step = 0.0;  ///< first step [s]; 0: CVODE estimates it. Allowed [0, t_end]
  double max_step = 0.0;      ///< largest step [s]; 0: no limit. Allowed [0, t_end]
};

/// Checks CVODE options against a (valid) problem. Fields: "rtol", "atol", "max_steps",
/// "initial_step", "max_step".
template <int N>
Error validate(const CvodeOptions& o, const SimulationProblem<double, N>& p) noexcept {
  if (Error e = detail::check_range("rtol", o.rtol, 0.0, 0.1, "")) return e;
  if (Error e = detail::check_range("atol", o.atol, std::numeric_limits<double>::min(), 1.0, ""))
    return e;
  if (o.max_steps < 1 || o.max_steps > 1000000000L) {
    return Error{Errc::out_of_range, "max_steps", static_cast<double>(o.max_steps), 1.0, 1e9, ""};
  }
  if (Error e = detail::check_range("initial_step", o.initial_step, 0.0, p.t_end, "s")) return e;
  return detail::check_range("max_step", o.max_step, 0.0, p.t_end, "s");
}

namespace detail {

struct CvodeContextDeleter {
  void operator()(SUNContext c) const noexcept { SUNContext_Free(&c); }
};
struct CvodeVectorDeleter {
  void operator()(N_Vector v) const noexcept { N_VDestroy(v); }
};
struct CvodeMatrixDeleter {
  void operator()(SUNMatrix m) const noexcept { SUNMatDestroy(m); }
};
struct CvodeSolverDeleter {
  void operator()(SUNLinearSolver s) const noexcept { SUNLinSolFree(s); }
};
struct CvodeMemoryDeleter {
  void operator()(void* mem) const noexcept { CVodeFree(&mem); }
};
using CvodeContext = std::unique_ptr<std::remove_pointer_t<SUNContext>, CvodeContextDeleter>;
using CvodeVector = std::unique_ptr<std::remove_pointer_t<N_Vector>, CvodeVectorDeleter>;
using CvodeMatrix = std::unique_ptr<std::remove_pointer_t<SUNMatrix>, CvodeMatrixDeleter>;
using CvodeSolver = std::unique_ptr<std::remove_pointer_t<SUNLinearSolver>, CvodeSolverDeleter>;
using CvodeMemory = std::unique_ptr<void, CvodeMemoryDeleter>;

inline std::string seconds_text(double t) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g s", t);
  return buf;
}

/// The kind of failure of a CVODE return flag: CV_TOO_MUCH_WORK too_much_work; CV_TOO_MUCH_ACC
/// (more accuracy asked than double gives: the step at the round-off limit) step_too_small; the
/// right-hand side's failures (a non-finite torque, a law that threw) nonfinite_state; any
/// other (error test, convergence, set-up, memory) integrator_failed.
inline Errc cvode_errc(int flag) noexcept {
  switch (flag) {
    case CV_SUCCESS: return Errc::ok;
    case CV_TOO_MUCH_WORK: return Errc::too_much_work;
    case CV_TOO_MUCH_ACC: return Errc::step_too_small;
    case CV_RHSFUNC_FAIL:
    case CV_FIRST_RHSFUNC_ERR:
    case CV_REPTD_RHSFUNC_ERR:
    case CV_UNREC_RHSFUNC_ERR: return Errc::nonfinite_state;
    default: return Errc::integrator_failed;
  }
}

/// CVODE's name of a return flag ("CV_TOO_MUCH_WORK"); CVodeGetReturnFlagName mallocs it.
inline std::string cvode_flag_name(int flag) {
  char* name = CVodeGetReturnFlagName(flag);
  if (name == nullptr) return "CV_FLAG_" + std::to_string(flag);
  std::string s(name);
  std::free(name);  // NOLINT(cppcoreguidelines-no-malloc): allocated by SUNDIALS with malloc
  return s;
}

/// What the C callbacks need; they never let an exception cross into C.
struct CvodeMessages {
  std::string callback_error;  ///< why a callback failed unrecoverably
  std::string last_message;    ///< CVODE's last error message (from the error handler)
};

/// The callbacks' data for a leg `Model` of N joints (LegModeld, or LegChain<double, N>).
template <class Model, int N>
struct CvodeUserData : CvodeMessages {
  const Model* model = nullptr;
  /// When set, the plant is this linear model (simulate_linear, 2-link only) instead of
  /// `model`.
  const LinearDynamics<double>* linear = nullptr;
  const TorqueInput<double, N>* torque = nullptr;
};

template <int N>
JointState<double, N> state_of(N_Vector y) noexcept {
  return Eigen::Map<const JointState<double, N>>(N_VGetArrayPointer(y));
}

/// xdot of the plant: the linear model when set, else the leg.
template <class Model, int N>
JointState<double, N> plant_derivative(const CvodeUserData<Model, N>& ud,
                                       const JointState<double, N>& x,
                                       const JointVector<double, N>& tau) noexcept {
  if constexpr (N == 2) {
    if (ud.linear != nullptr) return ud.linear->derivative(x, tau);
  }
  return state_derivative(*ud.model, x, tau);
}

/// A = df/dx and B = df/du of the plant at (x, tau): analytic for the 2-link leg
/// (state_jacobians, linearize.hpp), by automatic differentiation for a chain
/// (chain_state_jacobians, linear/chain_jacobians.hpp), A and B themselves for a linear model.
template <class Model, int N>
void plant_jacobians(const CvodeUserData<Model, N>& ud, const JointState<double, N>& x,
                     const JointVector<double, N>& tau, Eigen::Matrix<double, 2 * N, 2 * N>& A,
                     Eigen::Matrix<double, 2 * N, N>& B) noexcept {
  if constexpr (N == 2 && std::is_same_v<Model, LegModeld>) {
    if (ud.linear != nullptr) {
      A = ud.linear->A;
      B = ud.linear->B;
      return;
    }
    const StateJacobians<double> J = state_jacobians(*ud.model, x, tau);
    A = J.A;
    B = J.B;
  } else {
    const ChainStateJacobians<double, N> J = chain_state_jacobians(*ud.model, x, tau);
    A = J.A;
    B = J.B;
  }
}

/// Runs `body` (which calls the user's torque law) so that no exception crosses into C: an
/// exception is kept in ud->callback_error and makes this return false.
template <class Body>
bool guarded_torque_call(CvodeMessages* ud, const Body& body) noexcept {
  try {
    body();
    return true;
  } catch (const std::exception& e) {
    ud->callback_error = std::string("the torque law threw: ") + e.what();
  } catch (...) {
    ud->callback_error = "the torque law threw an unknown exception";
  }
  return false;
}

/// xdot = f(t, x). Returns 0, 1 (recoverable: a non-finite derivative, CVODE retries with a
/// smaller step) or -1 (unrecoverable: the torque law threw or returned a non-finite torque).
template <class Model, int N>
int cvode_rhs(realtype t, N_Vector y, N_Vector ydot, void* user_data) noexcept {
  auto* ud = static_cast<CvodeUserData<Model, N>*>(user_data);
  const JointState<double, N> x = state_of<N>(y);
  JointVector<double, N> tau;
  if (!guarded_torque_call(ud, [&] { tau = ud->torque->at(t, x); })) return -1;
  if (!all_finite(tau)) {
    ud->callback_error = "the torque law returned a non-finite torque at t = " + seconds_text(t);
    return -1;
  }
  const JointState<double, N> xd = plant_derivative(*ud, x, tau);
  if (!all_finite(xd)) return 1;
  Eigen::Map<JointState<double, N>>(N_VGetArrayPointer(ydot)) = xd;
  return 0;
}

/// d tau / dx of a torque law by central differences (only when no analytic one is given).
template <int N>
Eigen::Matrix<double, N, 2 * N> torque_law_jacobian_fd(const TorqueInput<double, N>& torque,
                                                       double t, const JointState<double, N>& x) {
  Eigen::Matrix<double, N, 2 * N> J;
  const double base = std::cbrt(std::numeric_limits<double>::epsilon());
  for (int j = 0; j < 2 * N; ++j) {
    const double h = base * (std::abs(x(j)) > 1.0 ? std::abs(x(j)) : 1.0);
    JointState<double, N> xp = x;
    JointState<double, N> xm = x;
    xp(j) += h;
    xm(j) -= h;
    J.col(j) = (torque.at(t, xp) - torque.at(t, xm)) / (2.0 * h);
  }
  return J;
}

/// Dense Jacobian df/dx = A(x, tau) + B(x) d tau/dx (chain rule; the second term only for a
/// torque law), from plant_jacobians() (never differences of the right-hand side).
template <class Model, int N>
int cvode_jacobian(realtype t, N_Vector y, N_Vector /*fy*/, SUNMatrix jac, void* user_data,
                   N_Vector /*tmp1*/, N_Vector /*tmp2*/, N_Vector /*tmp3*/) noexcept {
  auto* ud = static_cast<CvodeUserData<Model, N>*>(user_data);
  const JointState<double, N> x = state_of<N>(y);
  Eigen::Matrix<double, 2 * N, 2 * N> A;
  const bool ok = guarded_torque_call(ud, [&] {
    const TorqueInput<double, N>& torque = *ud->torque;
    const JointVector<double, N> tau = torque.at(t, x);
    Eigen::Matrix<double, 2 * N, N> B;
    plant_jacobians(*ud, x, tau, A, B);
    if (torque.law) {
      const Eigen::Matrix<double, N, 2 * N> dtau =
          torque.jacobian ? torque.jacobian(t, x) : torque_law_jacobian_fd(torque, t, x);
      A += B * dtau;
    }
  });
  if (!ok) return -1;
  if (!all_finite(A)) return 1;
  for (sunindextype j = 0; j < 2 * N; ++j) {
    realtype* column = SUNDenseMatrix_Column(jac, j);
    for (sunindextype i = 0; i < 2 * N; ++i) {
      column[i] = A(static_cast<int>(i), static_cast<int>(j));
    }
  }
  return 0;
}

/// Keeps CVODE's error messages (instead of printing them on stderr); ignores its warnings.
inline void cvode_error_handler(int error_code, const char* /*module*/, const char* function,
                                char* msg, void* user_data) noexcept {
  if (error_code == CV_WARNING || user_data == nullptr) return;
  auto* ud = static_cast<CvodeMessages*>(user_data);
  try {
    ud->last_message =
        std::string(function != nullptr ? function : "CVODE") + ": " + (msg != nullptr ? msg : "");
  } catch (...) {  // out of memory while copying a message: keep the previous one
  }
}

inline void read_cvode_stats(void* mem, IntegratorStats& s) noexcept {
  long v = 0;
  if (CVodeGetNumSteps(mem, &v) == CV_SUCCESS) s.steps = v;
  if (CVodeGetNumRhsEvals(mem, &v) == CV_SUCCESS) s.rhs_evals = v;
  if (CVodeGetNumJacEvals(mem, &v) == CV_SUCCESS) s.jacobian_evals = v;
  if (CVodeGetNumLinRhsEvals(mem, &v) == CV_SUCCESS) s.fd_jacobian_rhs_evals = v;
  if (CVodeGetNumLinSolvSetups(mem, &v) == CV_SUCCESS) s.linear_setups = v;
  if (CVodeGetNumErrTestFails(mem, &v) == CV_SUCCESS) s.error_test_failures = v;
  if (CVodeGetNumNonlinSolvIters(mem, &v) == CV_SUCCESS) s.nonlinear_iterations = v;
  if (CVodeGetNumNonlinSolvConvFails(mem, &v) == CV_SUCCESS) s.nonlinear_failures = v;
  realtype r = 0.0;
  if (CVodeGetLastStep(mem, &r) == CV_SUCCESS) s.last_step = r;
  if (CVodeGetCurrentTime(mem, &r) == CV_SUCCESS) s.t_reached = r;
}

/// The CVODE run both simulate() and simulate_linear() make; `linear` null: the nonlinear leg
/// (a LegModeld, or a LegChain<double, N>).
template <class Model, int N>
Simulation<double, N> simulate_cvode(const Model& model, const LinearDynamics<double>* linear,
                                     const SimulationProblem<double, N>& problem,
                                     const CvodeOptions& options) {
  Simulation<double, N> sim;
  const std::vector<double> times =
      detail::start_simulation(sim, model, problem, options,
                               options.method == CvodeMethod::bdf ? "cvode-bdf" : "cvode-adams");
  if (sim.status == SimulationStatus::invalid_input) return sim;
  Trajectory<double, N>& out = sim.trajectory;

  detail::CvodeUserData<Model, N> ud;
  ud.model = &model;
  ud.linear = linear;
  ud.torque = &problem.torque;

  auto fail = [&sim, &ud](int flag, const std::string& what, double t) {
    sim.status = SimulationStatus::integrator_failure;
    sim.failure.code = detail::cvode_errc(flag);
    sim.failure.flag = flag;
    sim.failure.flag_name = detail::cvode_flag_name(flag);
    sim.failure.t_reached = t;
    std::string msg = !ud.callback_error.empty() ? ud.callback_error : ud.last_message;
    sim.failure.message = msg.empty() ? what : what + ": " + msg;
  };

  SUNContext raw_ctx = nullptr;
  if (SUNContext_Create(nullptr, &raw_ctx) != 0 || raw_ctx == nullptr) {
    fail(CV_MEM_FAIL, "SUNContext_Create failed", 0.0);
    return sim;
  }
  const detail::CvodeContext ctx(raw_ctx);
  const detail::CvodeVector y(N_VNew_Serial(2 * N, ctx.get()));
  const detail::CvodeMatrix jac(SUNDenseMatrix(2 * N, 2 * N, ctx.get()));
  const detail::CvodeMemory mem(
      CVodeCreate(options.method == CvodeMethod::bdf ? CV_BDF : CV_ADAMS, ctx.get()));
  if (!y || !jac || !mem) {
    fail(CV_MEM_FAIL, "allocating the CVODE vector, matrix or memory failed", 0.0);
    return sim;
  }
  const detail::CvodeSolver solver(SUNLinSol_Dense(y.get(), jac.get(), ctx.get()));
  if (!solver) {
    fail(CV_MEM_FAIL, "SUNLinSol_Dense failed", 0.0);
    return sim;
  }
  Eigen::Map<JointState<double, N>>(N_VGetArrayPointer(y.get())) = problem.initial_state;

  void* cv = mem.get();
  // Each setup call is checked; the first failing one names itself in the message.
  const struct {
    const char* name;
    int flag;
  } setup[] = {
      {"CVodeSetErrHandlerFn", CVodeSetErrHandlerFn(cv, detail::cvode_error_handler, &ud)},
      {"CVodeInit", CVodeInit(cv, detail::cvode_rhs<Model, N>, 0.0, y.get())},
      {"CVodeSStolerances", CVodeSStolerances(cv, options.rtol, options.atol)},
      {"CVodeSetUserData", CVodeSetUserData(cv, &ud)},
      {"CVodeSetLinearSolver", CVodeSetLinearSolver(cv, solver.get(), jac.get())},
      {"CVodeSetJacFn", CVodeSetJacFn(cv, detail::cvode_jacobian<Model, N>)},
      {"CVodeSetStopTime", CVodeSetStopTime(cv, problem.t_end)},
      {"CVodeSetInitStep", CVodeSetInitStep(cv, options.initial_step)},
      {"CVodeSetMaxStep", CVodeSetMaxStep(cv, options.max_step)},
  };
  for (const auto& s : setup) {
    if (s.flag != CV_SUCCESS) {
      fail(s.flag, std::string(s.name) + " failed", 0.0);
      return sim;
    }
  }

  JointState<double, N> x = problem.initial_state;
  double t = 0.0;
  for (const double t_out : times) {
    if (t_out > t) {
      long steps = 0;
      CVodeGetNumSteps(cv, &steps);
      const long left = options.max_steps - steps;
      if (left <= 0) {
        fail(CV_TOO_MUCH_WORK,
             "the budget of max_steps = " + std::to_string(options.max_steps) +
                 " internal steps is used up before t_out = " + detail::seconds_text(t_out),
             t);
        break;
      }
      CVodeSetMaxNumSteps(cv, left);
      double t_ret = t;
      const int flag = CVode(cv, t_out, y.get(), &t_ret, CV_NORMAL);
      if (flag < 0) {
        double t_cur = t;
        CVodeGetCurrentTime(cv, &t_cur);
        fail(flag, "CVode stopped before t_out = " + detail::seconds_text(t_out), t_cur);
        break;
      }
      x = detail::state_of<N>(y.get());
      t = t_out;  // CV_NORMAL interpolates to t_out exactly (CVODE returns t_ret == t_out)
    }
    detail::record(out, model, t, x, problem.torque.at(t, x));
  }
  detail::read_cvode_stats(cv, sim.stats);
  if (sim.ok()) sim.stats.t_reached = t;
  return sim;
}

}  // namespace detail

/// Simulates the full nonlinear model with CVODE (BDF or Adams, dense Newton matrix from the
/// analytic Jacobian). Never throws on a CVODE failure: the result has status
/// integrator_failure with CVODE's flag name (CV_TOO_MUCH_WORK, CV_TOO_MUCH_ACC, CV_ERR_FAILURE,
/// CV_CONV_FAILURE, CV_RHSFUNC_FAIL, ...), the time reached and CVODE's message; the trajectory
/// then holds only the outputs before the failure. Use require_complete() for the throwing form.
inline Simulation<double> simulate(const LegModeld& model, const SimulationProblem<double>& problem,
                                   const CvodeOptions& options) {
  return detail::simulate_cvode(model, nullptr, problem, options);
}

/// A leg of N joints (LegChain: the 3-link hip-knee-ankle leg) with CVODE; the Newton matrix
/// from the chain's automatic-differentiation Jacobian (linear/chain_jacobians.hpp); failures
/// as for the 2-link leg.
template <int N>
Simulation<double, N> simulate(const LegChain<double, N>& chain,
                               const SimulationProblem<double, N>& problem,
                               const CvodeOptions& options) {
  return detail::simulate_cvode(chain, nullptr, problem, options);
}

/// The linear model `linear` (LinearDynamics: xdot = xdot0 + A (x - x0) + B (tau - u0)) with
/// CVODE; its Newton matrix is A itself. Absolute states and torques, validation against
/// `model` and the energy column (the leg's T + V at the linear state) as in the RK4
/// simulate_linear() of simulate.hpp; failures as for simulate().
inline Simulation<double> simulate_linear(const LegModeld& model,
                                          const LinearDynamics<double>& linear,
                                          const SimulationProblem<double>& problem,
                                          const CvodeOptions& options) {
  if (Error e = validate(linear)) {
    return detail::rejected<double>(
        e, options.method == CvodeMethod::bdf ? "cvode-bdf" : "cvode-adams");
  }
  return detail::simulate_cvode(model, &linear, problem, options);
}

/// The real leg of a sampled closed loop (sim/plant.hpp, control/closed_loop.hpp) integrated
/// by CVODE over each controller period with the torque held. CVODE restarts at every sample:
/// the held torque jumps there, and a multistep method must not step across a discontinuity
/// of the right-hand side (CVODE 6.4 user guide, sec. 2.4 "Advice on controlling
/// discontinuities"). A leg of N joints: the 2-link LegModeld (CvodePlant) or the 3-link
/// LegChain (CvodePlantOf<3>). Desktop only: it allocates and is not noexcept.
template <int N>
struct CvodePlantOf {
  using Leg = LegOf<double, N>;
  explicit CvodePlantOf(const Leg& real_leg, const CvodeOptions& cvode_options = {})
      : model(real_leg), options(cvode_options) {}

  Leg model;             ///< the *real* leg
  CvodeOptions options;  ///< tolerances and method of every restart

  /// The state at t + dt [rad, rad/s] from x at t with tau [N m] held. When CVODE fails or
  /// rejects the step the result is not finite (run_closed_loop stops there) and
  /// `failure` holds the run that failed: its status, input_error or failure (flag name,
  /// message), with failure.t_reached relative to the start of the period.
  [[nodiscard]] JointState<double, N> advance(const JointState<double, N>& x,
                                              const JointVector<double, N>& tau, double /*t*/,
                                              double dt) const {
    SimulationProblem<double, N> p;
    p.initial_state = x;
    p.torque.constant = tau;
    p.t_end = dt;
    p.dt_out = dt;
    Simulation<double, N> s = simulate(model, p, options);
    if (!s.ok() || s.trajectory.state.empty()) {
      failure = std::move(s);
      return JointState<double, N>::Constant(std::numeric_limits<double>::quiet_NaN());
    }
    return s.trajectory.state.back();
  }

  mutable Simulation<double, N> failure{};  ///< the last failed period (status complete: none)
};

/// The CVODE plant of the 2-link leg.
using CvodePlant = CvodePlantOf<2>;

}  // namespace exoleg
