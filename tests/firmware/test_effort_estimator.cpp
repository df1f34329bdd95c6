// The effort estimate (firmware/core/effort_estimator.hpp) recovers a patient torque it was
// never told, on a leg simulated by the library's own dynamics and RK4.
#include <catch2/catch.hpp>

#include "core/effort_estimator.hpp"
#include "core/velocity_estimator.hpp"
#include "exoleg/sim/rk4.hpp"
#include "support/test_support.hpp"

using namespace exoleg;
using namespace exoleg::fw;

namespace {

/// Runs `ticks` of the estimator on a leg that moves under a known motor torque (a slow PD
/// around a swinging set point) plus the patient's constant torque; returns the final
/// estimate in Scalar's precision. given_trig: predict() from the trigonometry evaluated by the
/// caller (as MotorLoop does) instead of its own.
template <class Scalar, class Trig>
Vector2<double> estimate(const Vector2<double>& patient, int ticks, bool given_trig = false) {
  const LegModel<double> md = test::paper_model<double>();
  const double dt = 1e-3;
  const auto kernel = DynamicsKernel<Scalar, Trig>::make(md.cast<Scalar>());
  EffortEstimator<Scalar, Trig> effort(kernel, Scalar(dt), Scalar(0.0125));
  VelocityEstimator<Scalar> velocity(Scalar(dt), Scalar(1));
  auto f = [&md](double, const State<double>& x, const Vector2<double>& u) {
    return state_derivative(md, x, u);
  };
  State<double> x;
  x << -1.4, 0.0, 1.5, 0.0;
  velocity.reset(Vector2<Scalar>(static_cast<Scalar>(x(0)), static_cast<Scalar>(x(2))));
  Vector2<double> out = Vector2<double>::Zero();
  for (int k = 0; k < ticks; ++k) {
    const Vector2<Scalar> q(static_cast<Scalar>(x(0)), static_cast<Scalar>(x(2)));
    const Vector2<Scalar> qd = velocity.update(q);
    out = effort.update(qd).template cast<double>();
    // The motor: gravity compensation plus a PD towards a set point that moves slowly.
    const double target = -1.4 + 0.3 * std::sin(kTwoPi * 0.3 * k * dt);
    const Vector2<double> qv = angles(x);
    const Vector2<double> tau =
        gravity(md, qv) +
        Vector2<double>(80.0 * (target - qv(0)) - 8.0 * x(1), 10.0 * (1.5 - qv(1)) - 0.5 * x(3));
    if (given_trig) {
      using Kernel = DynamicsKernel<Scalar, Trig>;
      effort.predict(make_state(q, qd), Kernel::trig_of(q(0), q(1)), tau.cast<Scalar>());
    } else {
      effort.predict(make_state(q, qd), tau.cast<Scalar>());
    }
    x = rk4_step(f, 0.0, x, Vector2<double>(tau + patient), dt);
  }
  return out;
}

}  // namespace

TEST_CASE("Effort estimate finds a constant patient torque (double, StdTrig)",
          "[firmware][effort]") {
  for (const Vector2<double>& p :
       {Vector2<double>(0.5, 0.1), Vector2<double>(-1.0, 0.3), Vector2<double>(0.0, 0.0)}) {
    const Vector2<double> e = estimate<double, StdTrig>(p, 3000);
    INFO("patient " << p.transpose() << " estimate " << e.transpose());
    // The dt/2 lag of the backward difference cancels only to first order: 1e-2 N m is 2 %
    // of the smallest non-zero torque here.
    REQUIRE(std::abs(e(0) - p(0)) <= 1e-2);
    REQUIRE(std::abs(e(1) - p(1)) <= 1e-2);
  }
}

TEST_CASE("Effort estimate in float with FastTrig (what the firmware runs)", "[firmware][effort]") {
  const Vector2<double> p(0.5, 0.1);
  const Vector2<double> e = estimate<float, FastTrig>(p, 3000);
  INFO("estimate " << e.transpose());
  // Float angles quantize the velocity difference (docs/firmware.md): 0.05 N m.
  REQUIRE(std::abs(e(0) - p(0)) <= 5e-2);
  REQUIRE(std::abs(e(1) - p(1)) <= 5e-2);
}

TEST_CASE("Effort estimate from the loop's own trigonometry: the same bits", "[firmware][effort]") {
  // MotorLoop hands predict() the trigonometry it evaluated for the controller.
  for (const Vector2<double>& p : {Vector2<double>(0.5, 0.1), Vector2<double>(-1.0, 0.3)}) {
    const Vector2<double> own = estimate<float, FastTrig>(p, 2000, false);
    const Vector2<double> given = estimate<float, FastTrig>(p, 2000, true);
    REQUIRE(own(0) == given(0));
    REQUIRE(own(1) == given(1));
    REQUIRE(own(0) != 0.0);  // an estimate was made
  }
}
