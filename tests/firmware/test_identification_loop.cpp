// The firmware loop's on-line identification (firmware/core/parameter_estimator.hpp, issue 14)
// on the host: the exact loop the firmware runs (float, FastTrig) drives a simulated leg whose
// true parameters differ from the loop's anthropometric model; the angles it reads are
// quantised like a 14-bit encoder. The float RLS must find the true leg's base parameters.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>

#include "apps/session_setup.hpp"
#include "exoleg/sim/rk4.hpp"
#include "mock_context.hpp"

using namespace exoleg;
using namespace exoleg::fw;

namespace {

using Context = exoleg::test::MockContext<float>;

/// An exciting therapy: each joint a sum of two (1 - cos) terms at incommensurate frequencies,
/// starting at rest from the seated rest posture, inside the seated range of motion.
struct TwoToneTherapy {
  [[nodiscard]] control::Reference<float> at(std::uint32_t tick, const float& dt) const noexcept {
    const double t = static_cast<double>(tick) * static_cast<double>(dt);
    const double amp[4] = {0.25, 0.12, 0.12, -0.2};  // [rad]
    const double hz[4] = {0.31, 0.73, 0.53, 1.13};   // [Hz]
    const double base[2] = {-kPi / 2, kPi / 2};
    control::Reference<float> r;
    for (int j = 0; j < 2; ++j) {
      double q = base[j];
      double qd = 0.0;
      double qdd = 0.0;
      for (int h = 2 * j; h < 2 * j + 2; ++h) {
        const double w = kTwoPi * hz[h];
        q += amp[h] * (1.0 - std::cos(w * t));
        qd += amp[h] * w * std::sin(w * t);
        qdd += amp[h] * w * w * std::cos(w * t);
      }
      r.q(j) = static_cast<float>(q);
      r.qd(j) = static_cast<float>(qd);
      r.qdd(j) = static_cast<float>(qdd);
    }
    return r;
  }
};

using Loop = MotorLoop<Context, control::PdGravity<float>, TwoToneTherapy, float, FastTrig>;

/// 14-bit encoder: 2 pi / 2^14 per count.
float quantise(double angle) {
  const double lsb = kTwoPi / 16384.0;
  return static_cast<float>(std::round(angle / lsb) * lsb);
}

struct Run {
  BaseParameters<double> truth;
  BaseParameters<double> prior;
  BaseParameters<float> estimate;
  std::uint32_t updates = 0;
  Mode mode = Mode::starting;
  FaultCode fault = 0;
  std::uint32_t fault_tick = 0;
};

/// `seconds` of the therapy at 1 kHz on the true leg (double, the library's RK4 on the true
/// coefficients, zero-order hold of the command), identification as configured.
Run session(bool identify, double seconds) {
  sil::Setup<float, FastTrig> setup;
  REQUIRE(sil::make_setup(setup));
  setup.config.identification.enabled = identify;
  // A 14-bit encoder repeats readings below 0.38 rad/s (one count per tick): the stuck check
  // applies above about 2.5 counts per tick.
  setup.config.stuck_speed = 1.0f;
  setup.config.identification.rls.forgetting = 0.99995f;  // memory ~ 20 s
  // The true leg: the anthropometric prediction off by up to 30 % and other friction.
  const Result<LegModel<double>> nominal = try_make_leg_model<double>(Subject<double>{1.75, 75.0});
  REQUIRE(nominal.ok());
  Run out;
  out.prior = base_parameters(make_coefficients(nominal.value()));
  out.truth = out.prior;
  out.truth.k1 *= 1.25;
  out.truth.k4 *= 0.8;
  out.truth.k5 *= 1.3;
  out.truth.g1 *= 1.1;
  out.truth.g2 *= 0.9;
  out.truth.b1 = 2.0 * out.prior.b1 + 0.3;
  out.truth.b2 = 0.5 * out.prior.b2 + 0.05;
  const Result<DynamicsCoefficients<double>> k = try_make_coefficients(out.truth);
  REQUIRE(k.ok());
  const DynamicsCoefficients<double> leg = k.value();

  Context ctx;
  Loop loop(ctx, setup.model, setup.controller, TwoToneTherapy{}, setup.config);
  State<double> x;
  x << -kPi / 2, 0.0, kPi / 2, 0.0;
  const double dt = 1e-3;
  const auto f = [&leg](double, const State<double>& s, const Vector2<double>& u) noexcept {
    return state_derivative(leg, s, u);
  };
  const auto ticks = static_cast<std::uint32_t>(seconds / dt);
  for (std::uint32_t i = 0; i < ticks; ++i) {
    ctx.next = Vector2<float>(quantise(x(0)), quantise(x(2)));
    loop.ISR_tick();
    if (loop.status().mode == Mode::fault) break;
    x = rk4_step(f, 0.0, x, Vector2<double>(ctx.torque.cast<double>()), dt);
  }
  out.estimate = loop.parameter_estimator().parameters();
  out.updates = loop.parameter_estimator().updates();
  out.mode = loop.status().mode;
  out.fault = loop.status().fault;
  out.fault_tick = loop.status().fault_tick;
  return out;
}

}  // namespace

TEST_CASE(
    "Firmware loop RLS (float, FastTrig, 14-bit encoder): converges to the true leg's base "
    "parameters from a 30 % wrong anthropometric prior",
    "[firmware][ident]") {
  const Run r = session(true, 40.0);
  INFO("fault " << int(r.fault) << " at tick " << r.fault_tick);
  REQUIRE(r.mode == Mode::running);
  REQUIRE(r.updates > 39000u);
  const double truth[7] = {r.truth.k1, r.truth.k4, r.truth.k5, r.truth.g1,
                           r.truth.g2, r.truth.b1, r.truth.b2};
  const double prior[7] = {r.prior.k1, r.prior.k4, r.prior.k5, r.prior.g1,
                           r.prior.g2, r.prior.b1, r.prior.b2};
  const float est[7] = {r.estimate.k1, r.estimate.k4, r.estimate.k5, r.estimate.g1,
                        r.estimate.g2, r.estimate.b1, r.estimate.b2};  // the firmware's float
  for (int i = 0; i < 7; ++i) {
    const double err = std::abs(static_cast<double>(est[i]) - truth[i]) / std::abs(truth[i]);
    const double prior_err = std::abs(prior[i] - truth[i]) / std::abs(truth[i]);
    INFO(ident::kParameterNames[i] << ": truth " << truth[i] << ", prior " << prior[i]
                                   << ", estimate " << est[i] << ", relative error " << err);
    CHECK(err < 0.05);
    CHECK(err < 0.25 * prior_err);
  }
}

TEST_CASE("Firmware loop: identification is off by default and then never updates",
          "[firmware][ident]") {
  REQUIRE_FALSE(LoopConfig<float>{}.identification.enabled);
  const Run r = session(false, 2.0);
  INFO("fault " << int(r.fault) << " at tick " << r.fault_tick);
  REQUIRE(r.mode == Mode::running);
  REQUIRE(r.updates == 0u);
  CHECK(static_cast<double>(r.estimate.k1) == Approx(r.prior.k1).epsilon(1e-6));
}
