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
#include "exoleg/ident/regressor.hpp"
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
       {"links", "parameters", "std_errors", "condition_number", "samples", "rms_residual",
        "prior", "subject"}) {
    CHECK(j.contains(key));
  }
  CHECK(j.size() == 8);
  CHECK(j["links"] == 2);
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

TEST_CASE("exoleg identify --links 3: a gait session on another leg gives that leg's parameters",
          "[cli][identify]") {
  const std::string log = tmp("gait3.csv"), png = tmp("fit3.png");
  // The plant: a 1.90 m, 90 kg leg with other friction, believed to be 1.75 m, 70 kg, walked
  // through ten strides of the gait reference by PD + gravity.
  const Run c = run_cli({"control", "--links", "3", "--height", "1.75", "--mass", "70",
                         "--torque-limit", "300,200,100", "--controller", "pd-gravity",
                         "--reference", "gait:period=1.1", "--plant-height", "1.90",
                         "--plant-mass", "90", "--friction", "0.5,0.4,0.2", "--t-end", "11",
                         "--output", log});
  REQUIRE(c.status == 0);
  const Run r = run_cli({"identify", "--links", "3", "--input", log, "--height", "1.75", "--mass",
                         "70", "--json", "--plot", png});
  INFO(r.err);
  REQUIRE(r.status == 0);
  const nlohmann::json j = nlohmann::json::parse(r.out);
  CHECK(j["links"] == 3);
  CHECK(j["rms_residual"].size() == 3);
  CHECK(j["parameters"].size() == 12);
  CHECK(j["prior"].size() == 12);
  exoleg::ThreeLinkOptions<double> o;
  o.friction = Eigen::Vector3d(0.5, 0.4, 0.2);
  const exoleg::ThreeLinkCoefficients<double> truth =
      exoleg::coefficients(exoleg::make_leg_chain3_unchecked(exoleg::Subject<double>{1.90, 90}, o));
  const exoleg::ident::ParameterVector<double, 12> want =
      exoleg::ident::parameter_vector<double>(truth);
  exoleg::ident::ParameterVector<double, 12> got;
  for (int i = 0; i < 12; ++i) {
    const char* name = exoleg::ident::kParameterNames3[i];
    got(i) = j["parameters"][name].get<double>();
    INFO(name << " " << got(i) << " truth " << want(i));
    // Inertias and gravity terms within 1 %; the friction, which the held torque of each tick
    // and the plant's substeps blur, within 15 %.
    CHECK(std::abs(got(i) - want(i)) < (i < 9 ? 0.01 : 0.15) * std::abs(want(i)));
    CHECK(j["std_errors"][name].get<double>() > 0);
  }
  // The identified leg's mass matrix and gravity torques across a stride's poses: the plant's
  // within 1 % of their largest norm over those poses.
  const exoleg::ThreeLinkCoefficients<double> est = exoleg::ident::three_link_coefficients(got);
  double dm = 0, dg = 0, m_scale = 0, g_scale = 0;
  for (const Eigen::Vector3d& q : {Eigen::Vector3d(-1.2, -0.9, 0.2), Eigen::Vector3d(-2.2, 0, -0.3),
                                  Eigen::Vector3d(-1.6, -1.1, 0.4)}) {
    const Eigen::Matrix3d M = exoleg::mass_matrix(truth, q);
    const Eigen::Vector3d G = exoleg::gravity(truth, q);
    dm = std::max(dm, (exoleg::mass_matrix(est, q) - M).norm());
    dg = std::max(dg, (exoleg::gravity(est, q) - G).norm());
    m_scale = std::max(m_scale, M.norm());
    g_scale = std::max(g_scale, G.norm());
  }
  CHECK(dm < 0.01 * m_scale);
  CHECK(dg < 0.01 * g_scale);
  CHECK(exoleg::test::read_file(png).substr(1, 3) == "PNG");
  // The table names the three joints' residuals and the 3-link parameters.
  const Run table = run_cli({"identify", "--links", "3", "--input", log, "--coulomb"});
  REQUIRE(table.status == 0);
  CHECK(table.out.find("hip") != std::string::npos);
  CHECK(table.out.find("h23") != std::string::npos);
  CHECK(table.out.find("fc3") != std::string::npos);
  // A 2-link log has no theta3: named, with the columns a 3-link log needs.
  const Run two = run_cli({"identify", "--links", "3", "--input", log + ".missing"});
  CHECK(two.status == 2);
  std::string only2 = "t,theta1,theta2,tau1,tau2\n0,1,2,3,4\n";
  std::ofstream(log) << only2;
  const Run bad = run_cli({"identify", "--links", "3", "--input", log});
  CHECK(bad.status == 2);
  CHECK(bad.out.empty());
  CHECK(bad.err.find("has no column 'theta3' (the header must name t, theta1, theta2, theta3, "
                     "tau1, tau2, tau3; omega1, omega2, omega3 optional)") != std::string::npos);
  const Run links = run_cli({"identify", "--links", "4", "--input", log});
  CHECK(links.status == 2);
  CHECK(links.err.find("--links") != std::string::npos);
  for (const std::string& f : {log, png}) std::remove(f.c_str());
}

TEST_CASE("exoleg excite --links 3, control --links 3 on the mirrored trajectory, identify",
          "[cli][identify]") {
  const std::string traj = tmp("traj3.csv"), log = tmp("session3.csv");
  const Run e = run_cli({"excite", "--links", "3", "--height", "1.75", "--mass", "70",
                         "--torque-limit", "200,150,100", "--duration", "20", "--harmonics", "3",
                         "--output", traj});
  REQUIRE(e.status == 0);
  CHECK(e.out.find("condition number") != std::string::npos);
  CHECK(exoleg::test::read_file(traj).rfind("t,theta1,theta2,theta3\n", 0) == 0);
  // The plant: a 1.90 m, 90 kg leg with other friction, believed to be 1.75 m, 70 kg.
  const Run c = run_cli({"control", "--links", "3", "--height", "1.75", "--mass", "70",
                         "--torque-limit", "200,150,100", "--controller", "pd-gravity",
                         "--reference", "mirror:" + traj + ",cutoff=20", "--plant-height", "1.90",
                         "--plant-mass", "90", "--friction", "0.5,0.4,0.2", "--t-end", "20",
                         "--output", log});
  INFO(c.err);
  REQUIRE(c.status == 0);
  CHECK(c.err.find("faults: none") != std::string::npos);
  CHECK(c.err.find("clipped reference ticks 0") != std::string::npos);
  const Run r = run_cli({"identify", "--links", "3", "--input", log, "--height", "1.75", "--mass",
                         "70", "--json"});
  REQUIRE(r.status == 0);
  const nlohmann::json j = nlohmann::json::parse(r.out);
  exoleg::ThreeLinkOptions<double> o;
  o.friction = Eigen::Vector3d(0.5, 0.4, 0.2);
  const exoleg::ident::ParameterVector<double, 12> want = exoleg::ident::parameter_vector<double>(
      exoleg::coefficients(exoleg::make_leg_chain3_unchecked(exoleg::Subject<double>{1.90, 90}, o)));
  for (int i = 0; i < 12; ++i) {
    const char* name = exoleg::ident::kParameterNames3[i];
    const double got = j["parameters"][name].get<double>();
    INFO(name << " " << got << " truth " << want(i));
    // The designed excitation identifies the inertias and gravity terms within 1 % (the
    // largest 0.4 %, h3), the friction within 5 %.
    CHECK(std::abs(got - want(i)) < (i < 9 ? 0.01 : 0.05) * std::abs(want(i)));
  }
  // The mirror's file is the 3-link one: a 2-link trajectory is refused naming its columns.
  const Run two = run_cli({"excite", "--height", "1.75", "--mass", "70", "--duration", "5",
                           "--harmonics", "2", "--output", traj});
  REQUIRE(two.status == 0);
  const Run bad = run_cli({"control", "--links", "3", "--height", "1.75", "--mass", "70",
                           "--controller", "pd-gravity", "--reference", "mirror:" + traj,
                           "--t-end", "1"});
  CHECK(bad.status == 2);
  CHECK(bad.out.empty());
  CHECK(bad.err.find("needs a header with columns t,theta1,theta2,theta3") != std::string::npos);
  const Run key = run_cli({"control", "--links", "3", "--height", "1.75", "--mass", "70",
                           "--controller", "pd-gravity", "--reference",
                           "mirror:" + traj + ",knee-scale=20", "--t-end", "1"});
  CHECK(key.status == 2);
  CHECK(key.err.find("knee-scale = 20 is out of range") != std::string::npos);
  for (const std::string& f : {traj, log}) std::remove(f.c_str());
}
