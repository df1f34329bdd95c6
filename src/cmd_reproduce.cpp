// exoleg reproduce: the paper's experiments (sections 3.2-3.3: the nonlinear model's figures
// 5-13, the linear models' figures 14-22) as CSV data, PNG figures (scripts/plot_figures.py
// through /usr/bin/python3) and report.md.
//
// Seam for more experiments: an experiment writes
// `<name>.csv` files into the output directory and returns its report sections; the plot
// script draws every figure whose CSV files exist. Add a function to `experiments()` below and
// an entry to FIGURES in scripts/plot_figures.py.
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <memory>
#include <ostream>
#include <sstream>
#include <vector>

#include "exoleg/linear/equilibria.hpp"
#include "exoleg/linear/linearize.hpp"
#include "sim_output.hpp"

extern char** environ;

namespace exoleg::cli {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = 180.0 / kPi;

/// One of the paper's three subjects (section 3.2: tests 1-3).
struct PaperTest {
  int number;
  double height;  // [m]
  double mass;    // [kg]
};
constexpr PaperTest kTests[] = {{1, 1.90, 90.0}, {2, 1.70, 65.0}, {3, 1.50, 50.0}};

/// The torque vectors of the paper (eq. 29 for the knee, eq. 30 for the ankle) [N m].
const std::vector<double> kKneeTorques = {0, 2, 4, 6, 8, 10, 12, 14, 16, 18};
const std::vector<double> kAnkleTorques = {0, 0.1, 0.3, 0.6, 0.8, 1, 1.2, 1.6, 1.8, 2};

struct ReproduceConfig {
  std::string out_dir;
  IntegratorChoice integrator;
  double t_end = 10.0;        ///< the paper's figures span 10 s
  double dt_out = 0.01;       ///< output step of the figure data [s]
  double settle_time = 60.0;  ///< a longer run to find where each motion ends up [s]
  /// The settling runs only need their end state: looser tolerances, same integrator.
  IntegratorChoice settle_integrator;
};

struct Context {
  const ReproduceConfig& cfg;
  std::vector<std::string> written;  // files, relative to out_dir
  void write(const std::string& name, const std::string& content) {
    write_file_atomically(cfg.out_dir + "/" + name, content);
    written.push_back(name);
  }
};

/// An experiment writes its CSV files and returns its sections of report.md.
using Experiment = std::function<std::string(Context&)>;

std::string fmt(double v, int decimals) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

LegModeld paper_model(const PaperTest& t) {
  return make_leg_model<double>(Subject<double>{t.height, t.mass});
}

Simulation<double> run(const LegModeld& m, const Vector2<double>& tau, double t_end, double dt_out,
                       const IntegratorChoice& c) {
  SimulationProblem<double> p;  // the paper's release from the horizontal, at rest
  p.torque.constant = tau;
  p.t_end = t_end;
  p.dt_out = dt_out;
  return run_simulation(m, p, c);
}

/// What one constant-torque run shows, in degrees.
struct RunSummary {
  Vector2<double> tau;
  Vector2<double> at_end;         // angles at t_end (figure run)
  Vector2<double> swing_last_s;   // half peak-to-peak over the figure run's last second
  Vector2<double> settled;        // angles at the end of the long run
  Vector2<double> settled_speed;  // speeds at the end of the long run [rad/s]
  bool has_equilibrium = false;
  Error no_equilibrium{};
  Vector2<double> equilibrium{0, 0};  // stable static equilibrium G(q) = tau
  double max_real_eig = 0.0;          // of the exact linearization at the equilibrium [1/s]
  long foot_turns = 0;                // whole turns between the settled foot and equilibrium
  long shank_turns = 0;
  bool settled_at_equilibrium = false;
};

RunSummary summarize(const LegModeld& m, const Vector2<double>& tau, const Trajectory<double>& fig,
                     const Trajectory<double>& settle, double t_end) {
  RunSummary s;
  s.tau = tau;
  const State<double>& xe = fig.state.back();
  s.at_end = Vector2<double>(xe(0), xe(2)) * kDeg;
  Vector2<double> lo(1e300, 1e300);
  Vector2<double> hi(-1e300, -1e300);
  for (std::size_t i = 0; i < fig.size(); ++i) {
    if (fig.time[i] < t_end - 1.0 - 1e-9) continue;
    const Vector2<double> q(fig.state[i](0), fig.state[i](2));
    lo = lo.cwiseMin(q);
    hi = hi.cwiseMax(q);
  }
  s.swing_last_s = (hi - lo) * (0.5 * kDeg);
  const State<double>& xs = settle.state.back();
  s.settled = Vector2<double>(xs(0), xs(2)) * kDeg;
  s.settled_speed = Vector2<double>(xs(1), xs(3));
  const Result<Vector2<double>> eq = try_stable_equilibrium(m, tau);
  s.has_equilibrium = eq.ok();
  if (!eq.ok()) {
    s.no_equilibrium = eq.error();
    return s;
  }
  s.equilibrium = eq.value() * kDeg;
  const State<double> x_eq = make_state<double>(eq.value(), Vector2<double>::Zero());
  const Eigen::EigenSolver<Matrix4<double>> es(state_jacobians(m, x_eq, tau).A, false);
  s.max_real_eig = es.eigenvalues().real().maxCoeff();
  // The settled angles may differ from q* by whole turns (a link that went over the top).
  const Vector2<double> diff = s.settled - s.equilibrium;
  s.shank_turns = std::lround(diff(0) / 360.0);
  const double shank_rest = diff(0) - 360.0 * static_cast<double>(s.shank_turns);
  s.foot_turns = std::lround(diff(1) / 360.0);
  const double foot_rest = diff(1) - 360.0 * static_cast<double>(s.foot_turns);
  s.settled_at_equilibrium = std::abs(shank_rest) < 0.5 && std::abs(foot_rest) < 0.5 &&
                             std::abs(s.settled_speed(0)) < 1e-2 &&
                             std::abs(s.settled_speed(1)) < 1e-2;
  return s;
}

std::string turns_text(long turns, const char* link) {
  if (turns == 0) return "";
  return std::string(", ") + link + " turned over " + std::to_string(std::labs(turns)) +
         (std::labs(turns) == 1 ? " time" : " times");
}

/// The markdown table of a sweep; `link` is 0 (knee sweep, theta1) or 1 (ankle sweep, theta2).
std::string sweep_table(const std::vector<RunSummary>& runs, int link, double t_end,
                        double settle_time) {
  const char* name = link == 0 ? "theta1" : "theta2";
  std::ostringstream o;
  o << "| tau1 [N m] | tau2 [N m] | " << name << " at " << fmt(t_end, 0)
    << " s [deg] | swing in the last second [deg] | " << name << " after " << fmt(settle_time, 0)
    << " s [deg] | static equilibrium theta1, theta2 [deg] | max Re(eig) at it [1/s] | outcome |\n";
  o << "|---:|---:|---:|---:|---:|---:|---:|---|\n";
  for (const RunSummary& r : runs) {
    o << "| " << fmt(r.tau(0), 1) << " | " << fmt(r.tau(1), 1) << " | " << fmt(r.at_end(link), 1)
      << " | " << fmt(r.swing_last_s(link), 1) << " | " << fmt(r.settled(link), 1) << " | ";
    if (r.has_equilibrium) {
      o << fmt(r.equilibrium(0), 1) << ", " << fmt(r.equilibrium(1), 1) << " | "
        << fmt(r.max_real_eig, 3) << " | ";
      if (r.settled_at_equilibrium) {
        o << "settles at the equilibrium" << turns_text(r.shank_turns, "the shank")
          << turns_text(r.foot_turns, "the foot");
      } else {
        o << "not settled after " << fmt(settle_time, 0) << " s";
      }
    } else {
      o << "none (" << (link == 0 ? "|tau1 - tau2| > g1" : "|tau2| > g2")
        << ") | - | keeps turning (" << fmt(r.settled_speed(link == 0 ? 0 : 1), 2)
        << " rad/s at the end)";
    }
    o << " |\n";
  }
  return o.str();
}

std::string sweep_csv(const LegModeld& m, const std::vector<double>& torques, int joint,
                      const ReproduceConfig& cfg, std::vector<RunSummary>& summaries) {
  std::ostringstream csv;
  csv << kTrajectoryHeader << "\n";
  for (const double value : torques) {
    Vector2<double> tau = Vector2<double>::Zero();
    tau(joint) = value;
    const Simulation<double> fig = run(m, tau, cfg.t_end, cfg.dt_out, cfg.integrator);
    const Simulation<double> settle = run(m, tau, cfg.settle_time, 0.1, cfg.settle_integrator);
    write_trajectory_csv(csv, fig.trajectory);
    summaries.push_back(summarize(m, tau, fig.trajectory, settle.trajectory, cfg.t_end));
  }
  return csv.str();
}

/// Figures 5-7 (test 1) and the release of tests 2 and 3: the leg released from the horizontal
/// at rest with no torque.
std::string release_experiment(Context& ctx) {
  const ReproduceConfig& cfg = ctx.cfg;
  std::ostringstream rep;
  rep << "## Figures 5-7: release from the horizontal (test 1: 1.90 m, 90 kg)\n\n"
      << "**Paper (section 3.2):** the shank falls and swings as a damped sine wave, settling at "
         "-90 deg; the foot, driven by the shank, settles in line with it at 0 deg (Figure 5); "
         "speeds in Figure 6; the phase plane (Figure 7) shows equilibria at \"(90, 0) and "
         "(0, 0)\".\n\n"
      << "**exoleg:** data `testN_release.csv`, figures `figure_05.png` (positions), "
         "`figure_06.png` (speeds), `figure_07.png` (phase plane), test 1.\n\n"
      << "| test | theta1, theta2 at " << fmt(cfg.t_end, 0)
      << " s [deg] | peak |omega1|, |omega2| [rad/s] | after " << fmt(cfg.settle_time, 0)
      << " s [deg] | time after which |theta1 + 90|, |theta2| stay below 1 deg [s] |\n"
      << "|---|---:|---:|---:|---:|\n";
  for (const PaperTest& t : kTests) {
    const LegModeld m = paper_model(t);
    const Simulation<double> fig =
        run(m, Vector2<double>::Zero(), cfg.t_end, cfg.dt_out, cfg.integrator);
    const Simulation<double> settle =
        run(m, Vector2<double>::Zero(), cfg.settle_time, 0.01, cfg.settle_integrator);
    std::ostringstream csv;
    csv << kTrajectoryHeader << "\n";
    write_trajectory_csv(csv, fig.trajectory);
    ctx.write("test" + std::to_string(t.number) + "_release.csv", csv.str());

    double peak1 = 0.0;
    double peak2 = 0.0;
    for (const State<double>& x : fig.trajectory.state) {
      peak1 = std::max(peak1, std::abs(x(1)));
      peak2 = std::max(peak2, std::abs(x(3)));
    }
    // Last time the motion was outside the 1-degree band around the hanging rest.
    double settled_after = -1.0;
    const Trajectory<double>& tr = settle.trajectory;
    for (std::size_t i = 0; i < tr.size(); ++i) {
      const double e1 = std::abs(tr.state[i](0) * kDeg + 90.0);
      const double e2 = std::abs(tr.state[i](2) * kDeg);
      if (e1 >= 1.0 || e2 >= 1.0) settled_after = tr.time[i];
    }
    const State<double>& xe = fig.trajectory.state.back();
    const State<double>& xs = tr.state.back();
    rep << "| " << t.number << " | " << fmt(xe(0) * kDeg, 1) << ", " << fmt(xe(2) * kDeg, 1)
        << " | " << fmt(peak1, 2) << ", " << fmt(peak2, 2) << " | " << fmt(xs(0) * kDeg, 2) << ", "
        << fmt(xs(2) * kDeg, 2) << " | "
        << (settled_after < tr.time.back() ? fmt(settled_after, 1)
                                           : "not within " + fmt(cfg.settle_time, 0) + " s")
        << " |\n";
  }
  rep << "\nWithout torque the only stable equilibrium is the hanging rest (theta1, theta2) = "
         "(-90, 0) deg (docs/model.md, erratum 6; the upright (90, 0) deg is unstable), and every run above "
         "ends there, as the paper describes. With b = 0.3 N m s/rad the decay is slow: the "
         "paper's 10-s window shows a motion that is still swinging (the columns at 10 s and the "
         "settling time). In the phase plane (Figure 7) the shank spirals into (-90 deg, 0) and "
         "the foot into (0 deg, 0); the paper's \"(90, 0)\" is presumably the shank's rest "
         "without its sign.\n\n";
  return rep.str();
}

/// Figures 8-13: the knee and ankle torque sweeps of tests 1-3.
std::string sweep_experiment(Context& ctx) {
  const ReproduceConfig& cfg = ctx.cfg;
  std::ostringstream rep;
  rep << "## Figures 8-13: constant-torque sweeps\n\n"
      << "Each run starts, like the release, from the horizontal at rest; the torque is constant "
         "for the whole run (knee: paper eq. 29, tau1 = 0, 2, ..., 18 N m with tau2 = 0; ankle: "
         "eq. 30, tau2 = 0, 0.1, 0.3, 0.6, 0.8, 1, 1.2, 1.6, 1.8, 2 N m with tau1 = 0). The "
         "static equilibrium solves G(q) = tau: cos(theta1) = (tau1 - tau2)/g1, "
         "cos(theta1 + theta2) = tau2/g2, with both links below the horizontal (the minimum of "
         "V - tau.q, include/exoleg/linear/equilibria.hpp); it exists only for |tau1 - tau2| <= g1 and "
         "|tau2| <= g2. \"max Re(eig)\" is the largest real part of the eigenvalues of the exact "
         "linearization (state_jacobians) at that equilibrium: negative means asymptotically "
         "stable. Turns over the top are counted in whole turns of 360 deg.\n\n"
      << "**Paper:** the knee torque moves the steady state and makes the oscillation slower and "
         "smaller (Figure 8); for the ankle, \"after 1.2 N m the system becomes completely "
         "unstable\" (Figure 9); tests 2 and 3 (Figures 10-13) show \"many more "
         "nonlinearities\".\n\n";
  int figure = 8;
  struct {
    int runs = 0;
    int with_equilibrium = 0;
    int settled = 0;
    int turned = 0;
  } totals;
  for (const PaperTest& t : kTests) {
    const LegModeld m = paper_model(t);
    const Vector2<double> bounds(coefficients(m).g1, coefficients(m).g2);
    const std::string tn = "test" + std::to_string(t.number);
    std::vector<RunSummary> knee;
    std::vector<RunSummary> ankle;
    ctx.write(tn + "_knee_sweep.csv", sweep_csv(m, kKneeTorques, 0, cfg, knee));
    ctx.write(tn + "_ankle_sweep.csv", sweep_csv(m, kAnkleTorques, 1, cfg, ankle));
    const std::string subject = "test " + std::to_string(t.number) + ": " + fmt(t.height, 2) +
                                " m, " + fmt(t.mass, 0) + " kg; g1 = " + fmt(bounds(0), 3) +
                                " N m, g2 = " + fmt(bounds(1), 3) + " N m";
    char fig_a[16];
    char fig_b[16];
    std::snprintf(fig_a, sizeof fig_a, "%02d", figure);
    std::snprintf(fig_b, sizeof fig_b, "%02d", figure + 1);
    rep << "### Figure " << figure << ": knee-torque sweep, theta1 (" << subject << ")\n\n"
        << "Data `" << tn << "_knee_sweep.csv`, figure `figure_" << fig_a << ".png`.\n\n"
        << sweep_table(knee, 0, cfg.t_end, cfg.settle_time) << "\n";
    rep << "### Figure " << figure + 1 << ": ankle-torque sweep, theta2 (" << subject << ")\n\n"
        << "Data `" << tn << "_ankle_sweep.csv`, figure `figure_" << fig_b << ".png`.\n\n"
        << sweep_table(ankle, 1, cfg.t_end, cfg.settle_time) << "\n";
    int stable = 0;
    int settled = 0;
    for (const RunSummary& r : ankle) {
      if (r.has_equilibrium && r.max_real_eig < 0) ++stable;
      if (r.settled_at_equilibrium) ++settled;
    }
    rep << "Ankle torques up to g2 = " << fmt(bounds(1), 2)
        << " N m have a static equilibrium: " << stable << " of " << ankle.size()
        << " torques of this sweep have one, asymptotically stable, and " << settled << " of "
        << ankle.size() << " runs end at it";
    if (static_cast<std::size_t>(stable) < ankle.size()) {
      rep << "; for the larger torques (tau2 > g2) the foot turns over and keeps turning";
    }
    rep << ".\n\n";
    totals.runs += static_cast<int>(knee.size() + ankle.size());
    for (const std::vector<RunSummary>* sweep : {&knee, &ankle}) {
      for (const RunSummary& r : *sweep) {
        if (!r.has_equilibrium) continue;
        ++totals.with_equilibrium;
        if (r.settled_at_equilibrium) ++totals.settled;
        if (r.settled_at_equilibrium && (r.foot_turns != 0 || r.shank_turns != 0)) ++totals.turned;
      }
    }
    figure += 2;
  }
  rep << "**Summary.** Of the " << totals.runs << " constant-torque runs, "
      << totals.with_equilibrium << " have a static equilibrium and " << totals.settled
      << " of those end at it after " << fmt(cfg.settle_time, 0) << " s (" << totals.turned
      << " after a link went over the top). The paper's ankle \"instability after 1.2 N m\" "
         "(test 1, docs/model.md, erratum 7) is not a property of the physics: with the correct equations a "
         "constant ankle "
         "torque below g2 = m2 lc2 g (2.84 N m for test 1) has a stable equilibrium (positive "
         "definite Hessian of V - tau.q, eigenvalues of the exact linearization in the left "
         "half-plane), and the test-1 runs with 1.2 to 2 N m end there. Only above g2 (reached by "
         "the sweep for test 3 only) is there no equilibrium and the foot turns over. Likewise "
         "knee torques above g1 (tests 2 and 3, which have the smaller g1) have no equilibrium "
         "and drive the shank round and round: these are the runs whose angles grow without "
         "bound in Figures 10 and 12. exoleg does not simulate the paper's erroneous equations "
         "(docs/model.md, errata 2-3: the Coriolis term of eq. 20 and the element-wise inverse of "
         "eq. 28); they may be what produced the paper's Figure 9.\n\n";
  return rep.str();
}

/// The three models the linear-model figures compare, in CSV-name order.
enum class Plant { exact, paper, nonlinear };
constexpr Plant kPlants[] = {Plant::exact, Plant::paper, Plant::nonlinear};

const char* plant_name(Plant p) {
  return p == Plant::exact ? "exact" : p == Plant::paper ? "paper" : "nonlinear";
}

/// The leg and its two linear models at the hanging rest (linearize.hpp).
struct LinearModels {
  LegModeld leg;
  LinearDynamics<double> exact;
  LinearDynamics<double> paper;
  explicit LinearModels(const LegModeld& m)
      : leg(m), exact(linearize_at_rest(m)), paper(paper_style_state_space(m)) {}
  const LinearDynamics<double>* linear(Plant p) const {
    return p == Plant::exact ? &exact : p == Plant::paper ? &paper : nullptr;
  }
};

/// A run of one of the three models from the deviation dx0 = (a1, 0, a2, 0) [rad] from the
/// hanging rest, with constant torque tau [N m].
Simulation<double> run_from_rest(const LinearModels& lm, Plant plant, double a1, double a2,
                                 const Vector2<double>& tau, const ReproduceConfig& cfg) {
  SimulationProblem<double> p;
  p.initial_state = hanging_rest<double>();
  p.initial_state(0) += a1;
  p.initial_state(2) += a2;
  p.torque.constant = tau;
  p.t_end = cfg.t_end;
  p.dt_out = cfg.dt_out;
  return run_simulation(lm.leg, p, cfg.integrator, lm.linear(plant));
}

/// The largest deviation of the angles of `a` from those of `b` over the run [rad].
double max_angle_gap(const Trajectory<double>& a, const Trajectory<double>& b) {
  double gap = 0.0;
  for (std::size_t i = 0; i < a.size() && i < b.size(); ++i) {
    gap = std::max(
        {gap, std::abs(a.state[i](0) - b.state[i](0)), std::abs(a.state[i](2) - b.state[i](2))});
  }
  return gap;
}

/// The paper's linear-model experiments (section 3.3, Figures 14-22).
std::string linear_experiment(Context& ctx) {
  const ReproduceConfig& cfg = ctx.cfg;
  constexpr double kStart = 90.0 / kDeg;  // theta1(0) = theta2(0) = 90 deg from the rest
  std::ostringstream rep;
  rep << "## Figures 14-22: the linear models\n\n"
      << "**Paper (section 3.3):** the linear model of eq. 31, released from \"theta1(0) = "
         "theta2(0) = 90 deg\" in its own reference (0 deg at the hanging rest), \"behaves as "
         "expected following the dynamics of a double pendulum stabilizing at 0 deg\" (Figures "
         "14-16); the torque vectors of eq. 29/30 applied to it move its steady state and the "
         "\"nonlinearity which produced the uncontrolled increase\" is gone (Figures 17-22).\n\n"
      << "**exoleg:** every run starts from the deviation (90, 0, 90, 0) deg, deg/s from the "
         "hanging rest, i.e. theta1 = 0 (the shank horizontal) and theta2 = 90 deg, at rest, "
         "and is made three times: with the **exact** linearization at the rest "
         "(`linearize_at_rest`, the full Jacobian), with the **paper-style** model of eq. 24/31 "
         "(`paper_style_state_space`: no inertial coupling, M11 frozen; the model's own "
         "M11(0) and M22, docs/model.md, erratum 5) and with the **nonlinear** model, all by the same "
         "integrator (`simulate_linear` / `simulate`). The figures show the deviation from the "
         "rest, as the paper's do: exact model left, paper-style right (Figures 14-16 draw the "
         "nonlinear motion faintly behind both). Data "
         "`testN_linear_release_{exact,paper,nonlinear}.csv` and "
         "`testN_linear_{knee,ankle}_sweep_{exact,paper,nonlinear}.csv` (absolute angles, "
         "as every CSV here; the energy column is the leg's T + V at each model's state).\n\n";

  // Figures 14-16 and the release table: the three tests.
  rep << "### Figures 14-16: release from 90 deg away from the rest (test 1)\n\n"
      << "Figures `figure_14.png` (positions), `figure_15.png` (speeds), `figure_16.png` "
         "(phase plane). Largest angle error of each linear model against the nonlinear run "
         "over "
      << fmt(cfg.t_end, 0) << " s:\n\n"
      << "| test | exact: max error [deg] | paper-style: max error [deg] | theta1, theta2 at "
      << fmt(cfg.t_end, 0) << " s, deviation [deg]: exact / paper-style / nonlinear |\n"
      << "|---|---:|---:|---|\n";
  std::vector<LinearModels> models;
  for (const PaperTest& t : kTests) models.emplace_back(paper_model(t));
  for (const PaperTest& t : kTests) {
    const LinearModels& lm = models[static_cast<std::size_t>(t.number - 1)];
    const std::string tn = "test" + std::to_string(t.number);
    Trajectory<double> tr[3];
    for (const Plant p : kPlants) {
      tr[static_cast<int>(p)] =
          run_from_rest(lm, p, kStart, kStart, Vector2<double>::Zero(), cfg).trajectory;
      std::ostringstream csv;
      csv << kTrajectoryHeader << "\n";
      write_trajectory_csv(csv, tr[static_cast<int>(p)]);
      ctx.write(tn + "_linear_release_" + plant_name(p) + ".csv", csv.str());
    }
    rep << "| " << t.number << " | " << fmt(max_angle_gap(tr[0], tr[2]) * kDeg, 1) << " | "
        << fmt(max_angle_gap(tr[1], tr[2]) * kDeg, 1) << " | ";
    for (int k = 0; k < 3; ++k) {
      const State<double>& x = tr[k].state.back();
      rep << (k ? " / " : "") << fmt(x(0) * kDeg + 90.0, 1) << ", " << fmt(x(2) * kDeg, 1);
    }
    rep << " |\n";
  }
  rep << "\nAll three motions decay towards the rest (0, 0), as the paper says (with b = 0.3 "
         "N m s/rad they still swing at "
      << fmt(cfg.t_end, 0)
      << " s), but 90 deg is far "
         "outside where either linear model describes the leg: the exact one has the leg's "
         "modes at small amplitude and drifts in phase at large amplitude; the paper-style one "
         "has other modes (no inertial coupling), so it is wrong at any amplitude (next "
         "table).\n\n";

  // How far from the rest each linear model stays valid.
  const double amplitudes[] = {1, 2, 5, 10, 15, 20, 30, 45, 60, 90};
  constexpr double kValid = 0.05;  // error at most 5 % of the amplitude
  rep << "### How far from the rest the linear models hold\n\n"
      << "Release from the deviation (a, 0, a, 0) with zero torque, " << fmt(cfg.t_end, 0)
      << " s; largest angle error of each linear model against the nonlinear run, in degrees "
         "and as a fraction of a. \"Valid\" below means an error of at most "
      << fmt(100 * kValid, 0) << " % of a.\n\n"
      << "| a [deg] | test 1 exact | test 1 paper-style | test 2 exact | test 2 paper-style | "
         "test 3 exact | test 3 paper-style |\n"
      << "|---:|---:|---:|---:|---:|---:|---:|\n";
  double valid_up_to[3][2] = {{0, 0}, {0, 0}, {0, 0}};
  bool still_valid[3][2] = {{true, true}, {true, true}, {true, true}};
  for (const double a_deg : amplitudes) {
    const double a = a_deg / kDeg;
    rep << "| " << fmt(a_deg, 0);
    for (int ti = 0; ti < 3; ++ti) {
      const LinearModels& lm = models[static_cast<std::size_t>(ti)];
      const Vector2<double> zero = Vector2<double>::Zero();
      const Trajectory<double> nl = run_from_rest(lm, Plant::nonlinear, a, a, zero, cfg).trajectory;
      for (int k = 0; k < 2; ++k) {
        const Plant p = k == 0 ? Plant::exact : Plant::paper;
        const double gap = max_angle_gap(run_from_rest(lm, p, a, a, zero, cfg).trajectory, nl);
        rep << " | " << (gap * kDeg < 0.01 ? fmt(gap * kDeg, 4) : fmt(gap * kDeg, 2)) << " ("
            << fmt(100 * gap / a, gap / a < 0.01 ? 2 : 0) << " %)";
        if (still_valid[ti][k] && gap <= kValid * a) {
          valid_up_to[ti][k] = a_deg;
        } else {
          still_valid[ti][k] = false;
        }
      }
    }
    rep << " |\n";
  }
  rep << "\n";
  for (int ti = 0; ti < 3; ++ti) {
    rep << "- test " << ti + 1
        << ": the exact linear model is valid up to a = " << fmt(valid_up_to[ti][0], 0)
        << " deg; the paper-style one "
        << (valid_up_to[ti][1] > 0 ? "up to a = " + fmt(valid_up_to[ti][1], 0) + " deg"
                                   : std::string("at none of these amplitudes"))
        << ".\n";
  }
  rep << "\nThe exact model's error grows as a^3, not a^2: the mirror image theta1 -> -pi - "
         "theta1, theta2 -> -theta2 maps motions onto motions, so the dynamics are odd about the "
         "rest (docs/linearization.md). The paper-style model's error is of the order of the "
         "amplitude itself at every amplitude: its modes are not the leg's, so its phase drifts "
         "away within the run.\n\n";

  // Figures 17-22: the torque sweeps applied to the linear models.
  rep << "### Figures 17-22: the torque sweeps of eq. 29/30 applied to the linear models\n\n"
      << "The same start as Figure 14; constant torque for the whole run. A linear model's "
         "steady state is dq = K^-1 dtau with K = dG/dq at the rest (both linear models share "
         "it: they differ only in the inertia); the leg's own is the static equilibrium "
         "G(q) = tau (include/exoleg/linear/equilibria.hpp), which exists only for |tau1 - tau2| <= g1 "
         "and |tau2| <= g2. Angles below are deviations from the rest [deg] of the swept "
         "joint.\n\n";
  int figure = 17;
  int without_equilibrium = 0;  // sweep torques at which the leg has no static equilibrium
  for (const PaperTest& t : kTests) {
    const LinearModels& lm = models[static_cast<std::size_t>(t.number - 1)];
    const Matrix2<double> K = gravity_jacobian(lm.leg, Vector2<double>(-kPi / 2, 0.0));
    const std::string tn = "test" + std::to_string(t.number);
    for (int joint = 0; joint < 2; ++joint) {
      const std::vector<double>& torques = joint == 0 ? kKneeTorques : kAnkleTorques;
      const int link = joint == 0 ? 0 : 2;  // theta1 or theta2 in the state
      const double rest = joint == 0 ? -90.0 : 0.0;
      std::ostringstream csv[3];
      for (std::ostringstream& c : csv) c << kTrajectoryHeader << "\n";
      std::ostringstream table;
      table << "| tau" << joint + 1 << " [N m] | linear steady state | leg's equilibrium | at "
            << fmt(cfg.t_end, 0)
            << " s: exact / paper-style / nonlinear | max error, exact / paper-style |\n"
            << "|---:|---:|---:|---|---|\n";
      for (const double value : torques) {
        Vector2<double> tau = Vector2<double>::Zero();
        tau(joint) = value;
        Trajectory<double> tr[3];
        for (const Plant p : kPlants) {
          tr[static_cast<int>(p)] = run_from_rest(lm, p, kStart, kStart, tau, cfg).trajectory;
          write_trajectory_csv(csv[static_cast<int>(p)], tr[static_cast<int>(p)]);
        }
        const Vector2<double> dq_lin = K.fullPivLu().solve(tau);
        const Result<Vector2<double>> eq = try_stable_equilibrium(lm.leg, tau);
        if (!eq.ok()) ++without_equilibrium;
        table << "| " << fmt(value, 1) << " | " << fmt(dq_lin(joint) * kDeg, 1) << " | "
              << (eq.ok() ? fmt(eq.value()(joint) * kDeg - rest, 1) : std::string("none")) << " | ";
        for (int k = 0; k < 3; ++k) {
          table << (k ? " / " : "") << fmt(tr[k].state.back()(link) * kDeg - rest, 1);
        }
        table << " | " << fmt(max_angle_gap(tr[0], tr[2]) * kDeg, 1) << " / "
              << fmt(max_angle_gap(tr[1], tr[2]) * kDeg, 1) << " |\n";
      }
      const std::string kind = joint == 0 ? "knee" : "ankle";
      for (const Plant p : kPlants) {
        ctx.write(tn + "_linear_" + kind + "_sweep_" + plant_name(p) + ".csv",
                  csv[static_cast<int>(p)].str());
      }
      rep << "#### Figure " << figure << ": " << kind << "-torque sweep, theta" << joint + 1
          << " (test " << t.number << ": " << fmt(t.height, 2) << " m, " << fmt(t.mass, 0)
          << " kg)\n\nFigure `figure_" << figure << ".png`.\n\n"
          << table.str() << "\n";
      ++figure;
    }
  }
  rep << "An angle beyond 180 deg means the link turned over. Both linear models head, for "
         "every torque, to the same steady state K^-1 dtau: a linear model cannot turn over, so "
         "the \"uncontrolled increase\" is gone, as the "
         "paper says. ";
  if (without_equilibrium > 0) {
    rep << "For the same reason the linear models also settle down for the " << without_equilibrium
        << " sweep torques at which the leg has no static equilibrium at all (\"none\" above) "
           "and keeps turning: there the linear steady state is an artefact. ";
  }
  rep << "Where the leg has an equilibrium, the linear steady state is close to it for small "
         "torques and departs from it as the torque grows (the gravity torque is a sine, K its "
         "slope at the rest).\n\n";
  return rep.str();
}

/// The experiments of `exoleg reproduce`, in report order.
std::vector<Experiment> experiments() {
  return {release_experiment, sweep_experiment, linear_experiment};
}

std::string report_header(const ReproduceConfig& cfg) {
  std::ostringstream o;
  const IntegratorChoice& c = cfg.integrator;
  o << "# exoleg reproduce: the paper's experiments\n\n"
    << "Velandia, Tibaduiza, Anaya, \"Proposal of Novel Model for a 2 DOF Exoskeleton for "
       "Lower-Limb Rehabilitation\", Robotics 2017, 6, 20, sections 3.2-3.3, Figures 5-22. Written "
       "by "
       "`exoleg reproduce`; every number below comes from the simulations whose data are in this "
       "directory.\n\n"
    << "- Model: exoleg's Lagrangian model with the paper's parameters (Table 1, eq. 4-5, "
       "exoskeleton hardware 0.13 kg on the shank and 0.70 kg on the foot, b1 = b2 = "
       "0.3 N m s/rad, g = 9.8 m/s^2), with the paper's errors corrected (docs/model.md, errata 1-3: "
       "friction on the velocity, the Lagrangian Coriolis terms, a 2x2 solve for the "
       "accelerations). Its foot inertia follows eq. 5 (M22 = 0.0566 kg m^2 for test 1, not the "
       "printed 0.0616, docs/model.md, erratum 4).\n"
    << "- Angles as in the paper's Figure 3: theta1 from the horizontal, theta2 relative to the "
       "shank; the leg hangs at (-90, 0) deg.\n"
    << "- Integrator: " << c.name;
  if (c.name == "rk4") {
    o << ", step " << c.rk4_step << " s";
  } else {
    o << " (SUNDIALS CVODE, analytic Jacobian), rtol " << c.rtol << ", atol " << c.atol;
  }
  o << "; figure runs " << fmt(cfg.t_end, 0) << " s with outputs every " << cfg.dt_out
    << " s; settling runs " << fmt(cfg.settle_time, 0) << " s (";
  if (c.name == "rk4") {
    o << "step " << cfg.settle_integrator.rk4_step << " s";
  } else {
    o << "rtol " << cfg.settle_integrator.rtol << ", atol " << cfg.settle_integrator.atol;
  }
  o << ").\n\n";
  return o.str();
}

/// The plot script: --plot-script, else the installed one next to the executable
/// (<prefix>/share/exoleg/plot_figures.py), else the source tree's.
std::string find_plot_script(const std::string& given) {
  namespace fs = std::filesystem;
  if (!given.empty()) {
    if (!fs::is_regular_file(given)) throw UsageError("--plot-script: no file '" + given + "'");
    return given;
  }
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const fs::path installed = exe.parent_path().parent_path() / "share/exoleg/plot_figures.py";
    if (fs::is_regular_file(installed, ec)) return installed.string();
  }
#ifdef EXOLEG_PLOT_SCRIPT
  if (fs::is_regular_file(EXOLEG_PLOT_SCRIPT, ec)) return EXOLEG_PLOT_SCRIPT;
#endif
  throw RunFailure(
      "cannot find plot_figures.py (give --plot-script PATH, or --no-plots for data only)");
}

/// Runs `python script --data DIR --out DIR`, its stdout sent to stderr; throws RunFailure.
void run_plot_script(const std::string& python, const std::string& script, const std::string& dir) {
  std::vector<std::string> args = {python, script, "--data", dir, "--out", dir};
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, STDERR_FILENO, STDOUT_FILENO);
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, python.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) {
    throw RunFailure("cannot run " + python + ": " + std::strerror(rc) +
                     " (install python3-matplotlib: scripts/setup-deps sim)");
  }
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) throw RunFailure("waiting for " + python + " failed");
  }
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    throw RunFailure(script + " failed (exit status " +
                     std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : -1) +
                     "); its messages are above");
  }
}

struct ReproduceArgs {
  std::string out_dir;
  std::string python = "/usr/bin/python3";
  std::string plot_script;
  bool no_plots = false;
  std::string integrator;
};

void reproduce(const ReproduceArgs& a, std::ostream& out) {
  namespace fs = std::filesystem;
  ReproduceConfig cfg;
  cfg.out_dir = a.out_dir;
  if (!a.integrator.empty()) cfg.integrator.name = a.integrator;
#ifndef EXOLEG_CLI_WITH_CVODE
  if (a.integrator.empty()) cfg.integrator.name = "rk4";
#endif
  if (cfg.integrator.name == "rk4") cfg.integrator.rk4_step = 0.001;
  cfg.settle_integrator = cfg.integrator;
  cfg.settle_integrator.rtol = 1e-6;
  cfg.settle_integrator.atol = 1e-8;
  cfg.settle_integrator.rk4_step = 0.002;
  const std::string& method = cfg.integrator.name;
  if (method != "rk4" && method != "cvode-bdf" && method != "cvode-adams") {
    throw UsageError("--integrator: '" + method + "' is not one of cvode-bdf, cvode-adams, rk4");
  }
  std::string script;
  if (!a.no_plots) script = find_plot_script(a.plot_script);
  std::error_code ec;
  fs::create_directories(cfg.out_dir, ec);
  if (ec || !fs::is_directory(cfg.out_dir)) {
    throw RunFailure("--out: cannot create the directory '" + cfg.out_dir + "'" +
                     (ec ? ": " + ec.message() : ""));
  }
  Context ctx{cfg, {}};
  std::string report = report_header(cfg);
  for (const Experiment& e : experiments()) report += e(ctx);
  ctx.write("report.md", report);
  if (!a.no_plots) {
    run_plot_script(a.python, script, cfg.out_dir);
    for (int f = 5; f <= 22; ++f) {
      char name[32];
      std::snprintf(name, sizeof name, "figure_%02d.png", f);
      if (!fs::is_regular_file(cfg.out_dir + "/" + name)) {
        throw RunFailure(std::string("the plot script did not write ") + name);
      }
      ctx.written.emplace_back(name);
    }
  }
  for (const std::string& f : ctx.written) out << cfg.out_dir << "/" << f << "\n";
}

}  // namespace

void add_reproduce_command(CLI::App& app, Action& action) {
  auto* sub = app.add_subcommand(
      "reproduce",
      "Run the paper's experiments (sections 3.2-3.3: nonlinear and linear models) for tests "
      "1-3 and write their CSV data, figures 5-22 (PNG, matplotlib) and report.md into --out");
  auto a = std::make_shared<ReproduceArgs>();
  sub->add_option("--out", a->out_dir, "Output directory (created if missing)")->required();
  sub->add_option("--python", a->python,
                  "Python with matplotlib for the figures (default /usr/bin/python3, Debian's)");
  sub->add_option("--plot-script", a->plot_script,
                  "Path of plot_figures.py (default: the installed one, else the source tree's)");
  sub->add_flag("--no-plots", a->no_plots, "Write the data and report.md only");
  sub->add_option("--integrator", a->integrator,
                  "cvode-bdf (default when built with SUNDIALS), cvode-adams or rk4");
  sub->callback([&action, a] { action = [a](std::ostream& out) { reproduce(*a, out); }; });
}

}  // namespace exoleg::cli
