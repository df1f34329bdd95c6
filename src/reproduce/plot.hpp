// exoleg reproduce and animate: finding the tool's Python scripts (scripts/plot_figures.py,
// scripts/animate_leg.py) and running them (the only place the tool starts another process).
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

namespace exoleg::cli {

/// The plot script: find_script(given, "plot_figures.py", "--plot-script").
std::string find_plot_script(const std::string& given);

/// Runs `python script --data DIR --out DIR`, its stdout sent to stderr; throws RunFailure.
void run_plot_script(const std::string& python, const std::string& script, const std::string& dir);

/// The script `name` of the tool (e.g. "animate_leg.py"): `given` (the option `option`) if not
/// empty, else the installed one (<prefix>/share/exoleg/NAME), else the source tree's
/// (scripts/NAME). Throws UsageError (a given path that is no file) or RunFailure (none found;
/// `hint` is added to its message).
std::string find_script(const std::string& given, const std::string& name,
                        const std::string& option, const std::string& hint = "");

/// What a script run returned: its exit status (-1 if killed by a signal) and its stdout and
/// stderr together.
struct ScriptRun {
  int status = -1;
  std::string output;
};

/// Runs `python args...` and collects its output; throws RunFailure if it cannot start.
ScriptRun run_script(const std::string& python, const std::vector<std::string>& args);

/// One animation of a run's CSV (scripts/animate_leg.py): the leg to scale, the reference
/// ghost, the torque bars, one frame every 1/fps s.
struct AnimationRequest {
  std::string python = "/usr/bin/python3";
  std::string script;  ///< animate_leg.py (find_script)
  std::string input;   ///< a CSV of exoleg simulate or exoleg control (io/animation_run.hpp)
  std::string output;  ///< .gif or .mp4
  double fps = 25;     ///< [frames/s]
  int joints = 2;  ///< 2: knee and ankle (the thigh drawn fixed), 3: hip, knee and ankle
  Eigen::Vector3d lengths = Eigen::Vector3d::Zero();  ///< thigh, shank, foot [m]
  /// Knee, ankle (hip, knee, ankle for 3 joints) [N m]: the bars' scale; one per joint.
  std::vector<double> torque_limit{15, 15};
  double thigh_angle = 0;  ///< hip-to-knee direction from +x [rad] (2 joints: it is fixed)
  std::string title;
};

/// Reads and checks r.input (read_animation_run: the script is handed only its checked
/// numbers), writes r.output atomically (a failure leaves no file) and returns the number of
/// frames. Throws UsageError for an input the reader rejects, an option the script rejects
/// (exit status 2: its one line) or an output that is not .gif/.mp4 or not writable;
/// RunFailure for any other failure.
int run_animation(const AnimationRequest& r);
/// Runs `python ARGUMENTS...`, its stdout sent to stderr; throws RunFailure naming `what`.
void run_python(const std::string& python, const std::vector<std::string>& arguments,
                const std::string& what);

}  // namespace exoleg::cli
