// exoleg reproduce: report.md's sections on the linear models (Figures 14-22).
#include <sstream>

#include "reproduce/report.hpp"

namespace exoleg::cli {

std::string linear_report(const std::vector<paper::LinearRelease>& release,
                          const paper::ValidityScan& validity,
                          const std::vector<paper::LinearSweep>& sweeps, const paper::Timing& cfg) {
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
         "M11(0) and M22, docs/model.md, erratum 5) and with the **nonlinear** model, all by the "
         "same "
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
  for (const paper::LinearRelease& lr : release) {
    const paper::PaperTest& t = lr.test;
    const paper::ThreeRuns& tr = lr.runs;
    rep << "| " << t.number << " | " << fmt(paper::max_angle_gap(tr[0], tr[2]) * kDegPerRad, 1)
        << " | " << fmt(paper::max_angle_gap(tr[1], tr[2]) * kDegPerRad, 1) << " | ";
    for (std::size_t k = 0; k < 3; ++k) {
      const Vector2<double> d =
          (angles(tr[k].state.back()) - angles(hanging_rest<double>())) * kDegPerRad;
      rep << (k ? " / " : "") << fmt(d(0), 1) << ", " << fmt(d(1), 1);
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
  rep << "### How far from the rest the linear models hold\n\n"
      << "Release from the deviation (a, 0, a, 0) with zero torque, " << fmt(cfg.t_end, 0)
      << " s; largest angle error of each linear model against the nonlinear run, in degrees "
         "and as a fraction of a. \"Valid\" below means an error of at most "
      << fmt(100 * validity.tolerance, 0) << " % of a.\n\n"
      << "| a [deg] | test 1 exact | test 1 paper-style | test 2 exact | test 2 paper-style | "
         "test 3 exact | test 3 paper-style |\n"
      << "|---:|---:|---:|---:|---:|---:|---:|\n";
  for (std::size_t i = 0; i < validity.amplitudes.size(); ++i) {
    const double a = validity.amplitudes[i];
    rep << "| " << fmt(a * kDegPerRad, 0);
    for (std::size_t ti = 0; ti < 3; ++ti) {
      for (std::size_t k = 0; k < 2; ++k) {
        const double gap = validity.gap[i][ti][k];
        rep << " | "
            << (gap * kDegPerRad < 0.01 ? fmt(gap * kDegPerRad, 4) : fmt(gap * kDegPerRad, 2))
            << " (" << fmt(100 * gap / a, gap / a < 0.01 ? 2 : 0) << " %)";
      }
    }
    rep << " |\n";
  }
  rep << "\n";
  for (std::size_t ti = 0; ti < 3; ++ti) {
    const double exact_deg = validity.valid_up_to[ti][0] * kDegPerRad;
    const double paper_deg = validity.valid_up_to[ti][1] * kDegPerRad;
    rep << "- test " << ti + 1
        << ": the exact linear model is valid up to a = " << fmt(exact_deg, 0)
        << " deg; the paper-style one "
        << (paper_deg > 0 ? "up to a = " + fmt(paper_deg, 0) + " deg"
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
         "G(q) = tau (include/exoleg/linear/equilibria.hpp), which exists only for |tau1 - tau2| "
         "<= g1 "
         "and |tau2| <= g2. Angles below are deviations from the rest [deg] of the swept "
         "joint.\n\n";
  int figure = 17;
  int without_equilibrium = 0;  // sweep torques at which the leg has no static equilibrium
  for (const paper::LinearSweep& sw : sweeps) {
    const paper::PaperTest& t = sw.test;
    const int joint = sw.joint;
    const int link = joint == 0 ? 0 : 2;  // theta1 or theta2 in the state
    const double rest = angles(hanging_rest<double>())(joint) * kDegPerRad;
    std::ostringstream table;
    table << "| tau" << joint + 1 << " [N m] | linear steady state | leg's equilibrium | at "
          << fmt(cfg.t_end, 0)
          << " s: exact / paper-style / nonlinear | max error, exact / paper-style |\n"
          << "|---:|---:|---:|---|---|\n";
    for (const paper::LinearSweepRun& r : sw.runs) {
      const paper::ThreeRuns& tr = r.runs;
      if (!r.has_equilibrium) ++without_equilibrium;
      table << "| " << fmt(r.torque, 1) << " | " << fmt(r.linear_steady(joint) * kDegPerRad, 1)
            << " | "
            << (r.has_equilibrium ? fmt(r.equilibrium(joint) * kDegPerRad - rest, 1)
                                  : std::string("none"))
            << " | ";
      for (std::size_t k = 0; k < 3; ++k) {
        table << (k ? " / " : "") << fmt(tr[k].state.back()(link) * kDegPerRad - rest, 1);
      }
      table << " | " << fmt(paper::max_angle_gap(tr[0], tr[2]) * kDegPerRad, 1) << " / "
            << fmt(paper::max_angle_gap(tr[1], tr[2]) * kDegPerRad, 1) << " |\n";
    }
    const std::string kind = joint == 0 ? "knee" : "ankle";
    rep << "#### Figure " << figure << ": " << kind << "-torque sweep, theta" << joint + 1
        << " (test " << t.number << ": " << fmt(t.height, 2) << " m, " << fmt(t.mass, 0)
        << " kg)\n\nFigure `figure_" << figure << ".png`.\n\n"
        << table.str() << "\n";
    ++figure;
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

}  // namespace exoleg::cli
