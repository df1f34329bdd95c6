// `exoleg control` with a simulated patient (--patient) and the cooperative controllers
// (transparent, impedance, assist-as-needed): the CSV columns, the --json measures, the
// targets of docs/control.md end to end, and strict parsing of the patient's specification.
#include <catch2/catch.hpp>

#include "support/cli_runner.hpp"

#ifdef EXOLEG_CLI_PATH
#include <unistd.h>

#include <algorithm>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

namespace {

using Run = exoleg::test::CliResult;
using exoleg::test::run_cli;

const char* kHeader = "t,theta1,omega1,theta2,omega2,ref_theta1,ref_theta2,tau1,tau2,clipped,fault";

std::vector<std::string> base(const std::string& controller) {
  return {"control",      "--height", "1.75",    "--mass", "70",
          "--controller", controller, "--plant", "rk4"};
}

nlohmann::json run_json(std::vector<std::string> args) {
  args.push_back("--json");
  const Run r = run_cli(args);
  REQUIRE(r.status == 0);
  return nlohmann::json::parse(r.out);
}

}  // namespace

TEST_CASE(
    "exoleg control --patient: the CSV gains tau_patient1,tau_patient2 after the existing "
    "columns, without it the CSV is unchanged",
    "[cli][control][cooperative]") {
  std::vector<std::string> args = base("transparent");
  for (const char* a : {"--t-end", "0.5", "--patient", "effort=1,delay=0.01,passive=on"}) {
    args.push_back(a);
  }
  const Run with = run_cli(args);
  REQUIRE(with.status == 0);
  CHECK(with.out.substr(0, with.out.find('\n')) ==
        std::string(kHeader) + ",tau_patient1,tau_patient2");
  std::istringstream in(with.out);
  std::string line;
  std::getline(in, line);
  long rows = 0;
  while (std::getline(in, line)) {
    CHECK(std::count(line.begin(), line.end(), ',') == 12);
    ++rows;
  }
  CHECK(rows == 501);
  CHECK(with.err.find("patient's share of the positive work") != std::string::npos);
  const Run without = run_cli({"control", "--height", "1.75", "--mass", "70", "--controller",
                               "impedance", "--t-end", "0.5", "--plant", "rk4"});
  REQUIRE(without.status == 0);
  CHECK(without.out.substr(0, without.out.find('\n')) == kHeader);
}

TEST_CASE("exoleg control: the cooperative targets end to end (--json measures)",
          "[cli][control][cooperative][slow]") {
  const std::vector<std::string> knee = {"--reference", "minjerk:ankle-to=0", "--t-end", "5"};
  auto with = [](std::vector<std::string> a, const std::vector<std::string>& more) {
    a.insert(a.end(), more.begin(), more.end());
    return a;
  };
  // Transparent + effort=1 on a minimum-jerk knee motion: within 0.5 deg RMS at 1 kHz.
  const nlohmann::json tr =
      run_json(with(with(base("transparent"), knee), {"--patient", "effort=1"}));
  const nlohmann::json gr = run_json(
      with(with(base("transparent"), knee), {"--patient", "effort=1", "--compensate", "gravity"}));
  const double e_tr = tr["measures"]["rms_error_deg"][0].get<double>();
  const double e_gr = gr["measures"]["rms_error_deg"][0].get<double>();
  CHECK(e_tr < 0.5);
  CHECK(e_gr > 2 * e_tr);
  CHECK(tr["patient"].get<bool>());
  CHECK(tr["measures"]["patient_work_share"].get<double>() > 0.5);
  // effort=0.5: impedance tracks better than transparent, within the torque limits.
  const nlohmann::json t5 =
      run_json(with(with(base("transparent"), knee), {"--patient", "effort=0.5"}));
  const nlohmann::json i5 =
      run_json(with(with(base("impedance"), knee), {"--patient", "effort=0.5"}));
  CHECK(i5["measures"]["rms_error_deg"][0].get<double>() <
        0.5 * t5["measures"]["rms_error_deg"][0].get<double>());
  CHECK(i5["saturated_ticks"].get<long>() == 0);
  CHECK(i5["fault"].get<std::string>() == "none");
}

TEST_CASE("exoleg control: assist-as-needed reports each repetition",
          "[cli][control][cooperative][slow]") {
  std::vector<std::string> args = base("assist-as-needed");
  for (const char* a : {"--reference", "sine:period=2", "--t-end", "20", "--patient",
                        "effort=0.8,fatigue=0.3@12"}) {
    args.push_back(a);
  }
  const nlohmann::json j = run_json(args);
  const nlohmann::json& reps = j["measures"]["repetitions"];
  REQUIRE(reps.size() >= 10);
  CHECK(j["measures"]["period"].get<double>() == 2.0);
  // Support fades during the first 6 repetitions (effort 0.8) and rises after the drop.
  const double s1 = reps[0]["rms_support"][0].get<double>();
  const double s6 = reps[5]["rms_support"][0].get<double>();
  const double s9 = reps[8]["rms_support"][0].get<double>();
  CHECK(s6 < 0.5 * s1);
  CHECK(s9 > 1.5 * s6);
  // Without a periodic reference there is nothing to repeat: exit 2.
  const Run bad = run_cli({"control", "--height", "1.75", "--mass", "70", "--controller",
                           "assist-as-needed", "--reference", "minjerk"});
  CHECK(bad.status == 2);
  CHECK(bad.err.find("--controller assist-as-needed") != std::string::npos);
}

TEST_CASE("exoleg control --patient: a bad specification is exit 2 and one line",
          "[cli][control][cooperative]") {
  const std::string path = "exoleg_coop_bad_" + std::to_string(getpid()) + ".csv";
  const std::vector<std::string> bad = {
      "",
      "effort",
      "delay=0.1",
      "effort=x",
      "effort=nan",
      "effort=3",
      "effort=-0.1",
      "effort=1,effort=1",
      "effort=1,speed=2",
      "effort=1,delay=5",
      "effort=1,delay=-1",
      "effort=1,spasticity=-1",
      "effort=1,passive=yes",
      "effort=1,fatigue=0.3",
      "effort=1,fatigue=0.3@",
      "effort=1,fatigue=3@10",
      "effort=1,",
      "effort=1,delay=",
  };
  for (const std::string& spec : bad) {
    INFO("'" << spec << "'");
    const Run r = run_cli({"control", "--height", "1.75", "--mass", "70", "--controller",
                           "transparent", "--output", path, "--patient=" + spec});
    CHECK(r.status == 2);
    CHECK(r.out.empty());
    CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
    CHECK(r.err.find("--patient") != std::string::npos);
    CHECK(std::ifstream(path).good() == false);
  }
  for (const std::vector<std::string>& extra :
       std::vector<std::vector<std::string>>{{"--stiffness", "1"},
                                             {"--stiffness", "-1,2"},
                                             {"--damping", "1,nan"},
                                             {"--compensate", "none"},
                                             {"--forgetting", "1.5"},
                                             {"--learning-gain", "1,2,3"},
                                             {"--initial-support", "3"}}) {
    std::vector<std::string> args = {"control",      "--height",  "1.75",     "--mass", "70",
                                     "--controller", "impedance", "--output", path};
    args.insert(args.end(), extra.begin(), extra.end());
    const Run r = run_cli(args);
    INFO(extra[0] << " " << extra[1]);
    CHECK(r.status == 2);
    CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
    CHECK(r.err.find(extra[0]) != std::string::npos);
    CHECK(std::ifstream(path).good() == false);
  }
}

#endif
