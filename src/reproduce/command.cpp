// exoleg reproduce: the paper's experiments (sections 3.2-3.3: the nonlinear model's figures
// 5-13, the linear models' figures 14-22) as CSV data, PNG figures (scripts/plot_figures.py
// through /usr/bin/python3) and report.md.
//
// The experiments themselves are the library's (exoleg/paper/experiments.hpp); this file runs
// them with the chosen integrator and writes their data, report.hpp words the report, plot.hpp
// draws the figures. To add an experiment: a function in experiments.hpp, its CSV files and
// report section here and in report_*.cpp, an entry to FIGURES in scripts/plot_figures.py.
#include <cstdio>
#include <filesystem>
#include <memory>
#include <ostream>
#include <sstream>
#include <vector>

#include "io/atomic_file.hpp"
#include "io/csv.hpp"
#include "reproduce/plot.hpp"
#include "reproduce/report.hpp"

namespace exoleg::cli {
namespace {

/// The amplitudes of the validity scan [deg] and the error it allows (a fraction of a).
constexpr double kValidityAmplitudesDeg[] = {1, 2, 5, 10, 15, 20, 30, 45, 60, 90};
constexpr double kValidityTolerance = 0.05;
/// Frames per second of test1_release.gif (the 10-s release: 101 frames, a few seconds of
/// matplotlib; docs/simulation.md).
constexpr double kReleaseGifFps = 10;
constexpr const char* kReleaseGif = "test1_release.gif";

/// Writes the files of the run into out_dir and remembers them for the listing on stdout.
struct Writer {
  const std::string& dir;
  std::vector<std::string> written;  // relative to dir
  void write(const std::string& name, const std::string& content) {
    write_file_atomically(dir + "/" + name, content, "--out");
    written.push_back(name);
  }
};

/// The rows of several trajectories one after the other, under one header.
template <class Range, class Get>
std::string concatenated_csv(const Range& runs, Get&& get) {
  std::ostringstream csv;
  csv << kTrajectoryHeader << "\n";
  for (const auto& r : runs) write_trajectory_csv(csv, get(r));
  return csv.str();
}

std::string test_name(const paper::PaperTest& t) { return "test" + std::to_string(t.number); }

struct ReproduceArgs {
  std::string out_dir;
  std::string python = "/usr/bin/python3";
  std::string plot_script;
  std::string animate_script;
  bool no_plots = false;
  std::string integrator = kDefaultIntegrator;
};

void reproduce(const ReproduceArgs& a, std::ostream& out) {
  namespace fs = std::filesystem;
  ReproduceConfig cfg;
  cfg.out_dir = a.out_dir;
  cfg.integrator.name = a.integrator;
  check_integrator_name(cfg.integrator.name);
  // The settling runs only need their end state: looser tolerances, same integrator.
  cfg.settle_integrator = cfg.integrator;
  cfg.settle_integrator.rtol = 1e-6;
  cfg.settle_integrator.atol = 1e-8;
  cfg.settle_integrator.rk4_step = 2 * cfg.integrator.rk4_step;
  std::string script;
  std::string animate_script;
  if (!a.no_plots) {
    script = find_plot_script(a.plot_script);
    animate_script = find_script(a.animate_script, "animate_leg.py", "--animate-script",
                                 ", or --no-plots for data only");
  }
  std::error_code ec;
  if (fs::exists(fs::symlink_status(cfg.out_dir, ec)) && !fs::is_directory(cfg.out_dir, ec)) {
    throw UsageError("--out: '" + cfg.out_dir + "' exists and is not a directory");
  }
  // Every file of the run may be written before the first experiment runs (outputs never
  // replace something that is not a regular file: io/atomic_file.hpp); the figures are
  // renamed into place by the plot script, so a device or FIFO is refused for them too.
  if (!a.no_plots) {
    for (int f = 5; f <= 22; ++f) {
      char name[32];
      std::snprintf(name, sizeof name, "/figure_%02d.png", f);
      check_output_path(cfg.out_dir + name, "--out", false);
    }
    check_output_path(cfg.out_dir + "/" + kReleaseGif, "--out");
  }
  fs::create_directories(cfg.out_dir, ec);
  if (ec || !fs::is_directory(cfg.out_dir)) {
    throw RunFailure("--out: cannot create the directory '" + cfg.out_dir + "'" +
                     (ec ? ": " + ec.message() : ""));
  }
  auto sim = [&](const LegModeld& m, const SimulationProblem<double>& p,
                 const LinearDynamics<double>* linear) {
    return run_simulation(m, p, cfg.integrator, linear);
  };
  auto settle = [&](const LegModeld& m, const SimulationProblem<double>& p,
                    const LinearDynamics<double>* linear) {
    return run_simulation(m, p, cfg.settle_integrator, linear);
  };
  const paper::Timing& timing = cfg.timing;
  Writer w{cfg.out_dir, {}};
  std::string report = report_header(cfg);

  const std::vector<paper::ReleaseRun> release = paper::release_test(sim, settle, timing);
  for (const paper::ReleaseRun& r : release) {
    w.write(test_name(r.test) + "_release.csv", trajectory_csv(r.figure));
  }
  report += release_report(release, timing);
  if (!a.no_plots) report += release_animation_report(kReleaseGif, kReleaseGifFps);

  const std::vector<paper::Sweep> sweeps = paper::torque_sweeps(sim, settle, timing);
  for (const paper::Sweep& s : sweeps) {
    w.write(test_name(s.test) + (s.joint == 0 ? "_knee_sweep.csv" : "_ankle_sweep.csv"),
            concatenated_csv(s.runs, [](const paper::SweepRun& r) -> const Trajectory<double>& {
              return r.figure;
            }));
  }
  report += sweep_report(sweeps, timing);

  const std::vector<paper::LinearRelease> lin_release = paper::linear_release(sim, timing);
  std::vector<double> amplitudes;
  for (const double deg : kValidityAmplitudesDeg) amplitudes.push_back(deg * kRadPerDeg);
  const paper::ValidityScan validity =
      paper::validity_scan(sim, amplitudes, kValidityTolerance, timing);
  const std::vector<paper::LinearSweep> lin_sweeps = paper::linear_sweeps(sim, timing);
  for (const paper::LinearRelease& r : lin_release) {
    for (const paper::LinearPlant p : paper::kLinearPlants) {
      w.write(test_name(r.test) + "_linear_release_" + paper::name(p) + ".csv",
              trajectory_csv(r.runs[static_cast<std::size_t>(p)]));
    }
  }
  for (const paper::LinearSweep& s : lin_sweeps) {
    const std::string kind = s.joint == 0 ? "knee" : "ankle";
    for (const paper::LinearPlant p : paper::kLinearPlants) {
      const auto k = static_cast<std::size_t>(p);
      w.write(test_name(s.test) + "_linear_" + kind + "_sweep_" + paper::name(p) + ".csv",
              concatenated_csv(s.runs,
                               [k](const paper::LinearSweepRun& r) -> const Trajectory<double>& {
                                 return r.runs[k];
                               }));
    }
  }
  report += linear_report(lin_release, validity, lin_sweeps, timing);

  w.write("report.md", report);
  if (!a.no_plots) {
    run_plot_script(a.python, script, cfg.out_dir);
    for (int f = 5; f <= 22; ++f) {
      char name[32];
      std::snprintf(name, sizeof name, "figure_%02d.png", f);
      if (!fs::is_regular_file(cfg.out_dir + "/" + name)) {
        throw RunFailure(std::string("the plot script did not write ") + name);
      }
      w.written.emplace_back(name);
    }
    // The paper's first experiment in motion: test 1's release, the leg to scale.
    const paper::PaperTest& t1 = paper::kTests[0];
    const LegModeld m1 = paper::paper_model(t1);
    AnimationRequest anim;
    anim.python = a.python;
    anim.script = animate_script;
    anim.input = cfg.out_dir + "/" + test_name(t1) + "_release.csv";
    anim.output = cfg.out_dir + "/" + kReleaseGif;
    anim.fps = kReleaseGifFps;
    anim.lengths << anthropometry(Subject<double>{t1.height, t1.mass}).thigh.length,
        m1.shank.length, m1.foot.length;
    anim.torque_limit = {m1.torque_limit(0), m1.torque_limit(1)};
    anim.title = "Test 1 (1.90 m, 90 kg): release from the horizontal, no torque";
    try {
      (void)run_animation(anim);
    } catch (const UsageError& e) {  // the data is the tool's own: not the user's mistake
      throw RunFailure(std::string("animating ") + anim.input + ": " + e.what());
    }
    w.written.emplace_back(kReleaseGif);
  }
  for (const std::string& f : w.written) out << cfg.out_dir << "/" << f << "\n";
}

}  // namespace

void add_reproduce_command(CLI::App& app, Action& action) {
  const auto [sub, a] = add_command<ReproduceArgs>(
      app, action, "reproduce",
      "Run the paper's experiments (sections 3.2-3.3: nonlinear and linear models) for tests "
      "1-3 and write their CSV data, figures 5-22 (PNG, matplotlib), test1_release.gif and "
      "report.md into --out",
      reproduce);
  sub->add_option("--out", a->out_dir, "Output directory (created if missing)")->required();
  sub->add_option("--python", a->python, "Python with matplotlib for the figures (Debian's)")
      ->capture_default_str();
  sub->add_option("--plot-script", a->plot_script,
                  "Path of plot_figures.py (default: the installed one, else the source tree's)");
  sub->add_option("--animate-script", a->animate_script,
                  "Path of animate_leg.py (default: the installed one, else the source tree's)");
  sub->add_flag("--no-plots", a->no_plots,
                "Write the data and report.md only (no figures, no GIF)");
  sub->add_option("--integrator", a->integrator, kIntegratorNames)->capture_default_str();
}

}  // namespace exoleg::cli
