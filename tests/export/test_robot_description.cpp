// The robot description (exoleg/export/robot_description.hpp): the axial moment of the cones
// against a numerical integration over thin discs, the options a subject gives, and the
// rejected inputs. The files themselves are checked end to end by tests/cli/check_export.py
// (the model's numbers) and scripts/ci/export.sh (Pinocchio and MuJoCo).
#include <catch2/catch.hpp>
#include <cmath>
#include <string>

#include "exoleg/control/safety.hpp"
#include "exoleg/export/robot_description.hpp"

namespace {

/// The axial moment of a truncated cone (radius R at z = 0 to a R at z = h, density rho) by
/// composite Simpson over thin discs: each disc of radius rd, thickness dz has the axial
/// moment rho pi rd^4 dz / 2. R from the mass: m = rho pi h R^2 (1 + a + a^2) / 3 (eq. 3).
double axial_by_discs(double m, double rho, double h, double a) {
  const double R = std::sqrt(3 * m / (rho * exoleg::kPi * h * (1 + a + a * a)));
  const int n = 2000;
  double sum = 0;
  for (int i = 0; i <= n; ++i) {
    const double z = h * i / n;
    const double rd = R * (1 + (a - 1) * z / h);
    const double w = (i == 0 || i == n) ? 1 : (i % 2 ? 4 : 2);
    sum += w * rho * exoleg::kPi * std::pow(rd, 4) / 2;
  }
  return sum * (h / n) / 3;
}

}  // namespace

TEST_CASE("cone_axial_inertia equals the sum over thin discs", "[export]") {
  for (const double a : {0.5, 0.649, 0.77, 1.0}) {
    for (const double m : {0.5, 4.3, 20.0}) {
      CHECK(exoleg::cone_axial_inertia(m, 1070.0, 0.42, a) ==
            Approx(axial_by_discs(m, 1070.0, 0.42, a)).epsilon(1e-10));
    }
  }
}

TEST_CASE(
    "a subject's export options: the thigh of Table 1, axial moments within the "
    "triangle inequality",
    "[export]") {
  for (const double h : {0.9, 1.5, 1.9, 2.3}) {
    const auto a = exoleg::anthropometry(exoleg::Subject<double>{h, 70.0});
    const exoleg::RobotDescriptionOptions o = exoleg::robot_description_options(a);
    CHECK(o.thigh.length == a.thigh.length);
    CHECK(o.thigh.mass == a.thigh.mass);
    CHECK(o.thigh.inertia > 0);
    CHECK(o.thigh.axial_inertia > 0);
    CHECK(o.thigh.axial_inertia <= 2 * o.thigh.inertia);
    CHECK(o.axial_inertia(0) > 0);
    CHECK(o.axial_inertia(0) <= 2 * a.shank.inertia);
    CHECK(o.axial_inertia(1) <= 2 * a.foot.inertia);
    CHECK(
        exoleg::try_export_urdf(exoleg::make_leg_model(exoleg::Subject<double>{h, 70.0}), o).ok());
  }
}

TEST_CASE("the export's speed limits are the safety supervisor's", "[export]") {
  const exoleg::RobotDescriptionOptions o;
  const exoleg::control::SafetyLimits<double> s;
  CHECK(o.velocity_limit(0) == s.max_velocity(0));
  CHECK(o.velocity_limit(1) == s.max_velocity(1));
}

TEST_CASE("the export rejects a broken model or option, naming it", "[export]") {
  const auto m = exoleg::make_leg_model(exoleg::Subject<double>{1.9, 90.0});
  auto bad = m;
  bad.foot.mass = -1;
  CHECK(std::string(exoleg::try_export_mjcf(bad).error().field) == "foot.mass");
  exoleg::RobotDescriptionOptions o;
  o.axial_inertia(0) = 3 * m.shank.inertia;  // breaks the triangle inequality
  CHECK(std::string(exoleg::try_export_urdf(m, o).error().field) == "shank.axial_inertia");
  o = {};
  o.velocity_limit(1) = std::nan("");
  CHECK(exoleg::try_export_urdf(m, o).error().code == exoleg::Errc::not_finite);
  o = {};
  o.name = "a\"<b";
  o.comment = "x -- y --";
  const std::string s = exoleg::export_urdf(m, o);
  CHECK(s.find("<robot name=\"a__b\">") != std::string::npos);
  CHECK(s.find("x - - y - -") != std::string::npos);
  CHECK_THROWS_AS(exoleg::export_urdf(bad), exoleg::InvalidInput);
}

TEST_CASE("the 3-link export: three hinges, the chain's links, rejected inputs named",
          "[export]") {
  using namespace exoleg;
  const Subject<double> s{1.8, 80.0};
  const LegChain<double, 3> c = try_make_leg_chain3(s).value();
  const RobotDescriptionOptions o = robot_description_options(anthropometry(s), c);
  // The thigh's axial moment is the cone's with the link mass (segment plus 0.70 kg), which
  // the thigh of the 2-link options (segment mass only) is not.
  CHECK(o.thigh.axial_inertia > robot_description_options(anthropometry(s)).thigh.axial_inertia);
  CHECK(o.thigh.axial_inertia < 2 * c.links[0].inertia);
  for (const Result<std::string>& r : {try_export_urdf(c, o), try_export_mjcf(c, o)}) {
    REQUIRE(r.ok());
    const std::string& t = r.value();
    const auto hip = t.find("\"hip\"");
    const auto knee = t.find("\"knee\"");
    const auto ankle = t.find("\"ankle\"");
    CHECK(hip != std::string::npos);
    CHECK(hip < knee);
    CHECK(knee < ankle);
    CHECK(t.find("thigh_fixed") == std::string::npos);
    CHECK(t.find("3-DOF hip/knee/ankle") != std::string::npos);
  }
  LegChain<double, 3> bad = c;
  bad.links[2].inertia = -1.0;
  const Result<std::string> r = try_export_urdf(bad, o);
  REQUIRE(!r.ok());
  CHECK(std::string(r.error().field) == "inertia");
  CHECK(r.error().index == 2);
  RobotDescriptionOptions bad_hip = o;
  bad_hip.hip_range_of_motion.extension_max = -deg_to_rad(130.0);  // below -flexion max
  CHECK(std::string(try_export_mjcf(c, bad_hip).error().field) == "hip_extension_max");
  bad_hip = o;
  bad_hip.hip_velocity_limit = 0.0;
  CHECK(std::string(try_export_mjcf(c, bad_hip).error().field) == "velocity_limit_hip");
}
