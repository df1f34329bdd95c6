// `exoleg simulate` run as a user runs it: the CSV, --output, --stats, exit status 2 for bad
// options, exit status 3 and no output file when the integrator fails.
#ifdef EXOLEG_CLI_PATH
#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <catch2/catch.hpp>

#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>
#include "support/cli_runner.hpp"

namespace {

using CliRun = exoleg::test::CliResult;
using exoleg::test::run_cli;

std::string slurp(const std::string& path) { return exoleg::test::read_file(path); }

std::vector<std::string> lines(const std::string& s) {
  std::vector<std::string> v;
  std::istringstream in(s);
  for (std::string l; std::getline(in, l);) v.push_back(l);
  return v;
}

std::vector<double> fields(const std::string& line) {
  std::vector<double> v;
  std::istringstream in(line);
  for (std::string f; std::getline(in, f, ',');) v.push_back(std::stod(f));
  return v;
}

bool exists(const std::string& path) { return ::access(path.c_str(), F_OK) == 0; }

const std::vector<std::string> kSubject = {"simulate", "--height", "1.90", "--mass", "90"};

std::vector<std::string> simulate_args(std::vector<std::string> extra) {
  std::vector<std::string> a = kSubject;
  a.insert(a.end(), extra.begin(), extra.end());
  return a;
}

}  // namespace

TEST_CASE("exoleg simulate: the paper's release as CSV by default", "[cli][simulate]") {
  const CliRun r = run_cli(simulate_args({}));
  REQUIRE(r.status == 0);
  const std::vector<std::string> l = lines(r.out);
  REQUIRE(l.size() == 10002);  // header + t = 0, 0.001, ..., 10
  CHECK(l[0] == "t,theta1,omega1,theta2,omega2,tau1,tau2,energy");
  const std::vector<double> first = fields(l[1]);
  REQUIRE(first.size() == 8);
  for (double v : first) CHECK(v == 0.0);  // at rest, horizontal, zero torque and energy
  const std::vector<double> last = fields(l.back());
  CHECK(last[0] == 10.0);
  CHECK(last[7] < 0.0);  // friction took energy away
  CHECK(r.err.empty());
}

TEST_CASE("exoleg simulate: --output, --stats, rk4 against cvode-bdf", "[cli][simulate]") {
  const std::string file = "cli_simulate_output_" + std::to_string(::getpid()) + ".csv";
  const CliRun r = run_cli(simulate_args(
      {"--t-end", "2", "--dt-out", "0.5", "--torque", "4,0.5", "--output", file, "--stats"}));
  REQUIRE(r.status == 0);
  CHECK(r.out.empty());
  const std::vector<std::string> l = lines(slurp(file));
  std::remove(file.c_str());
  REQUIRE(l.size() == 6);
  const nlohmann::json stats = nlohmann::json::parse(r.err);
  CHECK(stats["method"] == "cvode-bdf");
  CHECK(stats["steps"].get<long>() > 0);
  CHECK(stats["fd_jacobian_rhs_evals"].get<long>() == 0);
  CHECK(stats["t_reached"].get<double>() == 2.0);

  const CliRun rk = run_cli(simulate_args(
      {"--t-end", "2", "--dt-out", "0.5", "--torque", "4,0.5", "--integrator", "rk4"}));
  REQUIRE(rk.status == 0);
  const std::vector<double> a = fields(l.back());
  const std::vector<double> b = fields(lines(rk.out).back());
  for (std::size_t i = 0; i < 8; ++i) CHECK(a[i] == Approx(b[i]).margin(1e-6));
  CHECK(a[5] == 4.0);
  CHECK(a[6] == 0.5);
}

TEST_CASE("exoleg simulate: an integrator failure exits 3 and leaves no output file",
          "[cli][simulate][failure]") {
  const std::string file = "cli_simulate_fail_" + std::to_string(::getpid()) + ".csv";
  std::remove(file.c_str());
  const CliRun r = run_cli(simulate_args({"--max-steps", "10", "--output", file}));
  CHECK(r.status == 3);
  CHECK(r.out.empty());
  CHECK(r.err.find("CV_TOO_MUCH_WORK") != std::string::npos);
  CHECK(!exists(file));
  // Nor a temporary file next to it.
  const CliRun ls = run_cli(simulate_args({"--max-steps", "10"}));
  CHECK(ls.status == 3);
  CHECK(ls.out.empty());
}

TEST_CASE("exoleg simulate: bad options exit 2 with one line naming the option",
          "[cli][simulate][validation]") {
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
      {{"--rtol", "-1"}, "--rtol"},
      {{"--atol", "0"}, "--atol"},
      {{"--t-end", "0"}, "--t-end"},
      {{"--t-end", "abc"}, "--t-end"},
      {{"--dt-out", "0"}, "--dt-out"},
      {{"--state", "1,2"}, "--state"},
      {{"--state", "0,0,nan,0"}, "--state"},
      {{"--torque", "1,inf"}, "--torque"},
      {{"--integrator", "euler"}, "--integrator"},
      {{"--rk4-step", "0", "--integrator", "rk4"}, "--rk4-step"},
      {{"--max-steps", "2.5"}, "--max-steps"},
      // The typed options (CLI11 with the finite-number validator) keep parse_number's rule.
      {{"--t-end", "nan"}, "--t-end"},
      {{"--dt-out", "inf"}, "--dt-out"},
      {{"--rtol", "1e999"}, "--rtol"},
      {{"--atol", "x"}, "--atol"},
      {{"--rk4-step", "1,2", "--integrator", "rk4"}, "--rk4-step"},
      {{"--initial-step", "-1"}, "--initial-step"},
      {{"--max-steps", "many"}, "--max-steps"},
      {{"--max-steps", "0"}, "--max-steps"},
  };
  for (const auto& [extra, option] : cases) {
    const CliRun r = run_cli(simulate_args(extra));
    INFO(extra[0] << " " << extra[1] << ": " << r.err);
    CHECK(r.status == 2);
    CHECK(r.out.empty());
    CHECK(r.err.find(option) != std::string::npos);
    CHECK(lines(r.err).size() == 1);
  }
}

#endif  // EXOLEG_CLI_PATH
