// exoleg animate: a run's CSV (exoleg simulate or exoleg control) as an animated GIF or MP4
// of the leg, drawn to scale from the subject's model (scripts/animate_leg.py through Debian's
// python3-matplotlib and python3-pil; reproduce/plot.hpp runs it).
#include <memory>
#include <ostream>
#include <sstream>

#include "common/cli.hpp"
#include "reproduce/plot.hpp"

namespace exoleg::cli {
namespace {

struct AnimateArgs {
  ModelArgs model;
  std::string input;
  std::string output;
  std::string fps = "25";
  std::string python = "/usr/bin/python3";
  std::string script;
};

void run(const AnimateArgs& a, std::ostream& out) {
  AnimationRequest r;
  r.fps = parse_number(a.fps, "--fps");
  r.python = a.python;
  r.input = a.input;  // read and checked by run_animation (io/animation_run.hpp)
  r.output = a.output;
  std::ostringstream title;
  if (a.model.three_links()) {
    // The hip at the origin: thigh, shank and foot all move (LegChain's lengths).
    const LegChain<double, 3> c = a.model.chain3();
    r.joints = 3;
    r.lengths << c.links[0].length, c.links[1].length, c.links[2].length;
    r.torque_limit = {c.torque_limit(0), c.torque_limit(1), c.torque_limit(2)};
    const Subject<double> s = a.model.subject();
    title << "exoleg: " << s.height << " m, " << s.mass << " kg, 3 links, " << a.input;
  } else {
    const LegModeld m = a.model.model();
    const Anthropometry<double> anth = a.model.anthropometry();
    // The lengths the dynamics use (LegModel) and the thigh's from Table 1 (anthropometry).
    r.lengths << anth.thigh.length, m.shank.length, m.foot.length;
    r.torque_limit = {m.torque_limit(0), m.torque_limit(1)};
    title << "exoleg: " << anth.subject.height << " m, " << anth.subject.mass << " kg"
          << (a.model.has_coefficients() ? " (identified: " + a.model.coefficients_file + ")"
                                         : "")
          << ", " << a.input;
  }
  r.title = title.str();
  r.script = find_script(a.script, "animate_leg.py", "--script");
  const int frames = run_animation(r);
  out << a.output << ": " << frames << " frames at " << a.fps << " frames/s\n";
}

}  // namespace

void add_animate_command(CLI::App& app, Action& action) {
  const auto [sub, a] = add_command<AnimateArgs>(
      app, action, "animate",
      "Animate a run (a CSV of exoleg simulate or exoleg control) as a GIF or MP4: the leg to "
      "scale, the reference pose as a ghost, the joint torques as bars, the time",
      run);
  a->model.add_to(*sub);
  a->model.add_links_to(*sub);
  sub->add_option("--input", a->input,
                  "The run: a CSV with t, theta1, theta2 (and tau1, tau2, "
                  "ref_theta1, ref_theta2 when present; with --links 3 also theta3, tau3, "
                  "ref_theta3: the hip at the origin, every segment moving)")
      ->required();
  sub->add_option("--output", a->output, "leg.gif, or leg.mp4 (needs ffmpeg); written atomically")
      ->required();
  sub->add_option("--fps", a->fps, "Frames per second of the run's time, (0, 120] (default 25)");
  sub->add_option("--python", a->python, "Python with matplotlib and Pillow (Debian's)")
      ->capture_default_str();
  sub->add_option("--script", a->script,
                  "Path of animate_leg.py (default: the installed one, else the source tree's)");
}

}  // namespace exoleg::cli
