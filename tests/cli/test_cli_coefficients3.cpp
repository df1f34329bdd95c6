// `--links 3 --coefficients FILE`: the JSON of `exoleg identify --links 3 --json` used instead of
// the anthropometric 3-link leg, realized on the prior's masses (try_realize3). The dynamics the
// tool then reports are the identified parameters' (compared with the library on the file's
// numbers); a controller believing the identified leg tracks the plant better than one believing
// the anthropometric prediction; bad files and options exit 2 with one line.
#include <unistd.h>

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "exoleg/exoleg.hpp"
#include "exoleg/ident/regressor.hpp"
#include "support/cli_runner.hpp"

namespace {

using Run = exoleg::test::CliResult;
using exoleg::test::run_cli;

std::string tmp(const std::string& name) {
  return "exoleg_coef3_" + std::to_string(getpid()) + "_" + name;
}

/// The numbers after "label" in the tool's text output, up to `count` of them.
std::vector<double> numbers_after(const std::string& text, const std::string& label, int count) {
  std::vector<double> v;
  std::size_t at = text.find(label);
  if (at == std::string::npos) return v;
  std::istringstream in(text.substr(at + label.size()));
  std::string token;
  while (static_cast<int>(v.size()) < count && in >> token) {
    token.erase(std::remove_if(token.begin(), token.end(),
                               [](char ch) { return ch == '[' || ch == ']' || ch == ','; }),
                token.end());
    if (token.empty()) continue;
    char* end = nullptr;
    const double x = std::strtod(token.c_str(), &end);
    if (end != token.c_str() && *end == '\0') v.push_back(x);
  }
  return v;
}

}  // namespace

TEST_CASE("exoleg --links 3 --coefficients: the identified 3-link leg in eval, params, control",
          "[cli][identify]") {
  using namespace exoleg;
  const std::string log = tmp("gait.csv"), coef = tmp("leg3.json");
  // A 1.90 m, 90 kg plant walked by PD + gravity believing 1.75 m, 70 kg; identified with the
  // prior of 1.75 m, 70 kg (the file's "subject").
  REQUIRE(run_cli({"control", "--links", "3", "--height", "1.75", "--mass", "70",
                   "--torque-limit", "300,200,100", "--controller", "pd-gravity", "--reference",
                   "gait:period=1.1", "--plant-height", "1.90", "--plant-mass", "90", "--t-end",
                   "11", "--output", log})
              .status == 0);
  const Run id = run_cli({"identify", "--links", "3", "--input", log, "--height", "1.75", "--mass",
                          "70", "--json"});
  REQUIRE(id.status == 0);
  std::ofstream(coef) << id.out;
  const nlohmann::json j = nlohmann::json::parse(id.out);
  ident::ParameterVector<double, 12> theta;
  for (int i = 0; i < 12; ++i) theta(i) = j["parameters"][ident::kParameterNames3[i]];
  const ThreeLinkCoefficients<double> k = ident::three_link_coefficients(theta);
  // eval on the file alone (its "subject" the prior): M, G and the forward dynamics are the
  // file's parameters' (h2 and h23 realized to their mismatch, here below 1e-3).
  const Eigen::Vector3d q(-1.2, -0.8, 1.6), qd(0.5, 1, -2), tau(10, 5, 1);
  const Run e = run_cli({"eval", "--links", "3", "--coefficients", coef, "--state",
                         "-1.2,0.5,-0.8,1,1.6,-2", "--torque", "10,5,1"});
  INFO(e.err);
  REQUIRE(e.status == 0);
  const std::vector<double> M = numbers_after(e.out, "M(q) [kg m^2] =", 9);
  const std::vector<double> G = numbers_after(e.out, "gravity G(q) [N m]       =", 3);
  REQUIRE(M.size() == 9);
  REQUIRE(G.size() == 3);
  const Eigen::Matrix3d Mk = mass_matrix(k, q);
  const Eigen::Vector3d Gk = gravity(k, q);
  for (std::size_t r = 0; r < 3; ++r) {
    for (std::size_t c = 0; c < 3; ++c) {
      const double want = Mk(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c));
      CHECK(std::abs(M[3 * r + c] - want) < 1e-3 * Mk.norm());
    }
    CHECK(std::abs(G[r] - Gk(static_cast<Eigen::Index>(r))) < 1e-3 * Gk.norm());
  }
  // A file without a "subject" (identify without a prior) needs --height and --mass for the
  // realization: eval --links 3 takes them beside --coefficients (the 2-link eval does not).
  const Run bare = run_cli({"identify", "--links", "3", "--input", log, "--json"});
  REQUIRE(bare.status == 0);
  const std::string no_subject = tmp("bare.json");
  std::ofstream(no_subject) << bare.out;
  const Run needs = run_cli({"eval", "--links", "3", "--coefficients", no_subject, "--state",
                             "-1.2,0.5,-0.8,1,1.6,-2"});
  CHECK(needs.status == 2);
  CHECK(needs.err.find("give --height and --mass") != std::string::npos);
  const Run given = run_cli({"eval", "--links", "3", "--coefficients", no_subject, "--height",
                             "1.75", "--mass", "70", "--state", "-1.2,0.5,-0.8,1,1.6,-2"});
  CHECK(given.status == 0);
  const Run two_link = run_cli({"eval", "--coefficients", coef, "--height", "1.75", "--state",
                                "0,0,0,0"});
  CHECK(two_link.status == 2);
  CHECK(two_link.err.find("--height excludes --coefficients") != std::string::npos);
  std::remove(no_subject.c_str());
  // params: the realized links, said to be so.
  const Run p = run_cli({"params", "--links", "3", "--coefficients", coef, "--json"});
  REQUIRE(p.status == 0);
  const nlohmann::json pj = nlohmann::json::parse(p.out);
  LegChain<double, 3> realized = make_leg_chain3_unchecked(Subject<double>{1.75, 70},
                                                           ThreeLinkOptions<double>{});
  const char* names[3] = {"thigh", "shank", "foot"};
  for (std::size_t i = 0; i < 3; ++i) {
    const nlohmann::json& l = pj[names[i]];
    realized.links[i] = Link<double>{l["length"], l["mass"], l["com"], l["inertia"]};
  }
  realized.friction = Eigen::Vector3d(pj["friction"][0], pj["friction"][1], pj["friction"][2]);
  CHECK((mass_matrix(coefficients(realized), q) - Mk).norm() < 1e-3 * Mk.norm());
  const Run pt = run_cli({"params", "--links", "3", "--coefficients", coef});
  CHECK(pt.out.find("Identified parameters") != std::string::npos);
  // Computed torque on the 1.90 m, 90 kg plant: believing the identified leg, it tracks the
  // gait far better than believing the 1.75 m, 70 kg prediction.
  auto rms_after_first = [&](std::vector<std::string> args) {
    args.insert(args.end(), {"--torque-limit", "300,200,100", "--controller", "computed-torque",
                             "--reference", "gait:period=1.1", "--plant-height", "1.90",
                             "--plant-mass", "90", "--t-end", "3.3", "--json"});
    const Run r = run_cli(args);
    INFO(r.err);
    REQUIRE(r.status == 0);
    const nlohmann::json s = nlohmann::json::parse(r.out);
    REQUIRE(s["fault"] == "none");
    double worst = 0;
    for (const auto& error : s["rms_tracking_error_after_first_period"]) {
      worst = std::max(worst, error.get<double>());
    }
    return worst;
  };
  const double believed_prior =
      rms_after_first({"control", "--links", "3", "--height", "1.75", "--mass", "70"});
  const double believed_identified =
      rms_after_first({"control", "--links", "3", "--coefficients", coef});
  INFO("worst joint's RMS error: prior " << believed_prior << " rad, identified "
                                         << believed_identified << " rad");
  CHECK(believed_identified < 0.2 * believed_prior);
  // Bad files and options: one line, exit 2.
  auto expect_bad = [](const std::vector<std::string>& args, const std::string& words) {
    const Run r = run_cli(args);
    INFO(r.err);
    CHECK(r.status == 2);
    CHECK(r.out.empty());
    CHECK(r.err.find(words) != std::string::npos);
    CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
  };
  expect_bad({"eval", "--coefficients", coef, "--state", "0,0,0,0"},
             "\"links\" is not 2: the file is another leg's identification");
  expect_bad({"eval", "--links", "3", "--coefficients", coef, "--exo-mass-thigh", "1", "--state",
              "0,0,0,0,0,0"},
             "--exo-mass-thigh");
  const std::string two = tmp("two.json");
  std::ofstream(two) << R"({"parameters": {"k1": 0.6, "k4": 0.1, "k5": 0.04, "g1": 15,
                            "g2": 2.3, "b1": 0.3, "b2": 0.3}, "subject": {"height": 1.75,
                            "mass": 70}})";
  expect_bad({"eval", "--links", "3", "--coefficients", two, "--state", "0,0,0,0,0,0"},
             "not a 3-link leg's identification");
  // The thigh's two lengths (g h2 / g2, g h23 / g3) 20 % apart: no chain has them.
  nlohmann::json bent = j;
  bent["parameters"]["h23"] = 1.2 * j["parameters"]["h23"].get<double>();
  std::ofstream(two) << bent.dump();
  expect_bad({"eval", "--links", "3", "--coefficients", two, "--state", "0,0,0,0,0,0"},
             "h23 (the thigh length twice");
  bent = j;
  bent["parameters"]["K2"] = 2 * j["parameters"]["K1"].get<double>();
  std::ofstream(two) << bent.dump();
  expect_bad({"eval", "--links", "3", "--coefficients", two, "--state", "0,0,0,0,0,0"},
             "\"parameters\".K1");
  for (const std::string& f : {log, coef, two}) std::remove(f.c_str());
}
