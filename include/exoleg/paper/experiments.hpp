// exoleg: the paper's experiments (Velandia et al., Robotics 2017, sections 3.2-3.3, Figures
// 5-22), as functions that run the simulations and return plain data: the release test, the
// constant-torque sweeps of eq. 29/30, the linear models' release and sweeps, and how far
// from the rest the linear models hold. No files, no text: `exoleg reproduce` writes the CSV
// data and report.md from what these return (docs/model.md, "Experiments", and its errata).
//
// Every function takes the integrator as a callable
//   Simulation<double> sim(const LegModeld& leg, const SimulationProblem<double>& problem,
//                          const LinearDynamics<double>* linear)
// that runs the leg (`linear` null) or the linear model `*linear` (simulate_linear): e.g.
// `[&](auto& m, auto& p, auto* l) { return l ? simulate_linear(m, *l, p, o) : simulate(m, p, o); }`
// with Rk4Options (sim/simulate.hpp) or CvodeOptions (sim/cvode.hpp). A run that does not
// complete throws (require_complete: InvalidInput or IntegrationError).
//
// Desktop only (double, allocates, may throw).
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <utility>
#include <vector>

#include "exoleg/core/constants.hpp"
#include "exoleg/core/types.hpp"
#include "exoleg/linear/analysis.hpp"
#include "exoleg/linear/equilibria.hpp"
#include "exoleg/linear/linearize.hpp"
#include "exoleg/model/leg_model.hpp"
#include "exoleg/sim/simulate.hpp"

namespace exoleg::paper {

/// One of the paper's three subjects (section 3.2: tests 1-3).
struct PaperTest {
  int number;     ///< 1, 2, 3
  double height;  ///< [m]
  double mass;    ///< [kg]
};
inline constexpr std::array<PaperTest, 3> kTests = {
    {{1, 1.90, 90.0}, {2, 1.70, 65.0}, {3, 1.50, 50.0}}};

/// The torque vectors of the paper [N m]: eq. 29 (knee) and eq. 30 (ankle).
inline constexpr std::array<double, 10> kKneeTorques = {0, 2, 4, 6, 8, 10, 12, 14, 16, 18};
inline constexpr std::array<double, 10> kAnkleTorques = {0,   0.1, 0.3, 0.6, 0.8,
                                                         1.0, 1.2, 1.6, 1.8, 2.0};

/// The leg of a paper test: exoleg's model with the paper's parameters (Table 1, eq. 4-5).
inline LegModeld paper_model(const PaperTest& t) {
  return make_leg_model<double>(Subject<double>{t.height, t.mass});
}

/// Times of the experiments.
struct Timing {
  double t_end = 10.0;              ///< the paper's figures span 10 s
  double dt_out = 0.01;             ///< output step of the figure runs [s]
  double settle_time = 60.0;        ///< a longer run to find where each motion ends up [s]
  double release_settle_dt = 0.01;  ///< output step of the release's settling runs [s]
  double sweep_settle_dt = 0.1;     ///< output step of the sweeps' settling runs [s]
};

namespace detail {
/// The paper's start (section 3.2): the shank horizontal, the foot in line, at rest.
template <class Sim>
Trajectory<double> run(Sim&& sim, const LegModeld& m, const State<double>& x0,
                       const Vector2<double>& tau, double t_end, double dt_out,
                       const LinearDynamics<double>* linear = nullptr) {
  SimulationProblem<double> p;
  p.initial_state = x0;
  p.torque.constant = tau;
  p.t_end = t_end;
  p.dt_out = dt_out;
  return require_complete(sim(m, p, linear)).trajectory;
}
}  // namespace detail

// ---------------------------------------------------------------------------------------------
// Figures 5-7: release from the horizontal at rest, no torque.

struct ReleaseRun {
  PaperTest test{};
  Trajectory<double> figure;         ///< the figure run: 0..t_end every dt_out
  Vector2<double> peak_speed{0, 0};  ///< max |omega1|, |omega2| over the figure run [rad/s]
  State<double> settled;             ///< the state at the end of the settling run
  /// Last time of the settling run at which |theta - hanging rest| >= 1 deg in either joint
  /// [s] (-1: never); `settled_within` says whether that is before its end.
  double last_outside_1deg = -1.0;
  bool settled_within = false;
};

/// The release of each test (Figures 5-7 for test 1). `figure_sim` runs the figure runs,
/// `settle_sim` the settling runs (looser tolerances suffice: only their end matters).
template <class Sim, class SettleSim>
std::vector<ReleaseRun> release_test(Sim&& figure_sim, SettleSim&& settle_sim,
                                     const Timing& timing = {}) {
  std::vector<ReleaseRun> runs;
  const Vector2<double> rest = angles(hanging_rest<double>());
  for (const PaperTest& t : kTests) {
    const LegModeld m = paper_model(t);
    ReleaseRun r;
    r.test = t;
    r.figure = detail::run(figure_sim, m, State<double>::Zero(), Vector2<double>::Zero(),
                           timing.t_end, timing.dt_out);
    for (const State<double>& x : r.figure.state) {
      r.peak_speed = r.peak_speed.cwiseMax(velocities(x).cwiseAbs());
    }
    const Trajectory<double> settle =
        detail::run(settle_sim, m, State<double>::Zero(), Vector2<double>::Zero(),
                    timing.settle_time, timing.release_settle_dt);
    for (std::size_t i = 0; i < settle.size(); ++i) {
      const Vector2<double> e = (angles(settle.state[i]) - rest).cwiseAbs() * kDegPerRad;
      if (e.maxCoeff() >= 1.0) r.last_outside_1deg = settle.time[i];
    }
    r.settled = settle.state.back();
    r.settled_within = r.last_outside_1deg < settle.time.back();
    runs.push_back(std::move(r));
  }
  return runs;
}

// ---------------------------------------------------------------------------------------------
// Figures 8-13: constant-torque sweeps from the horizontal.

/// One constant-torque run and where it ends up.
struct SweepRun {
  Vector2<double> tau{0, 0};  ///< [N m]
  Trajectory<double> figure;  ///< 0..t_end every dt_out
  Vector2<double> swing_last_s{0,
                               0};  ///< half peak-to-peak of the angles over the last second [rad]
  State<double> settled;            ///< the state at the end of the settling run
  /// The stable static equilibrium G(q) = tau (linear/equilibria.hpp), if there is one.
  bool has_equilibrium = false;
  Error no_equilibrium{};             ///< why there is none
  Vector2<double> equilibrium{0, 0};  ///< [rad]
  double max_real_eig = 0.0;          ///< spectral abscissa of the exact linearization there [1/s]
  long shank_turns = 0;               ///< whole turns between the settled angle and q*
  long foot_turns = 0;
  /// Within 0.5 deg of q* (up to whole turns) and slower than 0.01 rad/s at the end.
  bool settled_at_equilibrium = false;
};

struct Sweep {
  PaperTest test{};
  int joint = 0;               ///< 0: knee torques (eq. 29), 1: ankle torques (eq. 30)
  double g1 = 0.0;             ///< the largest static knee torque |tau1 - tau2| [N m]
  double g2 = 0.0;             ///< the largest static ankle torque |tau2| [N m]
  std::vector<SweepRun> runs;  ///< in the order of the torque vector
};

/// Where one run ends up against the leg's static equilibrium for its torque. (A template, so
/// that a file that only reads the results does not compile the eigensolver.)
template <class Leg>
void classify(const Leg& m, SweepRun& r) {
  const Result<Vector2<double>> eq = try_stable_equilibrium(m, r.tau);
  r.has_equilibrium = eq.ok();
  if (!eq.ok()) {
    r.no_equilibrium = eq.error();
    return;
  }
  r.equilibrium = eq.value();
  const State<double> x_eq = make_state<double>(eq.value(), Vector2<double>::Zero());
  r.max_real_eig = spectral_abscissa(state_jacobians(m, x_eq, r.tau).A);
  // The settled angles may differ from q* by whole turns (a link that went over the top).
  const Vector2<double> diff = angles(r.settled) - r.equilibrium;
  r.shank_turns = std::lround(diff(0) / kTwoPi);
  r.foot_turns = std::lround(diff(1) / kTwoPi);
  const Vector2<double> rest_err =
      (diff - kTwoPi * Vector2<double>(static_cast<double>(r.shank_turns),
                                       static_cast<double>(r.foot_turns))) *
      kDegPerRad;
  r.settled_at_equilibrium =
      rest_err.cwiseAbs().maxCoeff() < 0.5 && velocities(r.settled).cwiseAbs().maxCoeff() < 1e-2;
}

/// For each test, the knee sweep (eq. 29) then the ankle sweep (eq. 30): Figures 8-13.
template <class Sim, class SettleSim>
std::vector<Sweep> torque_sweeps(Sim&& figure_sim, SettleSim&& settle_sim,
                                 const Timing& timing = {}) {
  std::vector<Sweep> sweeps;
  for (const PaperTest& t : kTests) {
    const LegModeld m = paper_model(t);
    for (int joint = 0; joint < 2; ++joint) {
      Sweep s;
      s.test = t;
      s.joint = joint;
      s.g1 = coefficients(m).g1;
      s.g2 = coefficients(m).g2;
      for (const double value : joint == 0 ? kKneeTorques : kAnkleTorques) {
        SweepRun r;
        r.tau(joint) = value;
        r.figure =
            detail::run(figure_sim, m, State<double>::Zero(), r.tau, timing.t_end, timing.dt_out);
        Vector2<double> lo = Vector2<double>::Constant(1e300);
        Vector2<double> hi = Vector2<double>::Constant(-1e300);
        for (std::size_t i = 0; i < r.figure.size(); ++i) {
          if (r.figure.time[i] < timing.t_end - 1.0 - 1e-9) continue;
          lo = lo.cwiseMin(angles(r.figure.state[i]));
          hi = hi.cwiseMax(angles(r.figure.state[i]));
        }
        r.swing_last_s = 0.5 * (hi - lo);
        r.settled = detail::run(settle_sim, m, State<double>::Zero(), r.tau, timing.settle_time,
                                timing.sweep_settle_dt)
                        .state.back();
        classify(m, r);
        s.runs.push_back(std::move(r));
      }
      sweeps.push_back(std::move(s));
    }
  }
  return sweeps;
}

// ---------------------------------------------------------------------------------------------
// Figures 14-22: the linear models against the leg.

/// The three models the linear-model figures compare.
enum class LinearPlant : int { exact = 0, paper = 1, nonlinear = 2 };
inline constexpr std::array<LinearPlant, 3> kLinearPlants = {LinearPlant::exact, LinearPlant::paper,
                                                             LinearPlant::nonlinear};
inline const char* name(LinearPlant p) {
  return p == LinearPlant::exact ? "exact" : p == LinearPlant::paper ? "paper" : "nonlinear";
}

/// The leg and its two linear models at the hanging rest (linear/linearize.hpp): the exact
/// linearization and the paper-style one of eq. 24/31 (docs/model.md, erratum 5).
struct LinearModels {
  LegModeld leg;
  LinearDynamics<double> exact;
  LinearDynamics<double> paper;
  explicit LinearModels(const LegModeld& m)
      : leg(m), exact(linearize_at_rest(m)), paper(paper_style_state_space(m)) {}
  [[nodiscard]] const LinearDynamics<double>* linear(LinearPlant p) const {
    return p == LinearPlant::exact ? &exact : p == LinearPlant::paper ? &paper : nullptr;
  }
};

/// Trajectories of the three models, indexed by LinearPlant.
using ThreeRuns = std::array<Trajectory<double>, 3>;

/// One model from the deviation (a1, 0, a2, 0) [rad] from the hanging rest, constant tau.
template <class Sim>
Trajectory<double> run_from_rest(Sim&& sim, const LinearModels& lm, LinearPlant plant, double a1,
                                 double a2, const Vector2<double>& tau, const Timing& timing) {
  State<double> x0 = hanging_rest<double>();
  x0(0) += a1;
  x0(2) += a2;
  return detail::run(sim, lm.leg, x0, tau, timing.t_end, timing.dt_out, lm.linear(plant));
}

/// The largest deviation of the angles of `a` from those of `b` over the run [rad].
inline double max_angle_gap(const Trajectory<double>& a, const Trajectory<double>& b) {
  double gap = 0.0;
  for (std::size_t i = 0; i < a.size() && i < b.size(); ++i) {
    gap = std::max(gap, (angles(a.state[i]) - angles(b.state[i])).cwiseAbs().maxCoeff());
  }
  return gap;
}

/// The start of the linear-model figures: theta1(0) = theta2(0) = 90 deg from the rest.
inline constexpr double kLinearStart = kHalfPi;  // [rad]

struct LinearRelease {
  PaperTest test{};
  ThreeRuns runs;  ///< from the deviation (90, 0, 90, 0) deg, no torque
};

/// Figures 14-16 (test 1) and the same release for tests 2 and 3.
template <class Sim>
std::vector<LinearRelease> linear_release(Sim&& sim, const Timing& timing = {}) {
  std::vector<LinearRelease> out;
  for (const PaperTest& t : kTests) {
    const LinearModels lm(paper_model(t));
    LinearRelease r;
    r.test = t;
    for (const LinearPlant p : kLinearPlants) {
      r.runs[static_cast<std::size_t>(p)] =
          run_from_rest(sim, lm, p, kLinearStart, kLinearStart, Vector2<double>::Zero(), timing);
    }
    out.push_back(std::move(r));
  }
  return out;
}

/// How far from the rest the linear models hold: release from (a, 0, a, 0), no torque.
struct ValidityScan {
  std::vector<double> amplitudes;  ///< a [rad]
  /// gap[i][test][k]: the largest angle error of model k (0 exact, 1 paper-style) against the
  /// nonlinear run at amplitudes[i], for tests 1-3 [rad]
  std::vector<std::array<std::array<double, 2>, 3>> gap;
  /// The largest amplitude up to which every amplitude of the scan has gap <= tolerance * a
  /// [rad] (0: none), per test and model.
  std::array<std::array<double, 2>, 3> valid_up_to{};
  double tolerance = 0.05;
};

template <class Sim>
ValidityScan validity_scan(Sim&& sim, const std::vector<double>& amplitudes,
                           double tolerance = 0.05, const Timing& timing = {}) {
  ValidityScan v;
  v.amplitudes = amplitudes;
  v.tolerance = tolerance;
  std::array<std::array<bool, 2>, 3> still_valid = {{{true, true}, {true, true}, {true, true}}};
  for (const double a : amplitudes) {
    std::array<std::array<double, 2>, 3> row{};
    for (std::size_t ti = 0; ti < kTests.size(); ++ti) {
      const LinearModels lm(paper_model(kTests[ti]));
      const Vector2<double> zero = Vector2<double>::Zero();
      const Trajectory<double> nl =
          run_from_rest(sim, lm, LinearPlant::nonlinear, a, a, zero, timing);
      for (std::size_t k = 0; k < 2; ++k) {
        const LinearPlant p = k == 0 ? LinearPlant::exact : LinearPlant::paper;
        row[ti][k] = max_angle_gap(run_from_rest(sim, lm, p, a, a, zero, timing), nl);
        if (still_valid[ti][k] && row[ti][k] <= tolerance * a) {
          v.valid_up_to[ti][k] = a;
        } else {
          still_valid[ti][k] = false;
        }
      }
    }
    v.gap.push_back(row);
  }
  return v;
}

/// One torque of a linear-model sweep.
struct LinearSweepRun {
  double torque = 0.0;                  ///< of the swept joint [N m]
  ThreeRuns runs;                       ///< from the deviation (90, 0, 90, 0) deg
  Vector2<double> linear_steady{0, 0};  ///< K^-1 tau, K = dG/dq at the rest [rad]
  bool has_equilibrium = false;         ///< the leg's static equilibrium G(q) = tau
  Vector2<double> equilibrium{0, 0};    ///< [rad], absolute
};

struct LinearSweep {
  PaperTest test{};
  int joint = 0;  ///< 0: knee torques (eq. 29), 1: ankle torques (eq. 30)
  std::vector<LinearSweepRun> runs;
};

/// Figures 17-22: for each test the knee then the ankle sweep applied to the three models.
template <class Sim>
std::vector<LinearSweep> linear_sweeps(Sim&& sim, const Timing& timing = {}) {
  std::vector<LinearSweep> out;
  for (const PaperTest& t : kTests) {
    const LinearModels lm(paper_model(t));
    const Matrix2<double> K = gravity_jacobian(lm.leg, angles(hanging_rest<double>()));
    for (int joint = 0; joint < 2; ++joint) {
      LinearSweep s;
      s.test = t;
      s.joint = joint;
      for (const double value : joint == 0 ? kKneeTorques : kAnkleTorques) {
        LinearSweepRun r;
        r.torque = value;
        Vector2<double> tau = Vector2<double>::Zero();
        tau(joint) = value;
        for (const LinearPlant p : kLinearPlants) {
          r.runs[static_cast<std::size_t>(p)] =
              run_from_rest(sim, lm, p, kLinearStart, kLinearStart, tau, timing);
        }
        r.linear_steady = K.fullPivLu().solve(tau);
        const Result<Vector2<double>> eq = try_stable_equilibrium(lm.leg, tau);
        r.has_equilibrium = eq.ok();
        if (eq.ok()) r.equilibrium = eq.value();
        s.runs.push_back(std::move(r));
      }
      out.push_back(std::move(s));
    }
  }
  return out;
}

}  // namespace exoleg::paper
