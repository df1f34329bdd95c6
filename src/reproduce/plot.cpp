#include "reproduce/plot.hpp"

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <sstream>
#include <vector>

#include "io/animation_run.hpp"
#include "common/cli.hpp"
#include "io/atomic_file.hpp"

extern char** environ;

namespace exoleg::cli {

std::string find_plot_script(const std::string& given) {
  return find_script(given, "plot_figures.py", "--plot-script", ", or --no-plots for data only");
}

/// Runs `python script --data DIR --out DIR`, its stdout sent to stderr; throws RunFailure.
void run_plot_script(const std::string& python, const std::string& script, const std::string& dir) {
  run_python(python, {script, "--data", dir, "--out", dir}, script);
}

namespace {

/// Starts `python` with `arguments` (posix_spawn, with `actions`) and registers it with
/// set_output_child, so that an interrupting signal is passed on to the script (which removes
/// its temporary files). posix_spawn's result: 0, or the error number.
int spawn_python(const std::string& python, const std::vector<std::string>& arguments,
                 const posix_spawn_file_actions_t& actions, pid_t& pid) {
  std::vector<std::string> args = {python};
  args.insert(args.end(), arguments.begin(), arguments.end());
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  const int rc = posix_spawn(&pid, python.c_str(), &actions, nullptr, argv.data(), environ);
  if (rc == 0) set_output_child(pid);
  return rc;
}

/// Waits for the script spawn_python started, then unregisters it; its wait status. Throws
/// RunFailure if waiting fails.
int wait_for_python(pid_t pid, const std::string& python) {
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) {
      set_output_child(0);
      throw RunFailure("waiting for " + python + " failed");
    }
  }
  set_output_child(0);
  return status;
}

}  // namespace

void run_python(const std::string& python, const std::vector<std::string>& arguments,
                const std::string& what) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, STDERR_FILENO, STDOUT_FILENO);
  pid_t pid = 0;
  const int rc = spawn_python(python, arguments, actions, pid);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) {
    throw RunFailure("cannot run " + python + ": " + std::strerror(rc) +
                     " (install python3-matplotlib: scripts/setup-deps sim)");
  }
  const int status = wait_for_python(pid, python);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    throw RunFailure(what + " failed (exit status " +
                     std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : -1) +
                     "); its messages are above");
  }
}

std::string find_script(const std::string& given, const std::string& name,
                        const std::string& option, const std::string& hint) {
  namespace fs = std::filesystem;
  if (!given.empty()) {
    if (!fs::is_regular_file(given)) throw UsageError(option + ": no file '" + given + "'");
    return given;
  }
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const fs::path installed = exe.parent_path().parent_path() / "share/exoleg" / name;
    if (fs::is_regular_file(installed, ec)) return installed.string();
  }
#ifdef EXOLEG_SCRIPTS_DIR
  const fs::path source = fs::path(EXOLEG_SCRIPTS_DIR) / name;
  if (fs::is_regular_file(source, ec)) return source.string();
#endif
  throw RunFailure("cannot find " + name + " (give " + option + " PATH" + hint + ")");
}

ScriptRun run_script(const std::string& python, const std::vector<std::string>& args) {
  int fds[2];
  if (::pipe(fds) != 0)
    throw RunFailure(std::string("cannot create a pipe: ") + std::strerror(errno));
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, fds[1], STDOUT_FILENO);
  posix_spawn_file_actions_adddup2(&actions, fds[1], STDERR_FILENO);
  posix_spawn_file_actions_addclose(&actions, fds[0]);
  posix_spawn_file_actions_addclose(&actions, fds[1]);
  pid_t pid = 0;
  const int rc = spawn_python(python, args, actions, pid);
  posix_spawn_file_actions_destroy(&actions);
  ::close(fds[1]);
  if (rc != 0) {
    ::close(fds[0]);
    throw RunFailure("cannot run " + python + ": " + std::strerror(rc) +
                     " (install python3-matplotlib and python3-pil: scripts/setup-deps animate)");
  }
  ScriptRun run;
  char buf[4096];
  for (;;) {
    const ssize_t n = ::read(fds[0], buf, sizeof buf);
    if (n > 0) {
      run.output.append(buf, static_cast<std::size_t>(n));
    } else if (n == 0 || errno != EINTR) {
      break;
    }
  }
  ::close(fds[0]);
  const int status = wait_for_python(pid, python);
  run.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return run;
}

namespace {

/// The last non-empty line of a script's output (its error message).
std::string last_line(const std::string& text) {
  std::istringstream in(text);
  std::string line;
  std::string last;
  while (std::getline(in, line)) {
    if (line.find_first_not_of(" \t\r") != std::string::npos) last = line;
  }
  return last;
}

bool ends_with(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

std::string csv_numbers(const double* v, int n) {
  std::ostringstream s;
  s.precision(17);
  for (int i = 0; i < n; ++i) s << (i ? "," : "") << v[i];
  return s.str();
}

}  // namespace

int run_animation(const AnimationRequest& r) {
  const std::string suffix = ends_with(r.output, ".gif")   ? ".gif"
                             : ends_with(r.output, ".mp4") ? ".mp4"
                                                           : "";
  if (suffix.empty()) {
    throw UsageError("--output: '" + r.output + "' must end in .gif or .mp4");
  }
  require_writable_output(r.output, "--output");
  // The run is read and checked here, once (io/animation_run.hpp); the script gets only
  // its checked numbers: native doubles, row after row, in a registered temporary file.
  const AnimationRun run_data = read_animation_run(r.input, "--input", r.joints);
  const std::string bytes(reinterpret_cast<const char*>(run_data.values.data()),
                          run_data.values.size() * sizeof(double));
  const ScratchFile data(".f64", bytes, "--input");
  std::string columns;
  for (const std::string& c : run_data.columns) columns += (columns.empty() ? "" : ",") + c;
  int frames = 0;
  produce_file_atomically(
      r.output, suffix,
      [&](const std::string& tmp) {
        std::ostringstream fps;
        fps.precision(17);
        fps << r.fps;
        std::ostringstream angle;
        angle.precision(17);
        angle << r.thigh_angle;
        const ScriptRun run = run_script(
            r.python, {r.script, "--data", data.path(), "--columns", columns, "--rows",
                       std::to_string(run_data.rows()), "--output", tmp, "--fps", fps.str(),
                       "--lengths", csv_numbers(r.lengths.data(), 3), "--torque-limit",
                       csv_numbers(r.torque_limit.data(), static_cast<int>(r.torque_limit.size())),
                       "--thigh-angle", angle.str(),
                       "--title", r.title});
        if (run.status == 2) throw UsageError(last_line(run.output));
        if (run.status != 0) {
          throw RunFailure(r.script + " failed (exit status " + std::to_string(run.status) +
                           "): " + last_line(run.output));
        }
        // "animate_leg: N frames -> PATH"
        const std::string line = last_line(run.output);
        const std::size_t colon = line.find(": ");
        if (colon != std::string::npos) frames = std::atoi(line.c_str() + colon + 2);
      },
      "--output");
  return frames;
}

}  // namespace exoleg::cli
