// `exoleg simulate --integrator dopri5|dop853|taylor` and `exoleg batch` run as a user runs
// them: the same motion as CVODE, exit status 3 with the flag and the time reached when the
// integrator stops early, one summary row per subject, the same rows for any --threads, exit
// status 2 with FILE:LINE for a bad subjects file.
#ifdef EXOLEG_CLI_PATH
#include <unistd.h>

#include <catch2/catch.hpp>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "support/cli_runner.hpp"

namespace {

using exoleg::test::CliResult;
using exoleg::test::run_cli;

std::vector<std::string> lines(const std::string& s) {
  std::vector<std::string> v;
  std::istringstream in(s);
  for (std::string l; std::getline(in, l);) v.push_back(l);
  return v;
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> v;
  std::istringstream in(line);
  for (std::string f; std::getline(in, f, ',');) v.push_back(f);
  return v;
}

std::string write_temp(const std::string& name, const std::string& text) {
  const std::string path = "cli_batch_" + std::to_string(::getpid()) + "_" + name;
  std::ofstream(path) << text;
  return path;
}

}  // namespace

TEST_CASE("exoleg simulate --integrator dopri5/dop853: the release, and failures exit 3",
          "[cli][simulate][dopri]") {
  const std::vector<std::string> base = {"simulate", "--height", "1.90", "--mass",
                                         "90",       "--dt-out", "1",    "--rtol",
                                         "1e-10",    "--atol",   "1e-10"};
  std::vector<std::string> results;
  for (const char* name : {"dopri5", "dop853", "taylor", "rk4"}) {
    std::vector<std::string> a = base;
    a.insert(a.end(), {"--integrator", name, "--rk4-step", "0.0005"});
    const CliResult r = run_cli(a);
    REQUIRE(r.status == 0);
    const std::vector<std::string> l = lines(r.out);
    REQUIRE(l.size() == 12);
    results.push_back(l.back());
  }
  for (int i = 0; i < 3; ++i) {
    const std::vector<std::string> a = split(results[static_cast<std::size_t>(i)]);
    const std::vector<std::string> rk = split(results[3]);
    for (std::size_t j = 1; j < 5; ++j)
      CHECK(std::stod(a[j]) == Approx(std::stod(rk[j])).margin(1e-6));
  }
  std::vector<std::string> a = base;
  a.insert(a.end(), {"--integrator", "dopri5", "--max-steps", "10"});
  CliResult r = run_cli(a);
  CHECK(r.status == 3);
  CHECK(r.out.empty());
  CHECK(r.err.find("dopri5 failed: DOPRI5_TOO_MUCH_WORK at t = ") != std::string::npos);
  a = base;
  a.insert(a.end(), {"--integrator", "dop853", "--min-step", "0.05", "--initial-step", "0.06"});
  r = run_cli(a);
  CHECK(r.status == 3);
  CHECK(r.err.find("DOP853_STEP_TOO_SMALL at t = ") != std::string::npos);
  a = base;
  a.insert(a.end(), {"--integrator", "dop853", "--min-step", "-1"});
  r = run_cli(a);
  CHECK(r.status == 2);
  CHECK(r.err.find("--min-step") != std::string::npos);
  a = base;
  a.insert(a.end(), {"--integrator", "taylor", "--max-steps", "10"});
  r = run_cli(a);
  CHECK(r.status == 3);
  CHECK(r.out.empty());
  CHECK(r.err.find("taylor failed: TAYLOR_TOO_MUCH_WORK at t = ") != std::string::npos);
  a = base;
  a.insert(a.end(), {"--integrator", "taylor", "--taylor-order", "40"});
  r = run_cli(a);
  CHECK(r.status == 2);
  CHECK(r.err.find("--taylor-order") != std::string::npos);
  CHECK(r.err.find("[4, 30]") != std::string::npos);
}

TEST_CASE("exoleg batch: one row per subject, identical for 1 and 3 threads", "[cli][batch]") {
  const std::string file =
      write_temp("subjects.csv",
                 "height,mass,theta1,tau2\n1.9,90,0,0\n# a comment\n\n1.6,55,-0.5,0.2\n"
                 "1.75,70,0.3,0\n2.0,110,0,-1\n");
  const std::vector<std::string> a = {"batch", "--subjects", file, "--t-end", "2"};
  std::vector<std::string> one = a;
  one.insert(one.end(), {"--threads", "1"});
  std::vector<std::string> three = a;
  three.insert(three.end(), {"--threads", "3"});
  const CliResult r1 = run_cli(one);
  const CliResult r3 = run_cli(three);
  REQUIRE(r1.status == 0);
  REQUIRE(r3.status == 0);
  CHECK(r1.out == r3.out);
  // The Taylor series: the same rows for any --threads, and the same motion as DOP853's.
  std::vector<std::string> taylor1 = one;
  taylor1.insert(taylor1.end(), {"--integrator", "taylor"});
  std::vector<std::string> taylor3 = three;
  taylor3.insert(taylor3.end(), {"--integrator", "taylor"});
  const CliResult t1 = run_cli(taylor1);
  const CliResult t3 = run_cli(taylor3);
  REQUIRE(t1.status == 0);
  CHECK(t1.out == t3.out);
  const std::vector<std::string> trow = split(lines(t1.out)[2]);
  const std::vector<std::string> drow = split(lines(r1.out)[2]);
  for (std::size_t j = 9; j < 13; ++j) {
    CHECK(std::stod(trow[j]) == Approx(std::stod(drow[j])).margin(1e-6));
  }
  const std::vector<std::string> l = lines(r1.out);
  REQUIRE(l.size() == 5);
  CHECK(l[0].rfind("row,height,mass,t_reached,theta1_min", 0) == 0);
  const std::vector<std::string> row = split(l[2]);
  CHECK(row[0] == "2");
  CHECK(row[1] == "1.6");
  CHECK(row[3] == "2");
  CHECK(std::stod(row[5]) >= -0.5);  // theta1_max >= the start
  // The row equals exoleg simulate's last sample for that subject.
  const CliResult s =
      run_cli({"simulate", "--height", "1.6", "--mass", "55", "--state", "-0.5,0,0,0", "--torque",
               "0,0.2", "--t-end", "2", "--dt-out", "2", "--integrator", "dop853"});
  REQUIRE(s.status == 0);
  const std::vector<std::string> last = split(lines(s.out).back());
  for (std::size_t j = 0; j < 4; ++j) {
    CHECK(std::stod(row[9 + j]) == Approx(std::stod(last[1 + j])).margin(1e-12));
  }
  // RK4: the subjects in SIMD lanes (simulate_batch's RK4 path), the same rows for any
  // --threads, and each row exoleg simulate --integrator rk4's last sample to rounding.
  std::vector<std::string> rk1 = one;
  rk1.insert(rk1.end(), {"--integrator", "rk4", "--rk4-step", "0.0078125"});
  std::vector<std::string> rk3 = three;
  rk3.insert(rk3.end(), {"--integrator", "rk4", "--rk4-step", "0.0078125"});
  const CliResult k1 = run_cli(rk1);
  const CliResult k3 = run_cli(rk3);
  REQUIRE(k1.status == 0);
  CHECK(k1.out == k3.out);
  const CliResult ks = run_cli({"simulate", "--height", "1.6", "--mass", "55", "--state",
                                "-0.5,0,0,0", "--torque", "0,0.2", "--t-end", "2", "--dt-out", "2",
                                "--integrator", "rk4", "--rk4-step", "0.0078125"});
  REQUIRE(ks.status == 0);
  const std::vector<std::string> krow = split(lines(k1.out)[2]);
  const std::vector<std::string> klast = split(lines(ks.out).back());
  for (std::size_t j = 0; j < 4; ++j) {
    CHECK(std::stod(krow[9 + j]) == Approx(std::stod(klast[1 + j])).margin(1e-9));
    // ... and within RK4's error of DOP853's motion.
    CHECK(std::stod(krow[9 + j]) == Approx(std::stod(drow[9 + j])).margin(1e-5));
  }
  std::remove(file.c_str());
}

TEST_CASE("exoleg batch: bad subjects files exit 2 naming the file and line", "[cli][batch]") {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"height,mass\n1.9,abc\n", ":2: column mass: 'abc' is not a number"},
      {"height,mass\n3.9,80\n", ":2: height = 3.9 m is out of range"},
      {"height,weight\n1.9,80\n", ":1: unknown column 'weight'"},
      {"height\n1.9\n", ":1: the header must name the columns height and mass"},
      {"height,mass\n1.9,80,3\n", ":2: expected 2 fields, got 3"},
      {"height,mass\n", "no header line or no subject rows"},
  };
  int k = 0;
  for (const auto& [text, message] : cases) {
    const std::string file = write_temp("bad" + std::to_string(k++) + ".csv", text);
    const CliResult r = run_cli({"batch", "--subjects", file});
    INFO(text);
    CHECK(r.status == 2);
    CHECK(r.out.empty());
    CHECK(r.err.find(message) != std::string::npos);
    // A defect of a line: "--subjects: FILE:LINE: ..." (the CSV reader's one format).
    if (message[0] == ':') CHECK(r.err.rfind("exoleg: --subjects: " + file + message, 0) == 0);
    std::remove(file.c_str());
  }
  const CliResult missing = run_cli({"batch", "--subjects", "/nonexistent/subjects.csv"});
  CHECK(missing.status == 2);
  CHECK(missing.err.find("--subjects: cannot open '/nonexistent/subjects.csv'") !=
        std::string::npos);
  const std::string file = write_temp("fail.csv", "height,mass\n1.9,90\n");
  const CliResult fail = run_cli({"batch", "--subjects", file, "--max-steps", "5"});
  CHECK(fail.status == 3);
  CHECK(fail.out.empty());  // as for simulate: a failed run writes nothing
  CHECK(fail.err.find("1 of 1 simulations failed; first: subject 1: DOP853_TOO_MUCH_WORK") !=
        std::string::npos);
  std::remove(file.c_str());
}

TEST_CASE("exoleg batch --links 3: each row is exoleg simulate --links 3's end state",
          "[cli][batch][three_link]") {
  const std::string file = write_temp(
      "subjects3.csv", "height,mass,theta1,theta3,tau1\n1.75,75,-1.2,0.2,5\n1.6,55,-1.5,0,0\n");
  const std::vector<std::string> a = {"batch",   "--links", "3",       "--subjects", file,
                                      "--t-end", "1",       "--state", "-1.57,0,0.3,0,0,0"};
  std::vector<std::string> one = a;
  one.insert(one.end(), {"--threads", "1"});
  std::vector<std::string> two = a;
  two.insert(two.end(), {"--threads", "2"});
  const CliResult r1 = run_cli(one);
  const CliResult r2 = run_cli(two);
  REQUIRE(r1.status == 0);
  CHECK(r1.out == r2.out);
  const std::vector<std::string> l = lines(r1.out);
  REQUIRE(l.size() == 3);
  CHECK(l[0] ==
        "row,height,mass,t_reached,theta1_min,theta1_max,theta2_min,theta2_max,theta3_min,"
        "theta3_max,peak_speed,theta1_end,omega1_end,theta2_end,omega2_end,theta3_end,"
        "omega3_end,energy_start,energy_end,steps,rejected_steps,rhs_evals");
  const std::vector<std::string> row = split(l[1]);
  REQUIRE(row.size() == 22);
  // Row 1: theta1 and theta3 from the file, theta2 = 0.3 from --state, tau1 = 5 from the file.
  const CliResult s = run_cli({"simulate", "--links", "3", "--height", "1.75", "--mass", "75",
                               "--state", "-1.2,0,0.3,0,0.2,0", "--torque", "5,0,0", "--t-end",
                               "1", "--dt-out", "1", "--integrator", "dop853"});
  REQUIRE(s.status == 0);
  const std::vector<std::string> last = split(lines(s.out).back());
  for (std::size_t j = 0; j < 6; ++j) {
    CHECK(std::stod(row[11 + j]) == Approx(std::stod(last[1 + j])).margin(1e-12));
  }
  CHECK(std::stod(row[4]) <= -1.2);  // theta1_min at most the start
  // RK4: the 3-link subjects in SIMD lanes, the same rows for any --threads, and row 1 exoleg
  // simulate --links 3 --integrator rk4's last sample to rounding (and near DOP853's).
  std::vector<std::string> rk1 = one;
  rk1.insert(rk1.end(), {"--integrator", "rk4", "--rk4-step", "0.001"});
  std::vector<std::string> rk2 = two;
  rk2.insert(rk2.end(), {"--integrator", "rk4", "--rk4-step", "0.001"});
  const CliResult k1 = run_cli(rk1);
  const CliResult k2 = run_cli(rk2);
  REQUIRE(k1.status == 0);
  CHECK(k1.out == k2.out);
  const CliResult ks =
      run_cli({"simulate", "--links", "3", "--height", "1.75", "--mass", "75", "--state",
               "-1.2,0,0.3,0,0.2,0", "--torque", "5,0,0", "--t-end", "1", "--dt-out", "1",
               "--integrator", "rk4", "--rk4-step", "0.001"});
  REQUIRE(ks.status == 0);
  const std::vector<std::string> krow = split(lines(k1.out)[1]);
  const std::vector<std::string> klast = split(lines(ks.out).back());
  for (std::size_t j = 0; j < 6; ++j) {
    CHECK(std::stod(krow[11 + j]) == Approx(std::stod(klast[1 + j])).margin(1e-9));
    CHECK(std::stod(krow[11 + j]) == Approx(std::stod(row[11 + j])).margin(1e-5));
  }
  // A 3-link column in a 2-link batch, a 2-entry --state with --links 3, taylor: exit 2.
  const CliResult col = run_cli({"batch", "--subjects", file});
  CHECK(col.status == 2);
  CHECK(col.err.find("unknown column 'theta3'") != std::string::npos);
  CHECK(col.err.find("with --links 3") != std::string::npos);
  const CliResult state = run_cli({"batch", "--links", "3", "--subjects", file, "--state",
                                   "0,0,0,0"});
  CHECK(state.status == 2);
  CHECK(state.err.find("--state") != std::string::npos);
  CHECK(state.err.find("theta3") != std::string::npos);
  const CliResult friction = run_cli({"batch", "--links", "3", "--subjects", file,
                                      "--friction", "0.1,0.1"});
  CHECK(friction.status == 2);
  CHECK(friction.err.find("--friction") != std::string::npos);
  const CliResult taylor = run_cli({"batch", "--links", "3", "--subjects", file,
                                    "--integrator", "taylor"});
  CHECK(taylor.status == 2);
  CHECK(taylor.err.find("taylor") != std::string::npos);
  std::remove(file.c_str());
}
#endif
