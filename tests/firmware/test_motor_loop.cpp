// The portable loop core (firmware/core/motor_loop.hpp) on the host with a mock context:
// robustness to any sensor value, fault latching in one tick, saturation, and the SIL session.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>

#include "exoleg/sim/rk4.hpp"
#include "apps/session_setup.hpp"
#include "mock_context.hpp"
#include "support/sanitizers.hpp"

using namespace exoleg;
using namespace exoleg::fw;

namespace {

using exoleg::test::MockContext;

template <class Scalar, class Trig>
using MockLoop = MotorLoop<MockContext<Scalar>, control::PdGravity<Scalar>,
                           KneeSineTherapy<Scalar, Trig>, Scalar, Trig>;

/// The SIL session's set-up (apps/session_setup.hpp) in float with FastTrig, and its loop on a
/// mock context: what the single-tick tests start from.
struct SilLoop {
  sil::Setup<float, FastTrig> setup = made_setup();
  MockContext<float> ctx;
  MockLoop<float, FastTrig> loop{ctx, setup.model, setup.controller, setup.therapy, setup.config};

  static sil::Setup<float, FastTrig> made_setup() {
    sil::Setup<float, FastTrig> s;
    REQUIRE(sil::make_setup(s));
    return s;
  }
};

constexpr FaultCode kNotFinite = code(Fault::sensor_not_finite);
bool is_range_fault(FaultCode f) {
  return f == code(Fault::knee_out_of_range) || f == code(Fault::ankle_out_of_range);
}

enum class Feed { smooth, random_in_box, random_wild, nan, inf, extreme, stuck };

}  // namespace

namespace {

/// The soak: 10^7 ticks (float, FastTrig; 10^6 under the dev preset's sanitizers, which make
/// the loop ten times slower) in episodes of smooth, random, extreme, NaN,
/// infinite and repeated readings; with `identify`, the on-line identification
/// (LoopConfig::identification, core/parameter_estimator.hpp) runs in every running tick and
/// its estimate must stay finite through all of them.
void soak(bool identify) {
  using Scalar = float;
  sil::Setup<Scalar, FastTrig> setup;
  REQUIRE(sil::make_setup(setup));
  setup.config.identification.enabled = identify;
  // The readings here do not follow the reference: without the tracking and saturation timers
  // the loop keeps running on them, so that most ticks exercise the controller and the
  // prediction, not the latched path.
  setup.config.safety.check_tracking = false;
  setup.config.safety.check_saturation = false;
  MockContext<Scalar> ctx;
  MockLoop<Scalar, FastTrig> loop(ctx, setup.model, setup.controller, setup.therapy, setup.config);
  // The supervisor's box: range of motion plus its margin.
  const Scalar margin = setup.config.safety.range_margin;
  const Vector2<Scalar> lo = setup.config.safety.range.lower.array() - margin;
  const Vector2<Scalar> hi = setup.config.safety.range.upper.array() + margin;
  const Vector2<Scalar> limit = setup.model.torque_limit;

  std::mt19937 rng(2024u);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const Scalar nan = std::numeric_limits<Scalar>::quiet_NaN();
  const Scalar inf = std::numeric_limits<Scalar>::infinity();
  const Scalar extremes[] = {std::numeric_limits<Scalar>::max(),
                             -std::numeric_limits<Scalar>::max(),
                             Scalar(1e30),
                             Scalar(-1e30),
                             std::numeric_limits<Scalar>::denorm_min(),
                             -std::numeric_limits<Scalar>::denorm_min(),
                             Scalar(4),
                             Scalar(-4)};

  const std::uint64_t total = test::kSanitized ? 1000000 : 10000000;
  std::uint64_t ticks = 0;
  std::uint64_t faults = 0;
  std::uint64_t running_ticks = 0;
  while (ticks < total) {
    loop.reset();
    // An episode: mostly valid readings, then possibly a bad one, then more readings.
    const auto length = static_cast<std::uint32_t>(1 + unit(rng) * 3000);
    const auto bad_at = static_cast<std::uint32_t>(unit(rng) * length * 1.5);
    const double phase = unit(rng) * 6.28;
    const double speed = 0.2 + unit(rng) * 3.0;  // [rad/s] of the smooth motion
    Feed mode = Feed::smooth;
    const double pick = unit(rng);
    Feed bad = pick < 0.2    ? Feed::nan
               : pick < 0.35 ? Feed::inf
               : pick < 0.5  ? Feed::extreme
               : pick < 0.65 ? Feed::stuck
               : pick < 0.8  ? Feed::random_wild
                             : Feed::random_in_box;
    bool latched = false;
    std::uint32_t latched_at = 0;
    Vector2<Scalar> prev = Vector2<Scalar>::Zero();
    for (std::uint32_t k = 0; k < length && ticks < total; ++k, ++ticks) {
      mode = k >= bad_at ? bad : Feed::smooth;
      Vector2<Scalar> q;
      // Smooth motion inside the box (centre +- 40% of its width).
      for (int i = 0; i < 2; ++i) {
        const double c = 0.5 * (static_cast<double>(lo(i)) + static_cast<double>(hi(i)));
        const double w = static_cast<double>(hi(i) - lo(i));
        q(i) = static_cast<Scalar>(c + 0.4 * w * std::sin(phase + speed * 1e-3 * k / (0.4 * w)));
      }
      const int j = unit(rng) < 0.5 ? 0 : 1;
      bool expect_not_finite = false;
      bool expect_out_of_range = false;
      switch (mode) {
        case Feed::smooth:
          break;
        case Feed::random_in_box:
          for (int i = 0; i < 2; ++i) {
            q(i) = lo(i) + static_cast<Scalar>(unit(rng)) * (hi(i) - lo(i));
          }
          break;
        case Feed::random_wild:
          q(j) = static_cast<Scalar>((unit(rng) - 0.5) * 20.0);
          expect_out_of_range = !(q(j) >= lo(j) && q(j) <= hi(j));
          break;
        case Feed::nan:
          q(j) = nan;
          expect_not_finite = true;
          break;
        case Feed::inf:
          q(j) = unit(rng) < 0.5 ? inf : -inf;
          expect_not_finite = true;
          break;
        case Feed::extreme:
          q(j) = extremes[static_cast<int>(unit(rng) * 8) % 8];
          expect_out_of_range = !(q(j) >= lo(j) && q(j) <= hi(j));
          break;
        case Feed::stuck:
          if (k > 0) q = prev;
          break;
      }
      ctx.next = q;
      const std::uint64_t before = ctx.commands;
      loop.ISR_tick();
      const TickStatus<Scalar>& st = loop.status();
      // Exactly one command per tick, finite and within the limit.
      REQUIRE(ctx.commands == before + 1);
      for (int i = 0; i < 2; ++i) {
        REQUIRE(std::isfinite(ctx.torque(i)));
        REQUIRE(std::abs(ctx.torque(i)) <= limit(i));
      }
      if (!latched && st.mode == Mode::fault) {
        latched = true;
        latched_at = k;
        ++faults;
        REQUIRE(st.fault_tick == k);
      }
      if (!latched) ++running_ticks;
      if (latched) {
        REQUIRE(ctx.torque(0) == 0.0f);
        REQUIRE(ctx.torque(1) == 0.0f);
      }
      // A bad reading latches its fault in the tick that shows it (unless an earlier one did).
      // An out-of-range jump as large as FLT_MAX makes the velocity estimate infinite, which
      // the supervisor checks first: not finite is then the right answer too.
      if (expect_not_finite && (!latched || latched_at == k)) {
        REQUIRE(latched);
        REQUIRE(st.fault == kNotFinite);
      }
      if (expect_out_of_range && (!latched || latched_at == k)) {
        REQUIRE(latched);
        REQUIRE((is_range_fault(st.fault) || st.fault == kNotFinite));
      }
      // The estimate (identification on) or the prior it keeps (off) is finite in every tick.
      REQUIRE(loop.parameter_estimator().theta().allFinite());
      prev = q;
    }
  }
  CHECK(faults > total / 10000);
  CHECK(running_ticks > total / 10);
  // The estimator ran: off, it never updates; on, in most running ticks (not while its filter
  // settles after each reset, nor for a sample the RLS rejects).
  const std::uint32_t updates = loop.parameter_estimator().updates();
  if (identify) {
    CHECK(updates > running_ticks / 4);
  } else {
    CHECK(updates == 0);
  }
}

}  // namespace

TEST_CASE(
    "10^7 ticks (10^6 sanitized) of random, extreme, NaN and infinite readings: torque always "
    "finite and limited, every fault latched in the tick that shows it",
    "[firmware][loop][slow]") {
  soak(false);
}

TEST_CASE(
    "10^7 ticks (10^6 sanitized) of random, extreme, NaN and infinite readings with the on-line "
    "identification and the fast trigonometry: the same, and the parameter estimate stays finite",
    "[firmware][loop][ident][slow]") {
  soak(true);
}

TEST_CASE("A stuck encoder latches in the first tick that repeats a reading while moving",
          "[firmware][loop]") {
  SilLoop f;
  auto& [setup, ctx, loop] = f;
  // Knee moving at 1 rad/s, well above stuck_speed = 0.1 rad/s.
  for (int k = 0; k < 50; ++k) {
    ctx.next = Vector2<float>(-1.5f + 1e-3f * static_cast<float>(k), 1.57f);
    loop.ISR_tick();
    REQUIRE(loop.status().mode == Mode::running);
  }
  loop.ISR_tick();  // the same reading again
  REQUIRE(loop.status().mode == Mode::fault);
  REQUIRE(loop.status().fault == code(FirmwareFault::encoder_stuck));
  REQUIRE(loop.status().fault_tick == 50);
  REQUIRE(ctx.torque.isZero());
  // A leg at rest repeats its reading legitimately: no fault.
  loop.reset();
  for (int k = 0; k < 50; ++k) {
    ctx.next = Vector2<float>(-1.5f, 1.57f);
    loop.ISR_tick();
    REQUIRE(loop.status().mode == Mode::running);
  }
}

TEST_CASE("The latched fault survives valid readings and reset clears it", "[firmware][loop]") {
  SilLoop f;
  auto& [setup, ctx, loop] = f;
  ctx.next = Vector2<float>(-1.5f, 1.57f);
  loop.ISR_tick();
  REQUIRE(loop.status().mode == Mode::running);
  ctx.next(1) = std::numeric_limits<float>::quiet_NaN();
  loop.ISR_tick();
  REQUIRE(loop.status().fault == kNotFinite);
  ctx.next = Vector2<float>(-1.5f, 1.57f);
  for (int k = 0; k < 100; ++k) {
    loop.ISR_tick();
    REQUIRE(loop.status().mode == Mode::fault);
    REQUIRE(ctx.torque.isZero());
  }
  loop.reset();
  loop.ISR_tick();
  REQUIRE(loop.status().mode == Mode::running);
}

TEST_CASE("Saturation: a large tracking error commands exactly the torque limit",
          "[firmware][loop]") {
  SilLoop f;
  auto& [setup, ctx, loop] = f;
  // Reference starts at theta1 = -pi/2; the knee read at -2.3 rad: Kp * 0.73 = 146 N m wanted.
  ctx.next = Vector2<float>(-2.3f, 1.57f);
  loop.ISR_tick();
  REQUIRE(loop.status().mode == Mode::running);
  REQUIRE(ctx.torque(0) == setup.model.torque_limit(0));
}

TEST_CASE(
    "SIL session on the host in float with FastTrig: meets its limits, latches each injection",
    "[firmware][sil]") {
  // The float/FastTrig session (what the firmware runs) meets the limits and every injection
  // latches its fault in the injection tick (the double session: tests/firmware/CMakeLists.txt).
  for (int inj = 0; inj <= 3; ++inj) {
    sil::Setup<float, FastTrig> sf;
    REQUIRE(sil::make_setup(sf));
    const auto kernel = DynamicsKernel<float, FastTrig>::make(sf.model);
    const sil::Summary<float> f = sil::run<float, FastTrig>(
        sf, static_cast<sil::Injection>(inj),
        [&kernel](const State<float>& x, const Vector2<float>& t, float dt) {
          return exoleg::rk4_step(kernel, x, t, dt);
        },
        [](const sil::Sample<float>&) {},
        [](sil::SessionLoop<float, FastTrig>& l) { l.ISR_tick(); });
    INFO("injection " << inj);
    REQUIRE(
        f.exit_code ==
        (inj == 0 ? 0 : static_cast<int>(sil::expected_fault(static_cast<sil::Injection>(inj)))));
    if (inj != 0) REQUIRE(f.fault_tick == sil::kInjectTick);
  }
}

TEST_CASE("The loop at 10 kHz: same configuration in physical units, same tracking",
          "[firmware][loop]") {
  // 2 s of the SIL therapy at dt = 0.1 ms on a leg integrated by the library in double; the
  // loop in float with FastTrig and in double with StdTrig. Tracking within the SIL limits,
  // no fault (in particular no false stuck-encoder fault: 0.1 rad/s is now 1e-5 rad a tick).
  auto run = [](auto scalar_tag, auto trig_tag) {
    using Scalar = decltype(scalar_tag);
    using Trig = decltype(trig_tag);
    sil::Setup<Scalar, Trig> setup;
    REQUIRE(sil::make_setup(setup));
    setup.config.dt = Scalar(1e-4);
    const LegModel<double> leg = setup.model.template cast<double>();
    sil::SilContext<Scalar> ctx;
    sil::SessionLoop<Scalar, Trig> loop(ctx, setup.model, setup.controller, setup.therapy,
                                        setup.config);
    State<double> x = setup.x0.template cast<double>();
    auto f = [&leg](double, const State<double>& s, const Vector2<double>& u) {
      return state_derivative(leg, s, u);
    };
    double sq = 0.0;
    const int ticks = 20000;
    for (int k = 0; k < ticks; ++k) {
      ctx.leg_angles = Vector2<Scalar>(static_cast<Scalar>(x(0)), static_cast<Scalar>(x(2)));
      loop.ISR_tick();
      REQUIRE(loop.status().mode == Mode::running);
      const double e = static_cast<double>(loop.status().reference.q(0) - loop.status().q(0));
      sq += e * e;
      x = rk4_step(f, 0.0, x, ctx.torque.template cast<double>(), 1e-4);
    }
    return std::sqrt(sq / ticks);
  };
  const double rms_float = run(float{}, FastTrig{});
  const double rms_double = run(double{}, StdTrig{});
  INFO("RMS knee error float " << rms_float << " double " << rms_double);
  REQUIRE(rms_float <= sil::kMaxRmsKneeError);
  REQUIRE(rms_double <= sil::kMaxRmsKneeError);
  REQUIRE(std::abs(rms_float - rms_double) <= 1e-4);
}
