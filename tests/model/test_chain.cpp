// The 3-link leg of a subject (model/chain.hpp): Table 1's thigh as a link, the 2-link model's
// shank and foot, the options' defaults, and the validation of options and chains.
#include <catch2/catch.hpp>
#include <string>

#include "exoleg/exoleg.hpp"
#include "exoleg/model/chain.hpp"

using namespace exoleg;

TEST_CASE("The 3-link leg of a subject: Table 1's thigh, the 2-link shank and foot",
          "[model]") {
  const Subject<double> s{1.80, 80.0};
  const LegChain<double, 3> c = try_make_leg_chain3(s).value();
  CHECK(c.links[0].length == Approx(0.245 * 1.80).epsilon(1e-15));
  CHECK(c.links[0].mass == Approx(0.1 * 80.0 + 0.70).epsilon(1e-15));
  CHECK(c.links[0].com == Approx(0.245 * 1.80 / 2).epsilon(1e-15));
  // A solid cone's transverse inertia lies between a thin rod's about its centre (m L^2 / 12)
  // and that plus the radial term of a cylinder of the proximal radius (m R^2 / 4).
  const Anthropometry<double> a = anthropometry(s);
  const double mL2 = c.links[0].mass * c.links[0].length * c.links[0].length;
  CHECK(c.links[0].inertia > mL2 / 12 * 0.9);
  CHECK(c.links[0].inertia <
        mL2 / 12 + c.links[0].mass * a.thigh.radius_proximal * a.thigh.radius_proximal / 4);
  const LegModel<double> m2 = make_leg_model(s);
  CHECK(c.links[1].length == m2.shank.length);
  CHECK(c.links[2].com == m2.foot.com);
  CHECK(c.friction == Eigen::Vector3d::Constant(0.3));
  CHECK(c.torque_limit == Eigen::Vector3d::Constant(15.0));
  CHECK(!validate(c));
}

TEST_CASE("3-link options and chains are validated, naming the field and the joint",
          "[model]") {
  ThreeLinkOptions<double> o;
  o.friction(2) = -0.1;
  Result<LegChain<double, 3>> r = try_make_leg_chain3(Subject<double>{1.8, 80.0}, o);
  REQUIRE(!r.ok());
  CHECK(std::string(r.error().field) == "friction");
  CHECK(r.error().index == 2);
  CHECK(r.error().index_kind == IndexKind::element);
  o = ThreeLinkOptions<double>{};
  o.exo_mass_thigh = 25.0;
  r = try_make_leg_chain3(Subject<double>{1.8, 80.0}, o);
  REQUIRE(!r.ok());
  CHECK(std::string(r.error().field) == "exo_mass_thigh");
  CHECK(r.error().max == kMaxHardwareMass);
  r = try_make_leg_chain3(Subject<double>{3.0, 80.0});
  REQUIRE(!r.ok());
  CHECK(std::string(r.error().field) == "height");
  LegChain<double, 3> c = try_make_leg_chain3(Subject<double>{1.8, 80.0}).value();
  c.links[1].com = 2.0 * c.links[1].length;
  const Error e = validate(c);
  CHECK(std::string(e.field) == "com");
  CHECK(e.index == 1);
  c = try_make_leg_chain3(Subject<double>{1.8, 80.0}).value();
  c.torque_limit(0) = 0.0;
  CHECK(std::string(validate(c).field) == "torque_limit");
}
