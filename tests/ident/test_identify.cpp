// ident::identify (ident/identify.hpp), the one entry point of `exoleg identify` and Python's
// exoleg.identify, against identify_log<P> called with the prior built by hand; the options'
// checks; and the excitation's options and samples (ident/excitation.hpp).
#include <catch2/catch.hpp>
#include <cmath>

#include "exoleg/ident/excitation.hpp"
#include "exoleg/ident/identify.hpp"
#include "ident/ident_sim.hpp"

using namespace exoleg;

namespace {

/// A 10 s open-loop multi-sine run of a leg other than the prior's subject.
const ident::SessionLog& session() {
  static const test::SimulatedSession s = test::simulate_session(
      make_coefficients(test::true_parameters()), hanging_rest<double>(), 500, 10,
      [](double t, const Vector2<double>&, const Vector2<double>&) {
        return test::multisine_torque(t);
      },
      0.02, 7);
  return s.log;
}

}  // namespace

TEST_CASE("identify() is identify_log with the subject's relative prior", "[ident]") {
  const Subject<double> subject{1.75, 70};
  const BaseParameters<double> mean =
      base_parameters(coefficients(make_leg_model(subject, ModelOptions<double>{})));
  for (const bool coulomb : {false, true}) {
    ident::IdentifyOptions o;
    o.has_prior = true;
    o.prior_subject = subject;
    o.prior_weight = 4;
    o.coulomb = coulomb;
    o.cutoff_hz = 8;
    const Result<ident::Identification> r = ident::identify(session(), o);
    REQUIRE(r.ok());
    const ident::Identification& id = r.value();
    auto check = [&](const auto& direct, const auto& prior) {
      REQUIRE(direct.ok());
      const auto& e = direct.value().estimate;
      REQUIRE(id.parameters() == e.theta.size());
      for (Eigen::Index j = 0; j < e.theta.size(); ++j) {
        CHECK(id.theta(j) == e.theta(j));
        CHECK(id.std_errors(j) == e.std_errors(j));
        CHECK(id.prior_mean(j) == prior.mean(j));
      }
      CHECK(id.samples == e.samples);
      CHECK(id.condition_number == e.condition_number);
      CHECK(id.rms_residual == e.rms_residual);
    };
    if (coulomb) {
      const auto prior = ident::relative_prior<double, 9>(mean, 4.0);
      ident::LogIdentificationOptions<9> lo;
      lo.cutoff_hz = 8;
      lo.prior = &prior;
      check(ident::identify_log<9>(session(), lo), prior);
    } else {
      const auto prior = ident::relative_prior<double, 7>(mean, 4.0);
      ident::LogIdentificationOptions<7> lo;
      lo.cutoff_hz = 8;
      lo.prior = &prior;
      check(ident::identify_log<7>(session(), lo), prior);
    }
  }
  // Without a prior (or with weight 0): no prior mean, the estimate of identify_log<7> alone.
  ident::IdentifyOptions none;
  none.cutoff_hz = 8;
  const Result<ident::Identification> r = ident::identify(session(), none);
  ident::LogIdentificationOptions<7> lo;
  lo.cutoff_hz = 8;
  const auto direct = ident::identify_log<7>(session(), lo);
  REQUIRE(r.ok());
  REQUIRE(direct.ok());
  CHECK(r.value().prior_mean.size() == 0);
  CHECK(r.value().theta == Eigen::VectorXd(direct.value().estimate.theta));
}

TEST_CASE("identify() rejects its options before the log", "[ident]") {
  ident::IdentifyOptions o;
  o.prior_weight = -1;
  Result<ident::Identification> r = ident::identify(session(), o);
  REQUIRE_FALSE(r.ok());
  CHECK(std::string(r.error().field) == "prior_weight");
  o.prior_weight = 10;
  o.has_prior = true;
  o.prior_subject = Subject<double>{3.0, 70};
  r = ident::identify(session(), o);
  REQUIRE_FALSE(r.ok());
  CHECK(std::string(r.error().field) == "height");
  o.prior_subject = Subject<double>{1.75, 70};
  o.cutoff_hz = 1e6;  // beyond a quarter of the 500 Hz sampling rate
  r = ident::identify(session(), o);
  REQUIRE_FALSE(r.ok());
  CHECK(std::string(r.error().field) == "cutoff");
}

TEST_CASE("Excitation options are checked and a design is sampled at 200 Hz", "[ident]") {
  ident::ExcitationOptions o;
  CHECK_FALSE(ident::validate(o));
  o.harmonics = 0;
  CHECK(std::string(ident::validate(o).field) == "harmonics");
  o.harmonics = 21;
  CHECK(ident::validate(o).code == Errc::out_of_range);
  o.harmonics = 3;
  o.base_frequency = 2.5;
  CHECK(std::string(ident::validate(o).field) == "base_frequency");
  o.base_frequency = std::nan("");
  CHECK(ident::validate(o).code == Errc::not_finite);

  ident::FourierTrajectory tr;
  tr.base_frequency = 0.25;
  tr.offset = Vector2<double>(-1.0, 1.5);
  tr.a.emplace_back(0.2, 0.1);
  tr.b.emplace_back(-0.1, 0.3);
  const Result<ident::ExcitationSamples> s = ident::try_sample_excitation(tr, 2.5);
  REQUIRE(s.ok());
  REQUIRE(s.value().t.size() == 501);  // 0, 1/200, ..., 2.5 s
  for (std::size_t i = 0; i < s.value().t.size(); i += 50) {
    const double t = static_cast<double>(i) / 200;
    CHECK(s.value().t[i] == t);
    Vector2<double> q, qd, qdd;
    tr.evaluate(t, q, qd, qdd);
    CHECK(s.value().q[i] == q);
  }
  CHECK(std::string(ident::try_sample_excitation(tr, 0.5).error().field) == "duration");
  CHECK_FALSE(ident::try_sample_excitation(tr, 4000).ok());
}
