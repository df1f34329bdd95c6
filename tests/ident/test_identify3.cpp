// The 3-link (hip, knee, ankle) identification: the regressor of its 12 base parameters
// against the Newton-Euler inverse dynamics of dynamics/chain.hpp (an independent algorithm)
// and against AutoDiff of the closed form in its parameters; the parameters' round trip through
// the closed form's constants; and the whole identification (filtering, cut-off,
// least squares, prior) recovering a leg other than the anthropometric one from a simulated log.
#include <Eigen/Core>
// AutoDiff needs Eigen/Core first.
#include <catch2/catch.hpp>
#include <cmath>
#include <random>
#include <unsupported/Eigen/AutoDiff>

#include "exoleg/exoleg.hpp"
#include "exoleg/ident/excitation.hpp"
#include "exoleg/ident/identify.hpp"
#include "support/test_support.hpp"

using namespace exoleg;
using exoleg::test::near;

TEMPLATE_TEST_CASE("The 3-link regressor times the parameters is the Newton-Euler inverse dynamics",
                   "[ident][regressor][three_link]", float, double) {
  using S = TestType;
  // A few rounding errors of the sum of the terms' magnitudes.
  const S tol = std::is_same_v<S, float> ? S(5e-6) : S(1e-14);
  test::Sampler<S> rnd;
  for (int n = 0; n < 1000; ++n) {
    const LegChain<S, 3> c = rnd.chain3();
    const JointVector<S, 3> q = rnd.vector3(-kPi, kPi), qd = rnd.vector3(-10, 10),
                            qdd = rnd.vector3(-100, 100);
    // The generic chain's recursive Newton-Euler (dynamics/chain.hpp), not the closed form.
    const JointVector<S, 3> tau = inverse_dynamics(c, q, qd, qdd);
    const ident::Regressor<S, 12> Y = ident::regressor3<S>(q, qd, qdd);
    const ident::ParameterVector<S, 12> theta = ident::parameter_vector<S>(coefficients(c));
    const JointVector<S, 3> y = Y * theta;
    const JointVector<S, 3> scale = Y.cwiseAbs() * theta.cwiseAbs();
    for (int i = 0; i < 3; ++i) CHECK(std::abs(y(i) - tau(i)) <= tol * scale(i));
    // The Coulomb regressor adds one column per joint, the smooth sign of its velocity.
    const ident::Regressor<S, 15> Yc = ident::regressor3<S, 15>(q, qd, qdd, S(0.05));
    CHECK(Yc.template leftCols<12>() == Y);
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) {
        CHECK(Yc(i, 12 + j) == (i == j ? ident::smooth_sign(qd(i), S(0.05)) : S(0)));
      }
    }
  }
}

TEMPLATE_TEST_CASE("The 3-link regressor's columns are d tau / d theta (AutoDiff)",
                   "[ident][regressor][three_link][autodiff]", float, double) {
  using S = TestType;
  using AD = Eigen::AutoDiffScalar<Eigen::Matrix<S, 12, 1>>;
  test::Sampler<S> rnd;
  for (int n = 0; n < 300; ++n) {
    const LegChain<S, 3> c = rnd.chain3();
    const JointVector<S, 3> q = rnd.vector3(-kPi, kPi), qd = rnd.vector3(-10, 10),
                            qdd = rnd.vector3(-100, 100);
    const ident::ParameterVector<S, 12> theta = ident::parameter_vector<S>(coefficients(c));
    ident::ParameterVector<AD, 12> tad;
    for (int j = 0; j < 12; ++j) tad(j) = AD(theta(j), 12, j);
    // The closed form's inverse dynamics on constants that carry d/dtheta.
    const ThreeLinkCoefficients<AD> kad = ident::three_link_coefficients<AD, 12>(tad);
    const JointVector<AD, 3> tau =
        inverse_dynamics(kad, JointVector<AD, 3>(q.template cast<AD>()),
                         JointVector<AD, 3>(qd.template cast<AD>()),
                         JointVector<AD, 3>(qdd.template cast<AD>()));
    const ident::Regressor<S, 12> Y = ident::regressor3<S>(q, qd, qdd);
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 12; ++j) CHECK(near(tau(i).derivatives()(j), Y(i, j), test::tol<S>()));
    }
  }
}

TEST_CASE("The 3-link parameters round-trip through the closed form's constants",
          "[ident][regressor][three_link]") {
  test::Sampler<double> rnd;
  for (int n = 0; n < 200; ++n) {
    const LegChain<double, 3> c = rnd.chain3();
    const ThreeLinkCoefficients<double> k = coefficients(c);
    const ThreeLinkCoefficients<double> back =
        ident::three_link_coefficients(ident::parameter_vector<double, 15>(k));
    const Eigen::Vector3d q = rnd.vector3(-kPi, kPi), qd = rnd.vector3(-10, 10),
                          tau = rnd.vector3(-15, 15);
    // The forward dynamics use the derived constants A1..A3, 1/A1: those must agree too.
    const Eigen::Vector3d a = forward_dynamics(k, q, qd, tau);
    const Eigen::Vector3d b = forward_dynamics(back, q, qd, tau);
    CHECK((a - b).norm() <= 1e-10 * std::max(1.0, a.norm()));
    CHECK(back.A1 == Approx(k.A1).epsilon(1e-12));
    CHECK(back.A2 == Approx(k.A2).epsilon(1e-12));
    CHECK(back.A3 == k.A3);
  }
}

namespace {

/// The "true" 3-link leg: a 1.75 m, 70 kg subject whose thigh is 20 % heavier, shank 10 %
/// lighter and foot 25 % heavier than Table 1's, with centres of mass moved by 5 % of the
/// length, and other friction.
LegChain<double, 3> true_chain3() {
  LegChain<double, 3> c = make_leg_chain3_unchecked(Subject<double>{1.75, 70},
                                                    ThreeLinkOptions<double>{});
  const double mass_factor[3] = {1.20, 0.90, 1.25};
  const double com_shift[3] = {0.05, -0.05, 0.05};
  for (std::size_t i = 0; i < 3; ++i) {
    Link<double>& l = c.links[i];
    l.mass *= mass_factor[i];
    l.inertia *= mass_factor[i];
    l.com += com_shift[i] * l.length;
  }
  c.friction = Eigen::Vector3d(0.8, 0.5, 0.15);
  return c;
}

/// A 40 s log at 1 kHz of the true leg moving along a sum of sines per joint (hip about
/// -90 deg +- 35 deg, knee 0 .. about -70 deg, ankle +- 20 deg), driven by its exact inverse
/// dynamics: angles quantised to 14 bits a turn, torques with white noise of 0.05 N m.
const ident::SessionLog3& session3() {
  static const ident::SessionLog3 log = [] {
    const ThreeLinkCoefficients<double> k = coefficients(true_chain3());
    const double centre[3] = {-kPi / 2, -0.6, 0.0};
    const double amplitude[3] = {0.2, 0.2, 0.12};
    const double base_hz[3] = {0.11, 0.13, 0.17};
    const double step = 2 * kPi / 16384;
    std::mt19937 rng(3);
    std::normal_distribution<double> noise(0.0, 0.05);
    ident::SessionLog3 s;
    for (long i = 0; i <= 40000; ++i) {
      const double t = 1e-3 * static_cast<double>(i);
      Eigen::Vector3d q, qd, qdd;
      for (int j = 0; j < 3; ++j) {
        q(j) = centre[j];
        qd(j) = 0;
        qdd(j) = 0;
        for (int h = 1; h <= 4; ++h) {
          const double w = 2 * kPi * base_hz[j] * (2 * h - 1), a = amplitude[j] / h;
          const double phase = 0.7 * h + j;
          q(j) += a * std::sin(w * t + phase);
          qd(j) += a * w * std::cos(w * t + phase);
          qdd(j) -= a * w * w * std::sin(w * t + phase);
        }
      }
      const Eigen::Vector3d tau = inverse_dynamics(k, q, qd, qdd);
      s.t.push_back(t);
      s.q.push_back((q / step).array().round().matrix() * step);
      s.tau.push_back(tau + Eigen::Vector3d(noise(rng), noise(rng), noise(rng)));
    }
    return s;
  }();
  return log;
}

/// max over states across the leg's range of |f_est - f_true| / max |f_true| for the mass
/// matrix (Frobenius) and the gravity torques.
std::pair<double, double> model_errors(const ThreeLinkCoefficients<double>& est,
                                       const ThreeLinkCoefficients<double>& truth) {
  double dm = 0, dg = 0, m_scale = 0, g_scale = 0;
  for (double hip = -2.4; hip <= -0.6; hip += 0.3) {
    for (double knee = -1.5; knee <= 0.01; knee += 0.25) {
      for (double ankle = -0.5; ankle <= 0.51; ankle += 0.25) {
        const Eigen::Vector3d q(hip, knee, ankle);
        dm = std::max(dm, (mass_matrix(est, q) - mass_matrix(truth, q)).norm());
        dg = std::max(dg, (gravity(est, q) - gravity(truth, q)).norm());
        m_scale = std::max(m_scale, mass_matrix(truth, q).norm());
        g_scale = std::max(g_scale, gravity(truth, q).norm());
      }
    }
  }
  return {dm / m_scale, dg / g_scale};
}

}  // namespace

TEST_CASE("identify() recovers a 3-link leg other than the anthropometric one from its log",
          "[ident][three_link]") {
  const LegChain<double, 3> truth_chain = true_chain3();
  const ThreeLinkCoefficients<double> truth = coefficients(truth_chain);
  const ident::ParameterVector<double, 12> theta_true = ident::parameter_vector<double>(truth);
  const ThreeLinkCoefficients<double> predicted =
      coefficients(make_leg_chain3_unchecked(Subject<double>{1.75, 70},
                                             ThreeLinkOptions<double>{}));
  ident::IdentifyOptions o;  // no prior: the data alone
  const Result<ident::Identification3> r = ident::identify(session3(), o);
  REQUIRE(r.ok());
  const ident::Identification3& id = r.value();
  REQUIRE(id.parameters() == 12);
  CHECK(id.condition_number < ident::kMaxConditionNumber);
  CHECK(id.prior_mean.size() == 0);
  // Each parameter within 4 of its standard errors of the truth, and the standard errors small:
  // the estimate is unbiased and the log informative.
  for (int j = 0; j < 12; ++j) {
    INFO(ident::kParameterNames3[j] << ": " << id.theta(j) << " +- " << id.std_errors(j)
                                    << ", true " << theta_true(j));
    CHECK(std::abs(id.theta(j) - theta_true(j)) <=
          4 * id.std_errors(j) + 1e-3 * std::abs(theta_true(j)));
    CHECK(id.std_errors(j) <= 0.05 * std::abs(theta_true(j)) + 0.02);
  }
  // The residual is the torque noise (0.05 N m), filtered to the cut-off's band.
  for (int i = 0; i < 3; ++i) CHECK(id.rms_residual(i) < 0.05);
  // The identified leg's mass matrix and gravity across the range of motion: within 2 % of the
  // truth, where the anthropometric prediction is off by more.
  const auto [dm, dg] =
      model_errors(ident::three_link_coefficients<double, 12>(id.theta), truth);
  const auto [pm, pg] = model_errors(predicted, truth);
  INFO("identified: M " << dm << ", G " << dg << "; predicted: M " << pm << ", G " << pg);
  CHECK(dm < 0.02);
  CHECK(dg < 0.02);
  CHECK(pm > 0.05);
  CHECK(pg > 0.05);
  // With the subject's anthropometric prior (weight 10, 32 % relative): still near the truth.
  o.has_prior = true;
  o.prior_subject = Subject<double>{1.75, 70};
  const Result<ident::Identification3> rp = ident::identify(session3(), o);
  REQUIRE(rp.ok());
  REQUIRE(rp.value().prior_mean.size() == 12);
  const ident::ParameterVector<double, 12> mean = ident::parameter_vector<double>(predicted);
  for (int j = 0; j < 12; ++j) CHECK(rp.value().prior_mean(j) == mean(j));
  const auto [qm, qg] =
      model_errors(ident::three_link_coefficients<double, 12>(rp.value().theta), truth);
  CHECK(qm < 0.02);
  CHECK(qg < 0.02);
  // With Coulomb friction: 15 parameters, the friction that is not there found near zero.
  o.coulomb = true;
  const Result<ident::Identification3> rc = ident::identify(session3(), o);
  REQUIRE(rc.ok());
  REQUIRE(rc.value().parameters() == 15);
  for (int j = 12; j < 15; ++j) CHECK(std::abs(rc.value().theta(j)) < 0.05);
  // The prediction at a filtered sample is the regressor's.
  const ident::FilteredJointLog<3>& f = id.filtered;
  REQUIRE(f.t.size() > 100);
  const Eigen::Vector3d p = id.predicted(100, id.theta);
  CHECK((p - ident::regressor3<double>(f.q[100], f.qd[100], f.qdd[100]) *
                 ident::ParameterVector<double, 12>(id.theta))
            .norm() == 0.0);
}

TEST_CASE("A 3-link log with a bad sample is rejected naming the sample and the column",
          "[ident][three_link]") {
  ident::SessionLog3 log = session3();
  log.q[17](2) = std::nan("");
  const Result<ident::Identification3> r = ident::identify(log, ident::IdentifyOptions{});
  REQUIRE(!r.ok());
  CHECK(r.error().code == Errc::bad_row);
  CHECK(std::string(r.error().field) == "q");
  CHECK(r.error().index == 17);
  ident::SessionLog3 still = session3();
  for (Eigen::Vector3d& q : still.q) q.setConstant(-1.0);
  const Result<ident::Identification3> rs = ident::identify(still, ident::IdentifyOptions{});
  REQUIRE(!rs.ok());
  CHECK(std::string(rs.error().field) == "motion");
}

TEST_CASE("A 3-link excitation design stays inside its limits and excites the 12 parameters",
          "[ident][three_link][excitation]") {
  LegChain<double, 3> leg = make_leg_chain3_unchecked(Subject<double>{1.75, 70},
                                                      ThreeLinkOptions<double>{});
  leg.torque_limit = Eigen::Vector3d(200, 150, 100);
  const ThreeLinkCoefficients<double> k = coefficients(leg);
  ident::JointExcitationOptions<3> o;
  o.harmonics = 3;
  o.max_torque = leg.torque_limit;
  o.random_starts = 60;
  o.iterations = 1500;
  const ident::JointExcitationDesign<3> d = ident::design_excitation<3>(k, o);
  CHECK(d.violation == 0);
  CHECK(d.condition_number < 20);
  // Deterministic for a seed.
  const ident::JointExcitationDesign<3> again = ident::design_excitation<3>(k, o);
  CHECK(again.trajectory.offset == d.trajectory.offset);
  CHECK(again.condition_number == d.condition_number);
  // Checked independently of the design's own 100 points a period: at 2000 points, with the
  // range of motion, the speed limit and the inverse dynamics of the generic chain
  // (Newton-Euler), each within a small overshoot between the design's points.
  const double period = 1 / o.base_frequency;
  Eigen::Vector3d q, qd, qdd;
  double range_excess = -1, speed = 0;
  Eigen::Vector3d peak = Eigen::Vector3d::Zero();
  for (int i = 0; i < 2000; ++i) {
    d.trajectory.evaluate(period * i / 2000, q, qd, qdd);
    range_excess = std::max(range_excess, (q - o.range.upper).maxCoeff() + o.range_margin);
    range_excess = std::max(range_excess, (o.range.lower - q).maxCoeff() + o.range_margin);
    speed = std::max(speed, (qd.array() / o.max_velocity.array()).abs().maxCoeff());
    peak = peak.cwiseMax(inverse_dynamics(leg, q, qd, qdd).cwiseAbs());
  }
  CHECK(range_excess < deg_to_rad(0.1));
  CHECK(speed < 1.01);
  for (int j = 0; j < 3; ++j) CHECK(peak(j) < 0.81 * o.max_torque(j));
  // Every joint moves: each spans at least 10 degrees.
  const Result<ident::JointExcitationSamples<3>> s =
      ident::try_sample_excitation(d.trajectory, 5.0);
  REQUIRE(s.ok());
  REQUIRE(s.value().t.size() == 1001);
  Eigen::Vector3d lo = s.value().q[0], hi = lo;
  for (const Eigen::Vector3d& x : s.value().q) {
    lo = lo.cwiseMin(x);
    hi = hi.cwiseMax(x);
  }
  for (int j = 0; j < 3; ++j) CHECK(hi(j) - lo(j) > deg_to_rad(10.0));
}
