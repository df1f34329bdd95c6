// `--coefficients FILE` (issue 14, item 3): the JSON of `exoleg identify --json` used instead of
// the anthropometric model; the dynamics the tool then reports are those of the identified
// coefficients (compared with the library computed from the same file's numbers), and bad
// files exit 2 with one line.
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <catch2/catch.hpp>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "exoleg/exoleg.hpp"
#include "support/cli_runner.hpp"

namespace {

using Run = exoleg::test::CliResult;
using exoleg::test::run_cli;

std::string tmp(const std::string& name) {
  return "exoleg_coef_" + std::to_string(getpid()) + "_" + name;
}

void write(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

}  // namespace

TEST_CASE(
    "exoleg eval --coefficients: identify on a log, then eval gives the identified leg's dynamics",
    "[cli][identify]") {
  using namespace exoleg;
  const std::string traj = tmp("traj.csv"), log = tmp("session.csv"), coef = tmp("coef.json");
  REQUIRE(run_cli({"excite", "--height", "1.75", "--mass", "70", "--duration", "10", "--harmonics",
                   "3", "--output", traj})
              .status == 0);
  REQUIRE(run_cli({"control", "--height", "1.75", "--mass", "70", "--controller", "pd-gravity",
                   "--reference", "mirror:" + traj + ",cutoff=20", "--plant-height", "1.90",
                   "--plant-mass", "90", "--friction", "0.5,0.2", "--t-end", "10", "--output", log})
              .status == 0);
  const Run id = run_cli(
      {"identify", "--input", log, "--height", "1.75", "--mass", "70", "--cutoff", "5", "--json"});
  INFO(id.err);
  REQUIRE(id.status == 0);
  write(coef, id.out);
  // identify wrote the subject of its prior, on which --coefficients realizes the leg.
  const nlohmann::json subject = nlohmann::json::parse(id.out)["subject"];
  CHECK(subject["height"].get<double>() == 1.75);
  CHECK(subject["mass"].get<double>() == 70);
  // The session ran on a heavier leg (1.90 m, 90 kg) than the prior's: on the prior's masses no
  // leg has the identified k1 (the shank's inertia would be negative), so the realization takes
  // other masses (try_realize); on the masses of the leg that was logged it keeps those. The
  // dynamics are the coefficients' either way: both simulations agree.
  const Run on_prior = run_cli({"simulate", "--coefficients", coef, "--t-end", "0.1"});
  INFO(on_prior.err);
  REQUIRE(on_prior.status == 0);
  const Run sim = run_cli(
      {"simulate", "--coefficients", coef, "--height", "1.90", "--mass", "90", "--t-end", "0.1"});
  INFO(sim.err);
  REQUIRE(sim.status == 0);
  auto numbers = [](const std::string& csv) {  // every field after the header line
    std::string body = csv.substr(csv.find('\n') + 1);
    std::replace(body.begin(), body.end(), '\n', ',');
    std::vector<double> v;
    std::istringstream in(body);
    for (std::string field; std::getline(in, field, ',');) {
      if (!field.empty()) v.push_back(std::stod(field));
    }
    return v;
  };
  const std::vector<double> chosen = numbers(on_prior.out), logged = numbers(sim.out);
  REQUIRE(chosen.size() == logged.size());
  REQUIRE(chosen.size() > 100);
  double largest = 0;
  for (std::size_t i = 0; i < chosen.size(); ++i) {
    largest = std::max(largest, std::abs(chosen[i] - logged[i]));
  }
  CHECK(largest < 1e-9);
  const nlohmann::json p = nlohmann::json::parse(id.out)["parameters"];
  const BaseParameters<double> b{p["k1"], p["k4"], p["k5"], p["g1"], p["g2"], p["b1"], p["b2"]};
  const Result<DynamicsCoefficients<double>> k = try_make_coefficients(b);
  REQUIRE(k.ok());

  const Eigen::Vector2d q(-1.2, 1.4), qd(0.3, -0.5), tau(2.0, 0.5);
  const Run e = run_cli({"eval", "--coefficients", coef, "--state", "-1.2,0.3,1.4,-0.5", "--torque",
                         "2,0.5", "--json"});
  INFO(e.err);
  REQUIRE(e.status == 0);
  const nlohmann::json j = nlohmann::json::parse(e.out);
  const Eigen::Matrix2d M = mass_matrix(k.value(), q);
  const Eigen::Vector2d G = gravity(k.value(), q);
  const Eigen::Vector2d qdd = forward_dynamics(k.value(), q, qd, tau);
  for (std::size_t r = 0; r < 2; ++r) {
    const auto i = static_cast<Eigen::Index>(r);
    CHECK(j["gravity"][r].get<double>() == Approx(G(i)).epsilon(1e-12));
    CHECK(j["acceleration"][r].get<double>() == Approx(qdd(i)).epsilon(1e-12));
    CHECK(j["friction"][r].get<double>() == Approx(r == 0 ? b.b1 * qd(0) : b.b2 * qd(1)));
    for (std::size_t c = 0; c < 2; ++c) {
      CHECK(j["M"][r][c].get<double>() == Approx(M(i, static_cast<Eigen::Index>(c))));
    }
  }
  // And it is not the anthropometric model's answer (the plant was another leg).
  const Run a = run_cli({"eval", "--height", "1.75", "--mass", "70", "--state", "-1.2,0.3,1.4,-0.5",
                         "--torque", "2,0.5", "--json"});
  REQUIRE(a.status == 0);
  const nlohmann::json ja = nlohmann::json::parse(a.out);
  CHECK(std::abs(ja["gravity"][0].get<double>() - G(0)) > 0.05 * std::abs(G(0)));
  for (const std::string& f : {traj, log, coef}) std::remove(f.c_str());
}

TEST_CASE("exoleg eval --coefficients: bad files and conflicting options exit 2 with one line",
          "[cli][identify]") {
  const std::string path = tmp("bad.json");
  auto expect_bad = [&](const std::string& json, const std::string& words) {
    write(path, json);
    const Run r = run_cli({"eval", "--coefficients", path, "--state", "-1.2,0,1.4,0"});
    INFO(json << " -> " << r.err);
    CHECK(r.status == 2);
    CHECK(r.out.empty());
    CHECK(r.err.find(words) != std::string::npos);
    CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
  };
  const std::string ok = R"("k1": 0.6, "k4": 0.1, "k5": 0.04, "g1": 15, "g2": 2.3, "b1": 0.3)";
  expect_bad("{\"parameters\": {" + ok + "}}", "no \"b2\"");
  expect_bad("{\"parameters\": {" + ok + ", \"b2\": \"x\"}}", "\"b2\" must be a finite number");
  expect_bad("{\"parameters\": {" + ok + ", \"b2\": null}}", "\"b2\" must be a finite number");
  expect_bad("{\"samples\": 3}", "no \"parameters\"");
  expect_bad("{\"parameters\": ", "not valid JSON");
  // A 3-link identification (identify --links 3 --json) is not a 2-link leg's.
  expect_bad("{\"links\": 3, \"parameters\": {" + ok + ", \"b2\": 0.3}}",
             "\"links\" is not 2: the file is another leg's identification");
  expect_bad("{\"links\": \"2\", \"parameters\": {" + ok + ", \"b2\": 0.3}}",
             "allowed: 2, or no \"links\"");
  // k4 above sqrt(k5 (k1 - k5)) = 0.15: M not positive definite for every theta2.
  expect_bad(R"({"parameters": {"k1": 0.6, "k4": 0.5, "k5": 0.04, "g1": 15, "g2": 2.3,
             "b1": 0.3, "b2": 0.3}})",
             "k4");
  expect_bad(R"({"parameters": {"k1": 0.6, "k4": 0.1, "k5": -0.04, "g1": 15, "g2": 2.3,
             "b1": 0.3, "b2": 0.3}})",
             "k5");
  std::remove(path.c_str());
  const Run missing = run_cli({"eval", "--coefficients", tmp("none.json"), "--state", "0,0,0,0"});
  CHECK(missing.status == 2);
  CHECK(std::count(missing.err.begin(), missing.err.end(), '\n') == 1);
  const Run both = run_cli(
      {"eval", "--coefficients", path, "--height", "1.75", "--mass", "70", "--state", "0,0,0,0"});
  CHECK(both.status == 2);
  CHECK(std::count(both.err.begin(), both.err.end(), '\n') == 1);
  const Run neither = run_cli({"eval", "--state", "0,0,0,0"});
  CHECK(neither.status == 2);
  CHECK(neither.err.find("--height is required (or --coefficients FILE)") != std::string::npos);
}
