// The `exoleg` tool with --links 3 (the hip, knee and ankle leg, docs/model.md, "Three
// links"): params, eval, simulate, linearize and control, against the 2-link tool (the 3-link
// leg with the hip hanging and still is the 2-link leg below the knee), Table 1 and the
// library, and every rejected input.
#include <catch2/catch.hpp>
#include <cmath>
#include <algorithm>
#include <cstdio>
#include <sstream>
#include <string>
#include <nlohmann/json.hpp>
#include <set>

#include "exoleg/exoleg.hpp"
#include "support/cli_runner.hpp"

#ifdef EXOLEG_CLI_PATH

using exoleg::test::run_cli;
using nlohmann::json;

namespace {
/// A number as the text that reads back as the same double.
std::string exact(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}
}  // namespace

TEST_CASE("exoleg params --links 3: Table 1's thigh as a link beside the 2-link shank and foot",
          "[cli]") {
  const auto r3 = run_cli({"params", "--links", "3", "--height", "1.80", "--mass", "80", "--json"});
  REQUIRE(r3.status == 0);
  CHECK(r3.err.empty());
  const json j3 = json::parse(r3.out);
  std::set<std::string> keys;
  for (auto it = j3.begin(); it != j3.end(); ++it) keys.insert(it.key());
  CHECK(keys == std::set<std::string>{"links", "subject", "density", "thigh", "shank", "foot",
                                      "friction", "gravity", "torque_limit"});
  CHECK(j3["links"] == 3);
  CHECK(j3["thigh"]["length"].get<double>() == Approx(0.245 * 1.80).epsilon(1e-14));
  CHECK(j3["thigh"]["segment_mass"].get<double>() == Approx(0.1 * 80).epsilon(1e-14));
  CHECK(j3["thigh"]["mass"].get<double>() == Approx(0.1 * 80 + 0.70).epsilon(1e-14));
  CHECK(j3["thigh"]["com"].get<double>() == Approx(0.245 * 1.80 / 2).epsilon(1e-14));
  CHECK(j3["friction"].size() == 3);
  CHECK(j3["torque_limit"].size() == 3);
  const auto r2 = run_cli({"params", "--height", "1.80", "--mass", "80", "--json"});
  REQUIRE(r2.status == 0);
  const json j2 = json::parse(r2.out);
  CHECK(j3["shank"] == j2["shank"]);
  CHECK(j3["foot"] == j2["foot"]);
  CHECK(j3["thigh"]["radius_proximal"] == j2["thigh"]["radius_proximal"]);

  const auto o = run_cli({"params", "--links", "3", "--height", "1.80", "--mass", "80",
                          "--exo-mass-thigh", "0", "--friction", "0.1,0.2,0.3", "--torque-limit",
                          "60,40,20", "--json"});
  REQUIRE(o.status == 0);
  const json jo = json::parse(o.out);
  CHECK(jo["thigh"]["mass"].get<double>() == Approx(0.1 * 80).epsilon(1e-14));
  CHECK(jo["friction"][2].get<double>() == 0.3);
  CHECK(jo["torque_limit"][0].get<double>() == 60.0);
  const auto table = run_cli({"params", "--links", "3", "--height", "1.80", "--mass", "80"});
  REQUIRE(table.status == 0);
  CHECK_THAT(table.out, Catch::Contains("thigh") && Catch::Contains("hip, knee, ankle"));
}

TEST_CASE("exoleg eval --links 3: the hanging hip, still, leaves the 2-link leg below the knee",
          "[cli]") {
  // Thigh hanging (theta1 = -pi/2, omega1 = 0): the knee is still, and the shank's absolute
  // angle theta1 + theta2 is the 2-link leg's theta1. The knee and ankle rows of the 3-link M,
  // c, G equal the 2-link ones; the hip row carries what the thigh's joint must hold.
  const double hip = -1.5707963267948966;
  const double knee = 0.6;
  const auto r3 = run_cli({"eval", "--links", "3", "--height", "1.75", "--mass", "70", "--state",
                           exact(hip) + ",0,0.6,-1.5,0.3,2", "--torque", "0,1,-0.5",
                           "--json"});
  REQUIRE(r3.status == 0);
  const json j3 = json::parse(r3.out);
  const auto r2 = run_cli({"eval", "--height", "1.75", "--mass", "70", "--state",
                           exact(hip + knee) + ",-1.5,0.3,2", "--torque", "1,-0.5",
                           "--json"});
  REQUIRE(r2.status == 0);
  const json j2 = json::parse(r2.out);
  REQUIRE(j3["M"].size() == 3);
  for (std::size_t a = 0; a < 2; ++a) {
    for (std::size_t b = 0; b < 2; ++b) {
      CHECK(j3["M"][a + 1][b + 1].get<double>() ==
            Approx(j2["M"][a][b].get<double>()).epsilon(1e-9));
    }
    CHECK(j3["coriolis"][a + 1].get<double>() ==
          Approx(j2["coriolis"][a].get<double>()).epsilon(1e-9));
    CHECK(j3["gravity"][a + 1].get<double>() ==
          Approx(j2["gravity"][a].get<double>()).epsilon(1e-9).margin(1e-9));
    CHECK(j3["friction"][a + 1].get<double>() == Approx(j2["friction"][a].get<double>()));
  }
  CHECK(j3["energy"]["kinetic"].get<double>() ==
        Approx(j2["energy"]["kinetic"].get<double>()).epsilon(1e-9));
  // The hip is not free: with no hip torque the thigh accelerates.
  CHECK(std::abs(j3["acceleration"][0].get<double>()) > 1e-3);
  // Default torque 0,0,0 at the hanging rest: no acceleration.
  const auto rest = run_cli({"eval", "--links", "3", "--height", "1.75", "--mass", "70",
                             "--state", exact(hip) + ",0,0,0,0,0", "--json"});
  REQUIRE(rest.status == 0);
  for (std::size_t i = 0; i < 3; ++i) {
    CHECK(std::abs(json::parse(rest.out)["acceleration"][i].get<double>()) < 1e-12);
  }
}

TEST_CASE("exoleg simulate --links 3: the CSV's columns, its energy, and the leg without the hip",
          "[cli]") {
  // A frictionless release from the horizontal: the energy column stays at its start.
  const auto r = run_cli({"simulate", "--links", "3", "--height", "1.75", "--mass", "70",
                          "--friction", "0,0,0", "--integrator", "dop853", "--rtol", "1e-11",
                          "--atol", "1e-11", "--t-end", "2", "--dt-out", "0.5"});
  REQUIRE(r.status == 0);
  CHECK(r.err.empty());
  std::vector<std::vector<double>> rows;
  std::size_t start = r.out.find('\n') + 1;
  CHECK(r.out.substr(0, start) ==
        "t,theta1,omega1,theta2,omega2,theta3,omega3,tau1,tau2,tau3,energy\n");
  while (start < r.out.size()) {
    const std::size_t end = r.out.find('\n', start);
    std::vector<double> row;
    std::size_t p = start;
    while (p < end) {
      std::size_t q = r.out.find(',', p);
      if (q > end) q = end;
      row.push_back(std::stod(r.out.substr(p, q - p)));
      p = q + 1;
    }
    rows.push_back(row);
    start = end + 1;
  }
  REQUIRE(rows.size() == 5);
  double peak_speed = 0.0;
  for (const auto& row : rows) {
    REQUIRE(row.size() == 11);
    CHECK(std::abs(row[10] - rows[0][10]) < 1e-7);
    peak_speed = std::max(peak_speed, std::abs(row[2]));
  }
  CHECK(rows[0][10] == 0.0);  // every centre of mass at the hip's height
  CHECK(peak_speed > 1.0);    // it swings

  // The hip hanging and held still by its torque (a constant hip torque cannot hold a moving
  // leg, so the knee and ankle start at rest too, hanging): nothing moves, at any integrator.
  for (const char* integrator : {"rk4", "dopri5", "dop853", "cvode-bdf", "cvode-adams"}) {
    const auto hang = run_cli({"simulate", "--links", "3", "--height", "1.75", "--mass", "70",
                               "--state", exact(-exoleg::kPi / 2) + ",0,0,0,0,0", "--integrator",
                               integrator, "--t-end", "1", "--dt-out", "1"});
    INFO(integrator);
    REQUIRE(hang.status == 0);
    const std::string last = hang.out.substr(hang.out.rfind('\n', hang.out.size() - 2) + 1);
    CHECK(std::abs(std::stod(last.substr(last.find(',') + 1)) + exoleg::kPi / 2) < 1e-9);
  }
}

TEST_CASE("exoleg linearize --links 3: the library's linearization, as JSON and as text",
          "[cli]") {
  const auto r = run_cli({"linearize", "--links", "3", "--height", "1.75", "--mass", "70",
                          "--state", "-1,0.5,0.8,-1,0.2,0", "--torque", "1,2,0.5", "--outputs",
                          "full", "--json"});
  REQUIRE(r.status == 0);
  const json j = json::parse(r.out);
  CHECK(j["state_order"] ==
        json({"theta1", "omega1", "theta2", "omega2", "theta3", "omega3"}));
  CHECK(j["input_order"] == json({"tau1", "tau2", "tau3"}));
  const exoleg::LegChain<double, 3> c =
      exoleg::try_make_leg_chain3(exoleg::Subject<double>{1.75, 70.0},
                                  exoleg::ThreeLinkOptions<double>{})
          .value();
  exoleg::JointState<double, 3> x;
  x << -1, 0.5, 0.8, -1, 0.2, 0;
  const auto ss = exoleg::linearize<6>(c, x, Eigen::Vector3d(1, 2, 0.5));
  REQUIRE(j["A"].size() == 6);
  REQUIRE(j["B"].size() == 6);
  REQUIRE(j["C"].size() == 6);
  for (std::size_t i = 0; i < 6; ++i) {
    REQUIRE(j["A"][i].size() == 6);
    REQUIRE(j["B"][i].size() == 3);
    const auto row = static_cast<Eigen::Index>(i);
    for (std::size_t k = 0; k < 6; ++k) {
      CHECK(j["A"][i][k].get<double>() == ss.A(row, static_cast<Eigen::Index>(k)));
    }
    for (std::size_t k = 0; k < 3; ++k) {
      CHECK(j["B"][i][k].get<double>() == ss.B(row, static_cast<Eigen::Index>(k)));
    }
  }
  CHECK(j["eigenvalues"].size() == 6);
  CHECK(j["controllability"]["rank"] == 6);
  CHECK(j["observability"]["rank"] == 6);
  const auto text = run_cli({"linearize", "--links", "3", "--height", "1.75", "--mass", "70"});
  REQUIRE(text.status == 0);
  CHECK_THAT(text.out, Catch::Contains("outputs y = [theta1 theta2 theta3]"));
  CHECK_THAT(text.out, Catch::Contains("hip torque alone (Co1): rank 6 of 6"));
  CHECK_THAT(text.out, Catch::Contains("modes (asymptotically stable)"));
  CHECK_THAT(text.out, Catch::Contains("controllability Gramian"));
}

TEST_CASE("exoleg linearize --links 3 --equilibrium-for: at equilibria's stable branch",
          "[cli]") {
  const std::vector<std::string> subject = {"--links", "3", "--height", "1.75", "--mass", "70"};
  std::vector<std::string> lin = {"linearize", "--equilibrium-for", "5,2,0.5", "--json"};
  lin.insert(lin.begin() + 1, subject.begin(), subject.end());
  std::vector<std::string> eq = {"equilibria", "--torque", "5,2,0.5", "--json"};
  eq.insert(eq.begin() + 1, subject.begin(), subject.end());
  const auto l = run_cli(lin);
  const auto e = run_cli(eq);
  REQUIRE(l.status == 0);
  REQUIRE(e.status == 0);
  const json jl = json::parse(l.out);
  const json je = json::parse(e.out);
  const json stable = je["equilibria"][0];
  REQUIRE(stable["stable"] == true);
  const json& at = jl["operating_point"];
  for (std::size_t i = 0; i < 3; ++i) {
    CHECK(at["state"][2 * i].get<double>() ==
          Approx(stable["angles"][i].get<double>()).margin(1e-12));
    CHECK(at["state"][2 * i + 1].get<double>() == 0.0);
    CHECK(at["torque"][i].get<double>() == std::vector<double>{5, 2, 0.5}[i]);
  }
  for (const json& ev : jl["eigenvalues"]) CHECK(ev["re"].get<double>() < 0);
  std::vector<std::string> over = {"linearize", "--equilibrium-for", "500,2,0.5"};
  over.insert(over.begin() + 1, subject.begin(), subject.end());
  const auto o = run_cli(over);
  CHECK(o.status == 2);
  CHECK_THAT(o.err, Catch::Contains("--equilibrium-for (hip)"));
  CHECK_THAT(o.err, Catch::Contains("the thigh turns over"));
}

TEST_CASE("exoleg control --links 3 --reference gait: the CSV and the summary of a stride",
          "[cli]") {
  const auto r = run_cli({"control", "--links", "3", "--height", "1.75", "--mass", "70",
                          "--torque-limit", "200,150,100", "--controller", "computed-torque",
                          "--reference", "gait:period=1.2", "--t-end", "2.4", "--rate", "500"});
  REQUIRE(r.status == 0);
  const std::string header = r.out.substr(0, r.out.find('\n'));
  CHECK(header ==
        "t,theta1,omega1,theta2,omega2,theta3,omega3,ref_theta1,ref_theta2,ref_theta3,tau1,tau2,"
        "tau3,clipped,fault");
  std::size_t rows = 0;
  for (const char ch : r.out) rows += ch == '\n' ? 1 : 0;
  CHECK(rows == 1 + 1201);  // the header and the ticks 0 .. 2.4 s x 500 Hz
  CHECK_THAT(r.err, Catch::Contains("3 links (hip, knee, ankle)"));
  CHECK_THAT(r.err, Catch::Contains("faults: none"));
  const auto j = run_cli({"control", "--links", "3", "--height", "1.75", "--mass", "70",
                          "--torque-limit", "200,150,100", "--controller", "pd-gravity",
                          "--t-end", "2.2", "--json"});
  REQUIRE(j.status == 0);
  const json s = json::parse(j.out);
  CHECK(s["links"] == 3);
  CHECK(s["period"].get<double>() == 1.1);
  CHECK(s["fault"] == "none");
  REQUIRE(s["rms_tracking_error_after_first_period"].size() == 3);
  for (std::size_t i = 0; i < 3; ++i) {
    CHECK(s["rms_tracking_error_after_first_period"][i].get<double>() < 2 * exoleg::kPi / 180);
    CHECK(s["rms_torque"][i].get<double>() < s["peak_torque"][i].get<double>());
  }
  // The default 15 N m per joint cannot carry the hip through a stride: the supervisor stops it.
  const auto weak = run_cli({"control", "--links", "3", "--height", "1.75", "--mass", "70",
                             "--controller", "pd-gravity", "--t-end", "2.2", "--json"});
  REQUIRE(weak.status == 0);
  CHECK(json::parse(weak.out)["fault"] == "hip_tracking");
}

#ifdef EXOLEG_TEST_WITH_CVODE
TEST_CASE("exoleg control --links 3 --plant cvode: the RK4 plant's session to its error",
          "[cli]") {
  std::vector<std::string> a = {"control",      "--links",     "3",          "--height",
                                "1.75",         "--mass",      "70",         "--torque-limit",
                                "200,150,100",  "--controller", "pd-gravity", "--t-end",
                                "0.5",          "--rate",      "500"};
  const auto rk4 = run_cli(a);
  a.insert(a.end(), {"--plant", "cvode"});
  const auto cvode = run_cli(a);
  REQUIRE(rk4.status == 0);
  REQUIRE(cvode.status == 0);
  CHECK_THAT(cvode.err, Catch::Contains("plant: CVODE BDF, restarted every sample"));
  // The same closed loop on two integrators of the same leg: the angles agree to CVODE's
  // tolerance (rtol 1e-8) accumulated over 250 samples.
  std::istringstream ra(rk4.out);
  std::istringstream ca(cvode.out);
  std::string lr;
  std::string lc;
  std::getline(ra, lr);
  std::getline(ca, lc);
  REQUIRE(lr == lc);
  int rows = 0;
  double worst = 0;
  while (std::getline(ra, lr) && std::getline(ca, lc)) {
    std::istringstream fr(lr);
    std::istringstream fc(lc);
    std::string vr;
    std::string vc;
    for (int col = 0; col < 7 && std::getline(fr, vr, ',') && std::getline(fc, vc, ','); ++col) {
      if (col > 0) worst = std::max(worst, std::abs(std::stod(vr) - std::stod(vc)));
    }
    ++rows;
  }
  CHECK(rows == 251);
  CHECK(worst < 1e-4);
}
#endif

TEST_CASE("exoleg --links 3: every bad input exits 2 with one line naming the option",
          "[cli][validation]") {
  const std::vector<std::string> base = {"--height", "1.8", "--mass", "80"};
  const std::vector<std::pair<std::vector<std::string>, std::string>> bad = {
      {{"params", "--links", "4"}, "--links"},
      {{"params", "--links", "3", "--friction", "0.3,0.3"}, "--friction"},
      {{"params", "--links", "3", "--friction", "0.3,0.3,-1"}, "--friction (b3)"},
      {{"params", "--links", "3", "--torque-limit", "15,0,15"}, "--torque-limit (knee)"},
      {{"params", "--links", "3", "--exo-mass-thigh", "25"}, "--exo-mass-thigh"},
      {{"params", "--exo-mass-thigh", "1"}, "--links 3"},
      {{"eval", "--links", "3", "--state", "0,0,0,0"}, "--state"},
      {{"eval", "--links", "3", "--state", "0,0,0,0,0,nan"}, "--state"},
      {{"eval", "--links", "3", "--state", "0,0,0,0,0,0", "--torque", "1,2"}, "--torque"},
      {{"simulate", "--links", "3", "--state", "0,0,0,0"}, "--state"},
      {{"simulate", "--links", "3", "--torque", "1,2"}, "--torque"},
      {{"simulate", "--links", "3", "--integrator", "taylor"}, "--integrator taylor"},
      {{"simulate", "--links", "3", "--state", "0,0,0,0,0,2e6"}, "--state"},
      {{"linearize", "--links", "3", "--state", "0,0,0,0"}, "--state"},
      {{"linearize", "--links", "3", "--torque", "0,0"}, "--torque"},
      {{"linearize", "--links", "3", "--paper-style"}, "--paper-style"},
      {{"linearize", "--links", "3", "--equilibrium-for", "1,1"}, "--equilibrium-for"},
      {{"control", "--links", "3", "--controller", "impedance", "--stiffness", "1,2"},
       "--stiffness"},
      {{"control", "--links", "3", "--controller", "impedance", "--damping", "1,-2,3"},
       "--damping (knee)"},
      {{"control", "--links", "3", "--controller", "assist-as-needed", "--learning-gain",
        "1,2,3,4"},
       "--learning-gain"},
      {{"control", "--links", "3", "--controller", "transparent", "--rom", "0,135,20,50"},
       "--rom"},
      {{"control", "--links", "3", "--controller", "pd-gravity", "--reference", "sine"},
       "--reference"},
      {{"control", "--links", "3", "--controller", "pd-gravity", "--reference",
        "gait:period=0.1"},
       "period"},
      {{"control", "--links", "3", "--controller", "transparent", "--patient",
        "effort=1,passive=on"},
       "--patient passive=on"},
      {{"control", "--links", "3", "--controller", "transparent", "--patient", "effort=3"},
       "--patient"},
      {{"equilibria", "--links", "3", "--torque", "0,0"}, "--torque"},
      {{"equilibria", "--links", "3", "--torque", "0,0,9"}, "--torque (ankle)"},
      {{"equilibria", "--links", "3", "--torque", "60,0,0"}, "--torque (hip)"},
  };
  for (const auto& [args, option] : bad) {
    std::vector<std::string> full = args;
    full.insert(full.begin() + 1, base.begin(), base.end());
    std::string cmd;
    for (const auto& a : full) cmd += a + " ";
    INFO("exoleg " << cmd);
    const auto r = run_cli(full);
    CHECK(r.status == 2);
    CHECK(r.out.empty());
    REQUIRE_FALSE(r.err.empty());
    CHECK(r.err.find('\n') == r.err.size() - 1);
    CHECK_THAT(r.err, Catch::Contains(option));
  }
}

TEST_CASE("exoleg control --links 3 with the cooperative controllers and a simulated patient",
          "[cli]") {
  auto run = [](const std::string& controller, const std::string& patient) {
    std::vector<std::string> args = {"control",      "--links",     "3",
                                     "--height",     "1.75",        "--mass",
                                     "70",           "--torque-limit", "200,150,100",
                                     "--controller", controller,    "--reference",
                                     "gait",         "--t-end",     "5.5",
                                     "--json"};
    if (!patient.empty()) args.insert(args.end(), {"--patient", patient});
    return run_cli(args);
  };
  // The library's session through the tool: its JSON has the cooperative measures, its CSV the
  // patient's torques.
  const auto t = run("transparent", "effort=1");
  INFO(t.err);
  REQUIRE(t.status == 0);
  const json j = json::parse(t.out);
  CHECK(j["patient"] == true);
  CHECK(j["fault"] == "none");
  const json& m = j["measures"];
  REQUIRE(m["rms_patient_torque"].size() == 3);
  CHECK(m["patient_work_share"].get<double>() > 0.6);
  CHECK(m["repetitions"].size() == 6);  // five strides, and the row at t_end begins a sixth
  CHECK_THAT(t.err, Catch::Contains("patient's share of the positive work"));
  CHECK_THAT(t.err, Catch::Contains("RMS patient torque: hip"));
  const auto csv = run_cli({"control", "--links", "3", "--height", "1.75", "--mass", "70",
                            "--torque-limit", "200,150,100", "--controller", "impedance",
                            "--patient", "effort=0.5", "--t-end", "0.2"});
  REQUIRE(csv.status == 0);
  CHECK(csv.out.substr(0, csv.out.find('\n')) ==
        "t,theta1,omega1,theta2,omega2,theta3,omega3,ref_theta1,ref_theta2,ref_theta3,tau1,tau2,"
        "tau3,clipped,fault,tau_patient1,tau_patient2,tau_patient3");
  // Impedance carries a half-strength patient; transparent cannot (the leg leaves the range).
  const auto imp = run("impedance", "effort=0.5");
  REQUIRE(imp.status == 0);
  CHECK(json::parse(imp.out)["fault"] == "none");
  const auto weak = run("transparent", "effort=0.5");
  REQUIRE(weak.status == 0);
  CHECK(json::parse(weak.out)["fault"] != "none");
  // Assist-as-needed learns a support over the strides (no patient: the exoskeleton alone).
  const auto aan = run("assist-as-needed", "");
  REQUIRE(aan.status == 0);
  const json a = json::parse(aan.out);
  CHECK(a["fault"] == "none");
  CHECK(a["patient"] == false);
  CHECK(a["measures"]["repetitions"].back()["rms_support"][0].get<double>() > 1.0);
}

#endif
