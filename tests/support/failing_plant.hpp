// A plant of a closed loop (sim/plant.hpp's interface) that works for `good` controller
// periods (RK4 on the leg) and then returns NaN: the tests of what a session does when its
// plant fails.
#pragma once

#include <cmath>
#include <limits>

#include "exoleg/sim/plant.hpp"

namespace exoleg::test {

struct FailingPlant {
  Rk4Plant<double> inner;
  long good;
  State<double> advance(const State<double>& x, const Vector2<double>& tau, double t,
                        double dt) const noexcept {
    if (std::lround(t / dt) >= good) {
      return State<double>::Constant(std::numeric_limits<double>::quiet_NaN());
    }
    return inner.advance(x, tau, t, dt);
  }
};

}  // namespace exoleg::test
