// End to end: a leg whose true parameters differ from the anthropometric prediction (inertias
// +-25..30 %, gravity terms +10 / -20 %, other friction), a logged session with 14-bit encoder
// quantisation and torque noise, then identify_log(): every parameter within 1 % of the truth,
// the standard errors consistent with the actual errors over noise seeds, and the identified
// model predicting a held-out part of the log better than the prior. Two sessions: a
// controlled one (PD + gravity compensation of the predicted model tracking the designed
// excitation inside the range of motion) and an open-loop multi-sine torque run.
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>

#include "exoleg/ident/excitation.hpp"
#include "exoleg/ident/log_identification.hpp"
#include "ident/ident_sim.hpp"

using namespace exoleg;

namespace {

using Vec7 = ident::ParameterVector<double, 7>;
constexpr double kRate = 1000;         // [Hz]
constexpr double kSeconds = 20;        // [s]
constexpr double kTorqueNoise = 0.05;  // [N m]

ident::FourierTrajectory excitation() {
  ident::ExcitationOptions o;
  o.random_starts = 40;
  o.iterations = 600;
  return ident::design_excitation(test::predicted_coefficients(), o).trajectory;
}

test::SimulatedSession controlled_session(unsigned seed) {
  static const ident::FourierTrajectory ref = excitation();
  const DynamicsCoefficients<double> model = test::predicted_coefficients();
  const DynamicsCoefficients<double> truth = make_coefficients(test::true_parameters());
  Vector2<double> q0, qd0, qdd0;
  ref.evaluate(0, q0, qd0, qdd0);
  const Vector2<double> kp(150, 40), kd(8, 1.5);  // [N m/rad], [N m s/rad]
  auto policy = [&](double t, const Vector2<double>& q, const Vector2<double>& qd) {
    Vector2<double> r, rd, rdd;
    ref.evaluate(t, r, rd, rdd);
    const Vector2<double> tau =
        inverse_dynamics(model, r, rd, rdd) + kp.cwiseProduct(r - q) + kd.cwiseProduct(rd - qd);
    return Vector2<double>(tau.cwiseMax(-15.0).cwiseMin(15.0));
  };
  return test::simulate_session(truth, make_state(q0, qd0), kRate, kSeconds, policy, kTorqueNoise,
                                seed);
}

test::SimulatedSession multisine_session(unsigned seed) {
  const DynamicsCoefficients<double> truth = make_coefficients(test::true_parameters());
  return test::simulate_session(
      truth, make_state(Vector2<double>(-kPi / 2, kPi / 2), Vector2<double>(0, 0)), kRate, kSeconds,
      [](double t, const Vector2<double>&, const Vector2<double>&) {
        return test::multisine_torque(t);
      },
      kTorqueNoise, seed);
}

/// The first `fraction` of a log.
ident::SessionLog head(const ident::SessionLog& log, double fraction) {
  ident::SessionLog h;
  const std::size_t n = static_cast<std::size_t>(fraction * static_cast<double>(log.t.size()));
  h.t.assign(log.t.begin(), log.t.begin() + static_cast<long>(n));
  h.q.assign(log.q.begin(), log.q.begin() + static_cast<long>(n));
  h.tau.assign(log.tau.begin(), log.tau.begin() + static_cast<long>(n));
  return h;
}

void check_session(test::SimulatedSession (*session)(unsigned), const char* name) {
  const Vec7 truth = ident::parameter_vector<double>(test::true_parameters());
  const Vec7 predicted =
      ident::parameter_vector<double>(base_parameters(test::predicted_coefficients()));
  const ident::Prior<double, 7> prior =
      ident::relative_prior<double, 7>(base_parameters(test::predicted_coefficients()), 10.0);
  const test::SimulatedSession s = session(1);
  // 1. The whole log, the cut-off chosen by cross-validation, with the prior.
  ident::LogIdentificationOptions<7> o;
  o.prior = &prior;
  const auto r = ident::identify_log<7>(s.log, o);
  REQUIRE(r.ok());
  const ident::Estimate<double, 7>& e = r.value().estimate;
  const double cutoff = r.value().filtered.cutoff_hz;
  INFO(name << ": cut-off " << cutoff << " Hz, condition number " << e.condition_number);
  const Vec7 rel = (e.theta - truth).cwiseQuotient(truth).cwiseAbs();
  for (int j = 0; j < 7; ++j) {
    INFO(ident::kParameterNames[j] << " " << e.theta(j) << " truth " << truth(j) << " error "
                                   << 100 * rel(j) << " % (std error "
                                   << 100 * e.std_errors(j) / truth(j) << " %)");
    CHECK(rel(j) < 0.01);
  }
  CHECK(e.rms_residual.maxCoeff() < 2 * kTorqueNoise);
  // 2. The standard errors against the actual errors over noise seeds (same cut-off).
  constexpr int kSeeds = 6;
  Vec7 z2 = Vec7::Zero();
  o.cutoff_hz = cutoff;
  for (int seed = 2; seed < 2 + kSeeds; ++seed) {
    const auto rs = ident::identify_log<7>(session(static_cast<unsigned>(seed)).log, o);
    REQUIRE(rs.ok());
    const Vec7 z =
        (rs.value().estimate.theta - truth).cwiseQuotient(rs.value().estimate.std_errors);
    z2 += z.cwiseProduct(z);
  }
  // Consistent: the root mean square of (error / standard error) over all parameters and seeds
  // is of order one (chi-square with 42 degrees of freedom: 0.6 .. 1.5 at 99.9 % for exact
  // errors; up to 3 allowed for the differentiation's own bias).
  const double rms_z = std::sqrt(z2.sum() / (7 * kSeeds));
  INFO(name << ": rms(error / std error) = " << rms_z);
  CHECK(rms_z > 0.5);
  CHECK(rms_z < 3.0);
  // 3. Held out: fitted on the first 70 %, the last 30 % predicted better than by the prior.
  ident::LogIdentificationOptions<7> oh;
  oh.prior = &prior;
  oh.cutoff_hz = cutoff;
  const auto rh = ident::identify_log<7>(head(s.log, 0.7), oh);
  REQUIRE(rh.ok());
  const ident::FilteredLog all = ident::filter_log(s.log, cutoff);
  const double t_split =
      s.log.t[static_cast<std::size_t>(0.7 * static_cast<double>(s.log.t.size()))];
  auto later = [&](std::size_t i) { return all.t[i] >= t_split; };
  const double err_fit = ident::prediction_error<7>(all, rh.value().estimate.theta, later);
  const double err_prior = ident::prediction_error<7>(all, predicted, later);
  INFO(name << ": held-out squared error " << err_fit << " (prior " << err_prior << ")");
  CHECK(err_fit < 0.1 * err_prior);
}

}  // namespace

TEST_CASE("The zero-phase Butterworth filter: unit DC gain, -6 dB at the cut-off, no lag",
          "[ident][filter]") {
  const double fs = 1000, fc = 10;
  for (double f : {0.0, 2.0, 5.0, 10.0, 20.0}) {
    std::vector<Vector2<double>> x;
    for (int i = 0; i < 4000; ++i) {
      const double t = i / fs;
      x.emplace_back(1.5 + std::cos(2 * kPi * f * t), std::sin(2 * kPi * f * t));
    }
    const auto y = ident::filtfilt(x, fc, fs);
    // In the middle of the record: y = 1.5 + g cos (zero phase), g = 1 / (1 + (f / fc)^8).
    const double g = 1 / (1 + std::pow(f / fc, 8));
    double worst = 0;
    for (int i = 1000; i < 3000; ++i) {
      const double t = i / fs;
      const Vector2<double> want(1.5 + g * std::cos(2 * kPi * f * t),
                                 g * std::sin(2 * kPi * f * t));
      worst = std::max(worst, (y[static_cast<std::size_t>(i)] - want).cwiseAbs().maxCoeff());
    }
    INFO("f = " << f << " Hz");
    CHECK(worst < 2e-3);
  }
  CHECK(ident::decimation(10, 1000) == 50);
  CHECK(ident::filter_length(10, 1000) == 200);
}

TEST_CASE("Identification of a controlled session inside the range of motion",
          "[ident][e2e][controlled]") {
  check_session(controlled_session, "controlled");
}

TEST_CASE("Identification of an open-loop multi-sine torque run", "[ident][e2e][multisine]") {
  check_session(multisine_session, "multisine");
}

TEST_CASE("Bad logs are rejected with the field that is wrong", "[ident][e2e]") {
  test::SimulatedSession s = multisine_session(1);
  ident::SessionLog few = head(s.log, 0.005);
  CHECK(ident::validate(few).field == std::string("samples"));
  CHECK(ident::validate(few).code == Errc::out_of_range);
  CHECK(ident::validate(few).value == Approx(static_cast<double>(few.t.size())));
  // A bad row: Errc::bad_row, its sample in `index` (a row, from 0), its column in `field`.
  ident::SessionLog back = s.log;
  back.t[500] = back.t[499];
  const Error eb = ident::validate(back);
  CHECK(eb.code == Errc::bad_row);
  CHECK(eb.field == std::string("t"));
  CHECK(eb.index == 500);
  CHECK(eb.index_kind == IndexKind::row);
  CHECK(eb.value == back.t[500]);
  CHECK(eb.min == back.t[499]);
  ident::SessionLog nan = s.log;
  nan.tau[100](1) = std::nan("");
  const Error en = ident::validate(nan);
  CHECK(en.code == Errc::bad_row);
  CHECK(en.field == std::string("tau"));
  CHECK(en.index == 100);
  CHECK(std::isnan(en.value));
  ident::SessionLog inf = s.log;
  inf.q[7](0) = -std::numeric_limits<double>::infinity();
  CHECK(ident::validate(inf).field == std::string("q"));
  CHECK(ident::validate(inf).index == 7);
  // One sample 5 % late: the interval before it is too long, found at that row.
  ident::SessionLog jitter = s.log;
  const double dt = s.log.t[1] - s.log.t[0];
  jitter.t[300] += 0.05 * dt;
  const Error ej = ident::validate(jitter);
  CHECK(ej.code == Errc::bad_row);
  CHECK(ej.field == std::string("dt"));
  CHECK(ej.index == 300);
  CHECK(ej.value == Approx(1.05 * dt).epsilon(1e-6));
  CHECK(ej.max < ej.value);
  CHECK(to_string(ej).find("dt of row 300") == 0);
  // Columns of different lengths: the column named, its length against t's.
  ident::SessionLog shorter = s.log;
  shorter.tau.pop_back();
  const Error ec = ident::validate(shorter);
  CHECK(ec.code == Errc::out_of_range);
  CHECK(ec.field == std::string("tau"));
  CHECK(ec.value == Approx(static_cast<double>(s.log.t.size() - 1)));
  CHECK(ec.min == Approx(static_cast<double>(s.log.t.size())));
  CHECK(ec.index_kind == IndexKind::none);
  ident::SessionLog still = s.log;
  for (auto& q : still.q) q = Vector2<double>(-1.0, 1.5);
  CHECK(ident::validate(still).field == std::string("motion"));
  CHECK(ident::validate(still).min < ident::validate(still).max);
  // A log that moves only the ankle: without a prior the condition number is over the limit.
  ident::SessionLog ankle = s.log;
  for (std::size_t i = 0; i < ankle.q.size(); ++i) ankle.q[i](0) = -kPi / 2;
  const auto r = ident::identify_log<7>(ankle, {});
  REQUIRE_FALSE(r.ok());
  CHECK(r.error().field == std::string("regressor"));
}
