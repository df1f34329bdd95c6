// exoleg excite and exoleg identify end to end through the tool: excite -> control (the
// designed trajectory as a mirror: reference, on a plant leg other than the predicted one) ->
// identify; the JSON keys of the issue; bad logs exit 2 with one line and nothing on stdout.
#include <unistd.h>

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "exoleg/exoleg.hpp"
#include "support/cli_runner.hpp"

namespace {

using Run = exoleg::test::CliResult;
using exoleg::test::run_cli;

std::string tmp(const std::string& name) {
  return "exoleg_ident_" + std::to_string(getpid()) + "_" + name;
}

void write(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

}  // namespace

TEST_CASE("exoleg identify: excite, a controlled session on another leg, identify",
          "[cli][identify]") {
  const std::string traj = tmp("traj.csv"), log = tmp("session.csv"), png = tmp("fit.png");
  const Run e = run_cli({"excite", "--height", "1.75", "--mass", "70", "--duration", "10",
                         "--harmonics", "3", "--output", traj});
  REQUIRE(e.status == 0);
  // The plant: a 1.90 m, 90 kg leg with other friction, believed to be 1.75 m, 70 kg.
  const Run c =
      run_cli({"control", "--height", "1.75", "--mass", "70", "--controller", "pd-gravity",
               "--reference", "mirror:" + traj + ",cutoff=20", "--plant-height", "1.90",
               "--plant-mass", "90", "--friction", "0.5,0.2", "--t-end", "10", "--output", log});
  REQUIRE(c.status == 0);
  const Run r = run_cli({"identify", "--input", log, "--height", "1.75", "--mass", "70", "--cutoff",
                         "5", "--json", "--plot", png});
  INFO(r.err);
  REQUIRE(r.status == 0);
  const nlohmann::json j = nlohmann::json::parse(r.out);
  for (const char* key :
       {"parameters", "std_errors", "condition_number", "samples", "rms_residual", "prior",
        "subject"}) {
    CHECK(j.contains(key));
  }
  CHECK(j.size() == 7);
  const exoleg::DynamicsCoefficients<double> truth =
      exoleg::coefficients(exoleg::make_leg_model(exoleg::Subject<double>{1.90, 90.0}, [] {
        exoleg::ModelOptions<double> o;
        o.friction_knee = 0.5;
        o.friction_ankle = 0.2;
        return o;
      }()));
  const exoleg::BaseParameters<double> t = exoleg::base_parameters(truth);
  const double want[7] = {t.k1, t.k4, t.k5, t.g1, t.g2, t.b1, t.b2};
  const char* names[7] = {"k1", "k4", "k5", "g1", "g2", "b1", "b2"};
  for (int i = 0; i < 7; ++i) {
    const double got = j["parameters"][names[i]].get<double>();
    INFO(names[i] << " " << got << " truth " << want[i]);
    // The identified leg is the plant (within 3 % from this short 10 s, 3-harmonic session;
    // the 1 % of the issue is the 20 s end-to-end test of tests/ident).
    CHECK(std::abs(got - want[i]) < 0.03 * std::abs(want[i]));
    CHECK(j["std_errors"][names[i]].get<double>() > 0);
  }
  CHECK(j["rms_residual"].size() == 2);
  CHECK(exoleg::test::read_file(png).substr(1, 3) == "PNG");
  // The table without --json sets prior, estimate and standard error side by side.
  const Run table = run_cli({"identify", "--input", log, "--height", "1.75", "--mass", "70",
                             "--cutoff", "5", "--coulomb"});
  REQUIRE(table.status == 0);
  CHECK(table.out.find("prior") != std::string::npos);
  CHECK(table.out.find("fc2") != std::string::npos);
  for (const std::string& f : {traj, log, png}) std::remove(f.c_str());
}

TEST_CASE("exoleg identify: bad logs exit 2 with one line", "[cli][identify]") {
  const std::string path = tmp("bad.csv");
  auto expect_bad = [&](const std::string& csv, const std::string& words) {
    write(path, csv);
    const Run r = run_cli({"identify", "--input", path});
    INFO(csv.substr(0, 80) << " -> " << r.err);
    CHECK(r.status == 2);
    CHECK(r.out.empty());
    CHECK(r.err.find(words) != std::string::npos);
    CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
  };
  std::string good = "t,theta1,theta2,tau1,tau2\n";
  for (int i = 0; i < 2000; ++i) {
    const double t = i * 0.001;
    good += std::to_string(t) + "," + std::to_string(-1.5 + 0.3 * std::sin(3 * t)) + "," +
            std::to_string(1.5 + 0.2 * std::sin(5 * t)) + ",1,0.5\n";
  }
  expect_bad("t,theta1,tau1,tau2\n0,1,2,3\n", "no column 'theta2'");
  expect_bad("t,theta1,theta2,tau1,tau2\n0,1,2,3,4\n0.001,1,2,3,4\n", "too few samples");
  std::string back = good;
  back.replace(back.find("\n0.005"), 6, "\n0.003");
  expect_bad(back, "--input: " + path + ":7: t must increase");  // sample 5; line 1 is the header
  // Blank lines are skipped and counted: the message names the file's line, not the sample's.
  std::string blank = back;
  blank.insert(blank.find('\n') + 1, "\n  \n");
  expect_bad(blank, "--input: " + path + ":9: t must increase");
  // Sample 10 logged 0.5 ms late: the interval before it is 1.5 times the mean (the library's
  // Errc::bad_row, field "dt", index 10: line 12).
  std::string late = good;
  late.replace(late.find("\n0.010000,"), 10, "\n0.010500,");
  expect_bad(late, "--input: " + path + ":12: the sampling interval is not uniform");
  std::string nan = good;
  nan.replace(nan.find(",1,0.5\n"), 7, ",nan,0.5\n");
  expect_bad(nan, "--input: " + path + ":2: column tau1: 'nan' is not a finite number");
  std::string still = "t,theta1,theta2,tau1,tau2\n";
  for (int i = 0; i < 2000; ++i) still += std::to_string(i * 0.001) + ",-1.5,1.5,0,0\n";
  expect_bad(still, "does not move");
  // Only the ankle moves: the knee's inertia and friction are not excited (condition number).
  std::string ankle = "t,theta1,theta2,tau1,tau2\n";
  for (int i = 0; i < 2000; ++i) {
    const double t = i * 0.001;
    ankle +=
        std::to_string(t) + ",-1.5," + std::to_string(1.5 + 0.2 * std::sin(5 * t)) + ",1,0.5\n";
  }
  expect_bad(ankle, "does not excite every parameter");
  // A cut-off of 5 Hz decimates the 1 kHz log to one sample in 100: too few equations left
  // (the library's Errc::decimated).
  write(path, good);
  const Run coarse = run_cli({"identify", "--input", path, "--cutoff", "5"});
  CHECK(coarse.status == 2);
  CHECK(coarse.err.find("after filtering and decimation; at least 35 are needed") !=
        std::string::npos);
  const Run dir = run_cli({"identify", "--input", "."});
  CHECK(dir.status == 2);
  CHECK(dir.err.find("not a regular file") != std::string::npos);
  std::remove(path.c_str());
}
