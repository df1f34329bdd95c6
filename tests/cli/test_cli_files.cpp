// What the tool reads and writes (docs/inputs.md): every input file is a regular file of at
// most 64 MB (io/bounded_read.hpp), every output appears whole or not at all, also when the
// run is interrupted by SIGINT or SIGTERM, and an output path that is not a regular file is
// written through (character device, FIFO) or refused, never replaced (io/atomic_file.hpp).
#include <catch2/catch.hpp>

#include "support/cli_runner.hpp"

#ifdef EXOLEG_CLI_PATH
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/resource.h>
#include <sys/un.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "io/animation_run.hpp"
#include "io/session_reference.hpp"
#include "common/cli.hpp"
#include "io/atomic_file.hpp"
#include "io/bounded_read.hpp"
#include "io/csv_reader.hpp"
#include "io/csv.hpp"

using namespace exoleg;
using namespace exoleg::cli;
namespace fs = std::filesystem;

namespace {

/// A fresh scratch directory, removed at the end of the test.
struct ScratchDir {
  fs::path path;
  explicit ScratchDir(const std::string& name)
      : path(fs::temp_directory_path() / (name + "_" + std::to_string(getpid()))) {
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~ScratchDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
  [[nodiscard]] std::string operator/(const std::string& f) const { return (path / f).string(); }
  /// Names in the directory other than `keep` (a temporary file left behind shows here).
  [[nodiscard]] std::vector<std::string> others(const std::vector<std::string>& keep) const {
    std::vector<std::string> out;
    for (const auto& e : fs::directory_iterator(path)) {
      const std::string n = e.path().filename().string();
      if (std::find(keep.begin(), keep.end(), n) == keep.end()) out.push_back(n);
    }
    return out;
  }
};

mode_t mode_of(const std::string& path) {
  struct stat st {};
  REQUIRE(::lstat(path.c_str(), &st) == 0);
  return st.st_mode;
}

std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const UsageError& e) {
    return std::string("usage: ") + e.what();
  } catch (const RunFailure& e) {
    return std::string("run: ") + e.what();
  }
  return "no error";
}

/// A defective text and the words its rejection names it by.
struct Defect {
  std::string text, says;
};

/// Each defect's text is rejected by parse(text) with one line that starts with `prefix` and
/// names the defect.
template <class Parse>
void check_defects(const std::vector<Defect>& defects, const std::string& prefix, Parse&& parse) {
  for (const Defect& d : defects) {
    INFO(d.text);
    const std::string m = message_of([&] { parse(d.text); });
    CHECK(m.rfind(prefix, 0) == 0);
    CHECK(m.find(d.says) != std::string::npos);
    CHECK(m.find('\n') == std::string::npos);
  }
}

/// A unix-domain socket bound at `path` (a non-regular file anyone can make).
int bind_socket(const std::string& path) {
  const int s = ::socket(AF_UNIX, SOCK_STREAM, 0);
  REQUIRE(s >= 0);
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  REQUIRE(path.size() < sizeof addr.sun_path);
  std::memcpy(addr.sun_path, path.c_str(), path.size() + 1);
  REQUIRE(::bind(s, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) == 0);
  return s;
}

}  // namespace

TEST_CASE("read_text_file: a regular file up to the limit, one clear error otherwise",
          "[cli][files]") {
  const ScratchDir dir("exoleg_read");
  const std::string ok = dir / "ok.csv";
  write_file_atomically(ok, "t,theta1,theta2\n0,1,2\n");
  CHECK(read_text_file(ok, "--x") == "t,theta1,theta2\n0,1,2\n");
  CHECK(read_text_file(ok, "--x", 22) == "t,theta1,theta2\n0,1,2\n");  // exactly the limit
  CHECK(message_of([&] { (void)read_text_file(ok, "--x", 21); }) ==
        "usage: --x: '" + ok + "' is larger than 21 bytes (the limit of an input)");

  const std::string fifo = dir / "fifo";
  REQUIRE(::mkfifo(fifo.c_str(), 0600) == 0);
  // Refused at once (no writer is waited for): not a regular file, and which kind it is.
  const struct {
    std::string path, kind;
  } cases[] = {
      {"/dev/zero", "a character device"}, {fifo, "a FIFO"}, {dir.path.string(), "a directory"}};
  for (const auto& c : cases) {
    INFO(c.path);
    CHECK(message_of([&] { (void)read_text_file(c.path, "--x"); }) ==
          "usage: --x: '" + c.path + "' is not a regular file (it is " + c.kind + ")");
  }
  CHECK(message_of([&] { (void)read_text_file(dir / "missing", "--x"); }) ==
        "usage: --x: cannot open '" + (dir / "missing") + "': No such file or directory");
  CHECK(size_in_words(kMaxInputFileBytes) == "64 MB");
}

TEST_CASE(
    "exoleg control --reference mirror: devices, FIFOs, directories and huge files are "
    "exit 2 at once",
    "[cli][files]") {
  const ScratchDir dir("exoleg_mirror_in");
  const std::string fifo = dir / "master.fifo";
  REQUIRE(::mkfifo(fifo.c_str(), 0600) == 0);
  // A sparse file one byte over the limit: refused from its size, never read.
  const std::string huge = dir / "huge.csv";
  {
    const int fd = ::open(huge.c_str(), O_WRONLY | O_CREAT, 0644);
    REQUIRE(fd >= 0);
    REQUIRE(::ftruncate(fd, static_cast<off_t>(kMaxInputFileBytes + 1)) == 0);
    ::close(fd);
  }
  const struct {
    std::string file, says;
  } cases[] = {{"/dev/zero", "is not a regular file (it is a character device)"},
               {fifo, "is not a regular file (it is a FIFO)"},
               {dir.path.string(), "is not a regular file (it is a directory)"},
               {huge, "is larger than 64 MB"}};
  for (const auto& c : cases) {
    INFO(c.file);
    const auto start = std::chrono::steady_clock::now();
    const test::CliResult r =
        test::run_cli({"control", "--height", "1.7", "--mass", "70", "--controller", "pd-gravity",
                       "--reference", "mirror:" + c.file});
    CHECK(std::chrono::steady_clock::now() - start < std::chrono::seconds(10));
    CHECK(r.status == 2);
    CHECK(r.out.empty());
    CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
    CHECK(r.err == "exoleg: --reference mirror: '" + c.file + "' " + c.says +
                       (c.says.rfind("is larger", 0) == 0 ? " (the limit of an input)\n" : "\n"));
  }
}

TEST_CASE("CsvReader: the header's columns, the rows with the lines of the file",
          "[cli][files]") {
  CsvReader empty("");
  CHECK_FALSE(empty.read_header());
  // Blank lines (spaces, tabs, CR) are skipped but counted; fields are trimmed of spaces and
  // a trailing CR; an empty field stays a field.
  CsvReader csv(" t , theta1,theta2\r\n0, 1 ,2\n\n \t\r\n3,,5\r\n6\n");
  REQUIRE(csv.read_header());
  CHECK(csv.header() == std::vector<std::string>{"t", "theta1", "theta2"});
  CHECK(csv.column("theta2") == 2);
  CHECK(csv.column("tau1") == -1);
  REQUIRE(csv.next_row());
  CHECK(csv.fields() == std::vector<std::string>{"0", "1", "2"});
  CHECK(csv.line() == 2);
  REQUIRE(csv.next_row());
  CHECK(csv.fields() == std::vector<std::string>{"3", "", "5"});
  CHECK(csv.line() == 5);
  REQUIRE(csv.next_row());
  CHECK(csv.fields() == std::vector<std::string>{"6"});
  CHECK(csv.line() == 6);
  CHECK_FALSE(csv.next_row());
  CHECK(split_csv_line("a,") == std::vector<std::string>{"a", ""});
}

TEST_CASE("CsvReader: every defect of a row begins FILE:LINE:, after the option if any",
          "[cli][files]") {
  CsvReader csv("a,b\n1,2\n\n3\n", "f.csv", "--input");
  REQUIRE(csv.read_header());
  CHECK(csv.where() == "--input: f.csv:1: ");
  REQUIRE(csv.next_row());
  CHECK_NOTHROW(csv.require_header_width());
  REQUIRE(csv.next_row());
  CHECK(csv.where() == "--input: f.csv:4: ");
  CHECK(message_of([&] { csv.require_header_width(); }) ==
        "usage: --input: f.csv:4: expected 2 fields, got 1");
  CHECK(message_of([&] { csv.fail("t must increase"); }) ==
        "usage: --input: f.csv:4: t must increase");
  CHECK(where_in_file("", "s.csv", 12) == "s.csv:12: ");
  // With comments, '#' lines are skipped like blank ones, before the header too; without,
  // a '#' line is a row.
  CsvReader commented("# subjects\n\nh,m\n# a note\n1,2\n", "s.csv", "", true);
  REQUIRE(commented.read_header());
  CHECK(commented.header() == std::vector<std::string>{"h", "m"});
  CHECK(commented.line() == 3);
  REQUIRE(commented.next_row());
  CHECK(commented.fields() == std::vector<std::string>{"1", "2"});
  CHECK(commented.line() == 5);
  CsvReader plain("h,m\n# a note\n");
  REQUIRE(plain.read_header());
  REQUIRE(plain.next_row());
  CHECK(plain.fields() == std::vector<std::string>{"# a note"});
}

TEST_CASE("split_list: the one splitter of comma lists, every item kept as it is",
          "[cli][files]") {
  CHECK(split_list("-1.5708,0,0,0") == std::vector<std::string>{"-1.5708", "0", "0", "0"});
  CHECK(split_list("a,,b") == std::vector<std::string>{"a", "", "b"});
  CHECK(split_list(" a , b") == std::vector<std::string>{" a ", " b"});
  CHECK(split_list("a,") == std::vector<std::string>{"a", ""});
  CHECK(split_list(",") == std::vector<std::string>{"", ""});
  CHECK(split_list("") == std::vector<std::string>{""});
}

TEST_CASE("parse_recording: the mirror's CSV from text, each defect named with its line",
          "[cli][files]") {
  const Recording r = parse_recording("t,theta1,theta2\n0,-1,0.1\n\n1,-1.5,0.2\r\n", "m.csv");
  REQUIRE(r.t.size() == 2);
  CHECK(r.at(0.5)(0) == Approx(-1.25));
  const std::vector<Defect> bad = {
      {"", "'m.csv' is empty"},
      {"a,b\n0,1\n", "needs a header"},
      {"t,theta1,theta2\n0,1,2\n", "fewer than 2 rows"},
      {"t,theta1,theta2\n0,1,2\n0,1,2\n", "m.csv:3: t must increase"},
      {"t,theta1,theta2\n0,1,2\n1,nan,2\n",
       "m.csv:3: column theta1: 'nan' is not a finite number"},
      {"t,theta1,theta2\n0,1,2\n1,2\n", "m.csv:3: too few columns"},
  };
  check_defects(bad, "usage: --reference mirror: ",
                [](const std::string& text) { (void)parse_recording(text, "m.csv"); });
}

TEST_CASE("split_csv_line: every reader's fields, split at commas, trimmed of blanks",
          "[cli][files]") {
  CHECK(split_csv_line("a,,b") == std::vector<std::string>{"a", "", "b"});
  CHECK(split_csv_line(" t ,\ttheta1\t,theta2\r") ==
        std::vector<std::string>{"t", "theta1", "theta2"});
  CHECK(split_csv_line("a,") == std::vector<std::string>{"a", ""});
  CHECK(split_csv_line("") == std::vector<std::string>{""});
  CHECK(split_csv_line(" \t ,x") == std::vector<std::string>{"", "x"});
  CHECK(is_blank_csv_line(" \t\r"));
  CHECK_FALSE(is_blank_csv_line(" ,"));
}

TEST_CASE("parse_animation_run: the animated run from text, each defect named with its line",
          "[cli][files]") {
  // Columns in any order, CRLF, blank lines; the pairs drawn only when whole (tau2 missing).
  const AnimationRun r = parse_animation_run(
      "theta2, t,theta1,ref_theta2,tau1,ref_theta1\r\n0.5,0,-1,0.4,9,-1.1\r\n\r\n"
      "0.6,0.1,-1.2,0.45,8,-1.15\n",
      "run.csv");
  CHECK(r.columns == std::vector<std::string>{"t", "theta1", "theta2", "ref_theta1", "ref_theta2"});
  REQUIRE(r.rows() == 2);
  CHECK(r.values == std::vector<double>{0, -1, 0.5, -1.1, 0.4, 0.1, -1.2, 0.6, -1.15, 0.45});
  const std::vector<Defect> bad = {
      {"", "'r.csv' is empty"},
      {"t,theta1,omega1\n0,1,2\n", "has no column theta2"},
      {"t,theta1,theta2\n\n", "has a header but no data rows"},
      {"t,theta1,theta2\n0,1,2\n0,1,2\n", "r.csv:3: t must increase"},
      {"t,theta1,theta2\n0,1,2\n\n1,inf,2\n",
       "r.csv:4: column theta1: 'inf' is not a finite number"},
      {"t,theta1,theta2,tau1\n0,1,2\n", "r.csv:2: expected 4 fields, got 3"},
      {"t,theta1,theta2\n0,1,2,3\n", "r.csv:2: expected 3 fields, got 4"},
      {"t,theta1,theta2\n0,x,2\n", "r.csv:2: column theta1: 'x' is not a number"},
  };
  check_defects(bad, "usage: --input: ",
                [](const std::string& text) { (void)parse_animation_run(text, "r.csv"); });
}

TEST_CASE("write_output: standard output without a path, the file whole with one",
          "[cli][files]") {
  const ScratchDir dir("exoleg_write_output");
  std::ostringstream out;
  write_output("", "a,b\n1,2\n", out);
  CHECK(out.str() == "a,b\n1,2\n");
  std::ostringstream nothing;
  write_output(dir / "o.csv", "a,b\n1,2\n", nothing);
  CHECK(nothing.str().empty());
  CHECK(test::read_file(dir / "o.csv") == "a,b\n1,2\n");
  CHECK(message_of([&] { write_output(dir.path.string(), "x", nothing, "--out"); })
            .rfind("usage: --out: '" + dir.path.string() + "' exists and is a directory", 0) == 0);
}

TEST_CASE(
    "write_file_atomically: devices and FIFOs are written through, other non-files "
    "refused, links followed, nothing replaced",
    "[cli][files]") {
  const ScratchDir dir("exoleg_outputs");
  // /dev/null is written through and stays a character device (as root, a rename would have
  // replaced it with a regular file).
  write_file_atomically("/dev/null", "discarded\n", "--output");
  CHECK(S_ISCHR(mode_of("/dev/null")));

  // A FIFO: its reader gets the whole content, and it stays a FIFO.
  const std::string fifo = dir / "out.fifo";
  REQUIRE(::mkfifo(fifo.c_str(), 0600) == 0);
  const std::string content(3 << 20, 'q');  // several chunks, more than a pipe holds
  std::string received;
  std::thread reader([&] { received = test::read_file(fifo); });
  write_file_atomically(fifo, content, "--output");
  reader.join();
  CHECK(received == content);
  CHECK(S_ISFIFO(mode_of(fifo)));

  // A symbolic link to a regular file: the target gets the content, the link stays a link.
  const std::string target = dir / "target.csv";
  const std::string link = dir / "link.csv";
  write_file_atomically(target, "old\n");
  fs::create_symlink(target, link);
  write_file_atomically(link, "new\n", "--output");
  CHECK(test::read_file(target) == "new\n");
  CHECK(S_ISLNK(mode_of(link)));

  // Refused with exit 2 (UsageError) and left as they are: a directory, a socket, a dangling
  // link. No temporary file is left next to any of them.
  const std::string sub = dir / "subdir";
  fs::create_directories(sub);
  const std::string sock = dir / "out.sock";
  const int s = bind_socket(sock);
  const std::string dangling = dir / "dangling.csv";
  fs::create_symlink(dir / "nowhere", dangling);
  const struct {
    std::string path, says;
  } refused[] = {{sub, "exists and is a directory, not a regular file; it is not replaced"},
                 {sock, "exists and is a socket, not a regular file; it is not replaced"},
                 {dangling, "is a symbolic link to a missing file; not written"}};
  for (const auto& c : refused) {
    INFO(c.path);
    const mode_t before = mode_of(c.path);
    const std::string m = message_of([&] { write_file_atomically(c.path, "x", "--output"); });
    CHECK(m.rfind("usage: --output: '" + c.path + "' " + c.says, 0) == 0);
    CHECK(mode_of(c.path) == before);
  }
  ::close(s);
  CHECK_FALSE(fs::exists(dir / "nowhere"));
  CHECK(dir.others({"out.fifo", "target.csv", "link.csv", "subdir", "out.sock", "dangling.csv"})
            .empty());

  // check_output_path: the same rule, and devices/FIFOs refused where a file is renamed into
  // place by another program (the figures of `reproduce`).
  CHECK_NOTHROW(check_output_path(dir / "new.png", "--out", false));
  CHECK_NOTHROW(check_output_path(target, "--out", false));
  CHECK_NOTHROW(check_output_path("/dev/null", "--output"));
  CHECK(message_of([&] {
          check_output_path("/dev/null", "--out", false);
        }).rfind("usage: --out: '/dev/null' exists and is a character device", 0) == 0);
  CHECK(message_of([&] {
          check_output_path(sub, "--out");
        }).rfind("usage: --out: '" + sub + "' exists and is a directory", 0) == 0);
}

TEST_CASE(
    "write_file_atomically: SIGINT or SIGTERM while the file is written leaves no "
    "partial file and no temporary file",
    "[cli][files]") {
  const ScratchDir dir("exoleg_interrupt");
  const std::string content(5 << 20, 'z');  // five 1 MB chunks: interrupted after the first
  for (const int sig : {SIGINT, SIGTERM}) {
    for (const bool existing : {false, true}) {
      INFO("signal " << sig << (existing ? ", over an existing file" : ", a new file"));
      const std::string path = dir / "out.csv";
      std::error_code ec;
      fs::remove(path, ec);
      if (existing) write_file_atomically(path, "old\n");
      const pid_t pid = ::fork();
      REQUIRE(pid >= 0);
      if (pid == 0) {  // the child: the signal arrives once part of the content is written
        ::signal(sig, SIG_DFL);
        static int the_signal;
        the_signal = sig;
        cli::detail::after_partial_write = [] { ::raise(the_signal); };
        try {
          write_file_atomically(path, content, "--output");
        } catch (...) {
        }
        ::_exit(0);  // not reached: the signal ends the child
      }
      int status = 0;
      REQUIRE(::waitpid(pid, &status, 0) == pid);
      CHECK(WIFSIGNALED(status));
      CHECK((WIFSIGNALED(status) ? WTERMSIG(status) : 0) == sig);
      if (existing) {
        CHECK(test::read_file(path) == "old\n");  // the old file, whole
      } else {
        CHECK_FALSE(fs::exists(path));
      }
      CHECK(dir.others({"out.csv"}).empty());  // no out.csv.tmp-XXXXXX
    }
  }
}

namespace {

/// Starts `exoleg args...` with the default dispositions of SIGINT and SIGTERM (as from a
/// terminal), stdout and stderr to /dev/null.
pid_t spawn_cli(const std::vector<std::string>& args) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 2, "/dev/null", O_WRONLY, 0);
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  sigset_t defaults;
  sigemptyset(&defaults);
  sigaddset(&defaults, SIGINT);
  sigaddset(&defaults, SIGTERM);
  posix_spawnattr_setsigdefault(&attr, &defaults);
  sigset_t none;
  sigemptyset(&none);
  posix_spawnattr_setsigmask(&attr, &none);
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETSIGDEF | POSIX_SPAWN_SETSIGMASK);
  std::vector<std::string> argv_s{EXOLEG_CLI_PATH};
  argv_s.insert(argv_s.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : argv_s) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = -1;
  if (posix_spawn(&pid, argv[0], &actions, &attr, argv.data(), environ) != 0) pid = -1;
  posix_spawn_file_actions_destroy(&actions);
  posix_spawnattr_destroy(&attr);
  return pid;
}

}  // namespace

TEST_CASE(
    "exoleg control/simulate --output: interrupted at any moment, the file is whole or "
    "absent, never partial, and no temporary file is left",
    "[cli][files][slow]") {
  const ScratchDir dir("exoleg_interrupt_cli");
  const std::string path = dir / "session.csv";
  // Runs of a fraction of a second in Debug: the early signals land in the computation or the
  // start-up, the late ones after the file is complete (the write itself, the short window in
  // between, is hit deterministically by the test above).
  const std::vector<std::vector<std::string>> runs = {
      {"control", "--height", "1.7", "--mass", "70", "--controller", "pd-gravity", "--plant",
       "rk4", "--rate", "1000", "--t-end", "1", "--output", path},
      {"simulate", "--height", "1.7", "--mass", "70", "--integrator", "rk4", "--t-end", "5",
       "--dt-out", "0.001", "--output", path},
  };
  const std::size_t rows[] = {1002, 5002};  // header + every sample
  int whole = 0;
  int absent = 0;
  for (std::size_t k = 0; k < runs.size(); ++k) {
    for (const int sig : {SIGINT, SIGTERM}) {
      for (const int delay_ms : {0, 50, 200, 800, 3000}) {
        INFO(runs[k][0] << ", signal " << sig << " after " << delay_ms << " ms");
        std::error_code ec;
        fs::remove(path, ec);
        const pid_t pid = spawn_cli(runs[k]);
        REQUIRE(pid > 0);
        std::this_thread::sleep_for(std::chrono::milliseconds(delay_ms));
        ::kill(pid, sig);
        int status = 0;
        REQUIRE(::waitpid(pid, &status, 0) == pid);
        // Ended by the signal, or finished before it arrived.
        CHECK((WIFSIGNALED(status) ? WTERMSIG(status) == sig : WEXITSTATUS(status) == 0));
        if (fs::exists(path)) {
          const std::string csv = test::read_file(path);
          CHECK(static_cast<std::size_t>(std::count(csv.begin(), csv.end(), '\n')) == rows[k]);
          CHECK(csv.back() == '\n');
          ++whole;
        } else {
          ++absent;
        }
        CHECK(dir.others({"session.csv"}).empty());
      }
    }
  }
  // Both outcomes occurred: the signals did land mid-run.
  CHECK(absent > 0);
  WARN("interrupted runs: " << absent << " left no file, " << whole << " a whole one");
}

TEST_CASE(
    "StreamedOutput: the pieces appear at the path whole after commit, and nothing (the old "
    "file) without it",
    "[cli][files]") {
  const ScratchDir dir("exoleg_streamed");
  const std::string path = dir / "rows.csv";
  write_file_atomically(path, "old\n");
  {
    StreamedOutput out(path, "--output");
    out.write("a,b\n");
    CHECK(test::read_file(path) == "old\n");  // not yet: the rows are in the temporary file
    CHECK(dir.others({"rows.csv"}).size() == 1);
    out.write(std::string(3 << 20, 'x'));
    // Destroyed without commit (an exception in the run): the temporary file goes.
  }
  CHECK(test::read_file(path) == "old\n");
  CHECK(dir.others({"rows.csv"}).empty());
  {
    StreamedOutput out(path, "--output");
    for (int k = 0; k < 1000; ++k) out.write(std::to_string(k) + "\n");
    out.commit();
  }
  std::string expected;
  for (int k = 0; k < 1000; ++k) expected += std::to_string(k) + "\n";
  CHECK(test::read_file(path) == expected);
  CHECK(dir.others({"rows.csv"}).empty());
  // A character device is written through, never replaced; a directory is refused at once.
  {
    StreamedOutput out("/dev/null", "--output");
    out.write("row\n");
    out.commit();
  }
  CHECK(S_ISCHR(mode_of("/dev/null")));
  CHECK(message_of([&] { StreamedOutput out(dir.path.string(), "--output"); })
            .rfind("usage: --output: '" + dir.path.string() + "' exists and is a directory", 0) ==
        0);
}

TEST_CASE(
    "StreamedOutput: SIGINT or SIGTERM between the pieces leaves no partial file and no "
    "temporary file",
    "[cli][files]") {
  const ScratchDir dir("exoleg_streamed_signal");
  for (const int sig : {SIGINT, SIGTERM}) {
    INFO("signal " << sig);
    const std::string path = dir / "rows.csv";
    const pid_t pid = ::fork();
    REQUIRE(pid >= 0);
    if (pid == 0) {  // the child: the signal arrives after the first piece is written
      ::signal(sig, SIG_DFL);
      static int the_signal;
      the_signal = sig;
      cli::detail::after_partial_write = [] { ::raise(the_signal); };
      try {
        StreamedOutput out(path, "--output");
        for (int k = 0; k < 100; ++k) out.write(std::string(1000, 'r') + "\n");
        out.commit();
      } catch (...) {
      }
      ::_exit(0);  // not reached: the signal ends the child
    }
    int status = 0;
    REQUIRE(::waitpid(pid, &status, 0) == pid);
    CHECK((WIFSIGNALED(status) ? WTERMSIG(status) : 0) == sig);
    CHECK_FALSE(fs::exists(path));
    CHECK(dir.others({}).empty());
  }
}

namespace {

/// Runs `exoleg args...` (stdout, stderr to /dev/null) and returns its peak resident set
/// [kB] (wait4's rusage of that child alone), or -1 if it did not exit with status 0.
long peak_rss_kb(const std::vector<std::string>& args) {
  const pid_t pid = spawn_cli(args);
  if (pid <= 0) return -1;
  int status = 0;
  struct rusage ru {};
  if (::wait4(pid, &status, 0, &ru) != pid) return -1;
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) return -1;
  return ru.ru_maxrss;
}

}  // namespace

TEST_CASE(
    "exoleg control --output: memory stays flat with the session's length (the rows are "
    "streamed to the temporary file), and the file is whole",
    "[cli][files][longrun]") {
  // A proxy for the hour at 1 kHz (3.6e6 rows, about 470 MB of CSV; the library's loop for
  // that many ticks: tests/longrun), which takes minutes in the unoptimized dev build: 12 s
  // and 60 s at 1 kHz, one RK4 step a sample (about 6 s of CPU in the dev build). Both CSVs
  // are larger than the 1 MB the tool buffers (1.3 MB and 6.3 MB); rows kept in memory would
  // make the longer run about 5 MB larger (105 bytes a row), streamed both stay within 3 MB.
  const ScratchDir dir("exoleg_flat_memory");
  const std::string path = dir / "session.csv";
  long rss[2] = {0, 0};
  const char* lengths[2] = {"12", "60"};
  const long rows[2] = {12000, 60000};
  for (int k = 0; k < 2; ++k) {
    INFO(lengths[k] << " s");
    rss[k] = peak_rss_kb({"control", "--height", "1.7", "--mass", "70", "--controller",
                          "pd-gravity", "--plant", "rk4", "--substeps", "1", "--rate", "1000",
                          "--t-end", lengths[k], "--output", path});
    REQUIRE(rss[k] > 0);
    const std::string csv = test::read_file(path);
    CHECK(std::count(csv.begin(), csv.end(), '\n') == rows[k] + 2);  // header, ticks 0..rows
    CHECK(csv.size() > (std::size_t{1} << 20));                     // above the 1 MB buffer
    CHECK(csv.back() == '\n');
    CHECK(dir.others({"session.csv"}).empty());
  }
  INFO("peak RSS " << rss[0] << " kB (12 s), " << rss[1] << " kB (60 s)");
  CHECK(rss[1] - rss[0] < 3 * 1024);
  WARN("exoleg control: peak RSS " << rss[0] << " kB for 12 s, " << rss[1] << " kB for 60 s");
}

#endif  // EXOLEG_CLI_PATH
