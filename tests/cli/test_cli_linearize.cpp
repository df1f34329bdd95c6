// `exoleg linearize` and `exoleg equilibria` run as a user runs them: the JSON keys the issue
// fixes, the numbers against the library computed here, and bad input (exit 2, one line on
// stderr, nothing on stdout).
#include <algorithm>
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

#include "support/cli_runner.hpp"
#include "exoleg/exoleg.hpp"

namespace {

using Run = exoleg::test::CliResult;

Run run(const std::vector<std::string>& args) {
  Run r = exoleg::test::run_cli(args);
  REQUIRE(r.status != -1);  // the tool ran and exited normally
  return r;
}

/// The subcommand (first word) followed by the test-1 subject and the remaining arguments.
std::vector<std::string> subject(std::vector<std::string> more) {
  std::vector<std::string> a = {more.front(), "--height", "1.9", "--mass", "90"};
  a.insert(a.end(), more.begin() + 1, more.end());
  return a;
}

std::set<std::string> keys(const nlohmann::json& j) {
  std::set<std::string> k;
  for (auto it = j.begin(); it != j.end(); ++it) k.insert(it.key());
  return k;
}

template <int R, int C>
Eigen::Matrix<double, R, C> matrix(const nlohmann::json& j) {
  REQUIRE(j.size() == static_cast<std::size_t>(R));
  Eigen::Matrix<double, R, C> m;
  for (int i = 0; i < R; ++i) {
    REQUIRE(j[static_cast<std::size_t>(i)].size() == static_cast<std::size_t>(C));
    for (int k = 0; k < C; ++k) {
      m(i, k) = j[static_cast<std::size_t>(i)][static_cast<std::size_t>(k)].get<double>();
    }
  }
  return m;
}

void check_usage_error(const Run& r) {
  INFO("stderr: " << r.err);
  CHECK(r.status == 2);
  CHECK(r.out.empty());
  CHECK(!r.err.empty());
  CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
}

}  // namespace

using namespace exoleg;

TEST_CASE("linearize --json: keys and the exact model at the hanging rest", "[cli][lin]") {
  const Run r = run({"linearize", "--height", "1.9", "--mass", "90", "--json"});
  REQUIRE(r.status == 0);
  CHECK(r.err.empty());
  const nlohmann::json j = nlohmann::json::parse(r.out);
  CHECK(keys(j) == std::set<std::string>{"state_order", "input_order", "operating_point", "A", "B",
                                         "C", "D", "eigenvalues", "controllability",
                                         "observability"});
  CHECK(j["state_order"] == nlohmann::json({"theta1", "omega1", "theta2", "omega2"}));
  CHECK(j["input_order"] == nlohmann::json({"tau1", "tau2"}));
  CHECK(keys(j["operating_point"]) == std::set<std::string>{"state", "torque"});
  CHECK(keys(j["controllability"]) == std::set<std::string>{"rank", "singular_values"});
  CHECK(keys(j["observability"]) == std::set<std::string>{"rank", "singular_values"});
  const LegModeld m = make_leg_model<double>(Subject<double>{1.9, 90});
  const StateSpace<double, 2> ss = linearize_at_rest(m);
  CHECK((matrix<4, 4>(j["A"]) - ss.A).norm() <= 1e-12 * ss.A.norm());
  CHECK((matrix<4, 2>(j["B"]) - ss.B).norm() <= 1e-12 * ss.B.norm());
  CHECK(matrix<2, 4>(j["C"]) == ss.C);
  CHECK(matrix<2, 2>(j["D"]).isZero());
  CHECK(j["operating_point"]["state"][0].get<double>() == Approx(-exoleg::kHalfPi));
  REQUIRE(j["eigenvalues"].size() == 4);
  for (const auto& e : j["eigenvalues"]) {
    CHECK(keys(e) == std::set<std::string>{"re", "im"});
    CHECK(e["re"].get<double>() < 0);  // the hanging leg with friction is stable
  }
  CHECK(j["controllability"]["rank"] == 4);
  CHECK(j["controllability"]["singular_values"].size() == 4);
  CHECK(j["observability"]["rank"] == 4);
}

TEST_CASE("linearize --paper-style reproduces eq. 31", "[cli][lin][paper]") {
  const Run r = run(subject({"linearize", "--paper-style", "--paper-m11", "1.0839", "--json"}));
  REQUIRE(r.status == 0);
  const nlohmann::json j = nlohmann::json::parse(r.out);
  const Matrix4<double> A = matrix<4, 4>(j["A"]);
  const Matrix42<double> B = matrix<4, 2>(j["B"]);
  // eq. 31 (A(4,4) as in the paper's O2 and Co2; see docs/linearization.md errata).
  CHECK(std::abs(A(3, 0) - -50.1722) <= 5e-5);
  CHECK(std::abs(A(3, 3) - -5.3049) <= 5e-5);
  CHECK(std::abs(B(3, 1) - 17.6830) <= 5e-5);
  // Row 2 with the paper's M11(0) = 1.0839, itself known to +-1e-4 (0.8133 + 0.2706).
  CHECK(std::abs(A(1, 0) - -20.2072) <= 2e-3);
  CHECK(std::abs(A(1, 1) - -0.2768) <= 1e-4);
  CHECK(std::abs(A(1, 2) - -2.6176) <= 3e-4);
  CHECK(std::abs(B(1, 0) - 0.9225) <= 1.5e-4);
  CHECK(B(1, 1) == 0.0);
  // The readable form says what it is.
  const Run t = run(subject({"linearize", "--paper-style"}));
  REQUIRE(t.status == 0);
  CHECK(t.out.find("PAPER-STYLE") != std::string::npos);
}

TEST_CASE("linearize --outputs full and --equilibrium-for", "[cli][lin]") {
  const Run r = run(subject({"linearize", "--outputs", "full", "--json"}));
  REQUIRE(r.status == 0);
  const nlohmann::json j = nlohmann::json::parse(r.out);
  CHECK(matrix<4, 4>(j["C"]) == Matrix4<double>::Identity());
  CHECK(matrix<4, 2>(j["D"]).isZero());
  CHECK(j["observability"]["rank"] == 4);

  const Run e = run(subject({"linearize", "--equilibrium-for", "3,1", "--json"}));
  REQUIRE(e.status == 0);
  const nlohmann::json je = nlohmann::json::parse(e.out);
  const LegModeld m = make_leg_model<double>(Subject<double>{1.9, 90});
  const Eigen::Vector2d q(je["operating_point"]["state"][0].get<double>(),
                          je["operating_point"]["state"][2].get<double>());
  const Eigen::Vector2d G = gravity(m, q);
  CHECK(std::abs(G(0) - 3) < 1e-9);  // it is an equilibrium for the torque asked
  CHECK(std::abs(G(1) - 1) < 1e-9);
  CHECK(je["operating_point"]["torque"] == nlohmann::json({3.0, 1.0}));
  for (const auto& ev : je["eigenvalues"]) CHECK(ev["re"].get<double>() < 0);

  // Any state and torque: the Jacobian there.
  const Run s =
      run(subject({"linearize", "--state", "0.3,1,-0.4,2", "--torque", "1,-0.5", "--json"}));
  REQUIRE(s.status == 0);
  const nlohmann::json js = nlohmann::json::parse(s.out);
  const StateJacobians<double> J =
      state_jacobians(m, State<double>(0.3, 1, -0.4, 2), Eigen::Vector2d(1, -0.5));
  CHECK((matrix<4, 4>(js["A"]) - J.A).norm() <= 1e-12 * J.A.norm());
  const Run t = run(subject({"linearize", "--state", "0.3,1,-0.4,2"}));
  REQUIRE(t.status == 0);
  CHECK(t.out.find("NOT an equilibrium") != std::string::npos);
}

TEST_CASE("equilibria --json: keys, branches, limit torque", "[cli][lin]") {
  const Run r = run(subject({"equilibria", "--torque", "0,0", "--json"}));
  REQUIRE(r.status == 0);
  const nlohmann::json j = nlohmann::json::parse(r.out);
  CHECK(keys(j) == std::set<std::string>{"torque", "equilibria", "max_ankle_torque"});
  REQUIRE(j["equilibria"].size() == 4);
  int stable = 0;
  for (const auto& e : j["equilibria"]) {
    CHECK(keys(e) == std::set<std::string>{"angles", "stable", "eigenvalues"});
    CHECK(e["eigenvalues"].size() == 4);
    stable += e["stable"].get<bool>() ? 1 : 0;
  }
  CHECK(stable == 1);
  // m2 lc2 g = 2.8373 N m for test 1 (after eq. 25; docs/model.md, erratum 7).
  CHECK(std::abs(j["max_ankle_torque"].get<double>() - 2.8373) <= 5e-5);
  const Run t = run(subject({"equilibria", "--torque", "2,1"}));
  REQUIRE(t.status == 0);
  CHECK(t.out.find("STABLE") != std::string::npos);
}

TEST_CASE("linearize / equilibria: bad input exits 2", "[cli][lin]") {
  check_usage_error(run(subject({"linearize", "--state", "nan,0,0,0"})));
  check_usage_error(run(subject({"linearize", "--state", "inf,0,0,0", "--json"})));
  check_usage_error(run(subject({"linearize", "--state", "1,2,3"})));
  check_usage_error(run(subject({"linearize", "--torque", "1,x"})));
  check_usage_error(run(subject({"linearize", "--equilibrium-for", "0,3"})));  // > 2.84 N m
  check_usage_error(run(subject({"linearize", "--equilibrium-for", "30,0"})));
  check_usage_error(run(subject({"linearize", "--paper-style", "--state", "0,0,0,0"})));
  check_usage_error(run(subject({"linearize", "--paper-m11", "1.0839"})));
  check_usage_error(run(subject({"linearize", "--paper-style", "--paper-m11", "-1"})));
  check_usage_error(run(subject({"linearize", "--outputs", "velocities"})));
  check_usage_error(run(subject({"linearize", "--equilibrium-for", "1,1", "--state", "0,0,0,0"})));
  check_usage_error(run({"linearize", "--height", "9", "--mass", "90"}));
  check_usage_error(run(subject({"equilibria", "--torque", "0,3"})));
  check_usage_error(run(subject({"equilibria", "--torque", "0,nan"})));
  check_usage_error(run(subject({"equilibria"})));
  const Run r = run(subject({"equilibria", "--torque", "0,3"}));
  CHECK(r.err.find("ankle") != std::string::npos);
  CHECK(r.err.find("2.83") != std::string::npos);  // says where the limit is
}
