// run_closed_loop (control/closed_loop.hpp) with the two plants of the library
// (sim/plant.hpp, sim/cvode.hpp): the same session on both gives the same trajectory, and a
// failing plant stops the loop where it failed.
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <vector>

#include "exoleg/control/control.hpp"
#include "support/failing_plant.hpp"
#include "support/test_support.hpp"
#ifdef EXOLEG_TEST_WITH_CVODE
#include "exoleg/sim/cvode.hpp"
#endif

using namespace exoleg;
using namespace exoleg::control;

namespace {

using test::FailingPlant;

/// The default seated session: PD + gravity tracking a set point 20 deg from the start.
template <class Plant>
std::vector<State<double>> session_on(const Plant& plant, long ticks, ClosedLoopRun<double>* run) {
  const LegModel<double> m = make_leg_model<double>(Subject<double>{1.75, 70});
  ControlSession<double, PdGravity<double>> session(PdGravity<double>(m), ReferenceLimits<double>{},
                                                    SafetyLimits<double>{});
  const Vector2<double> start =
      from_clinical(ClinicalAngles<double>{deg_to_rad(90.0), deg_to_rad(0.0)});
  const Vector2<double> goal =
      from_clinical(ClinicalAngles<double>{deg_to_rad(80.0), deg_to_rad(5.0)});
  std::vector<State<double>> seen;
  *run = run_closed_loop(
      session, plant, make_state<double>(start, Vector2<double>::Zero()),
      [&](double, const State<double>&) { return set_point(goal); }, 0.001, ticks,
      [&](double, const State<double>& x, const TickResult<double>& r) {
        seen.push_back(x);
        CHECK(r.fault == Fault::none);
      });
  return seen;
}

}  // namespace

TEST_CASE("run_closed_loop: stops at the first non-finite plant state",
          "[control][closed_loop]") {
  const LegModel<double> m = make_leg_model<double>(Subject<double>{1.75, 70});
  const FailingPlant plant{Rk4Plant<double>{m, 4}, 7};
  ClosedLoopRun<double> run;
  const std::vector<State<double>> seen = session_on(plant, 100, &run);
  CHECK_FALSE(run.finite);
  CHECK(run.ticks == 8);    // ticks 0..7 ran; the advance of tick 7 failed
  CHECK(seen.size() == 8);  // the observer saw every tick that ran, none after
  CHECK_FALSE(all_finite(run.x));

  const Rk4Plant<double> good{m, 4};
  const std::vector<State<double>> all = session_on(good, 100, &run);
  CHECK(run.finite);
  CHECK(run.ticks == 100);
  CHECK(all.size() == 100);
}

#ifdef EXOLEG_TEST_WITH_CVODE
TEST_CASE("run_closed_loop: the CVODE and RK4 plants give the same closed loop",
          "[control][closed_loop]") {
  // Two independent integrators of the same sampled loop over 1 s (1000 ticks): CVODE BDF at
  // rtol 1e-8 restarted every sample, and RK4 with 10 sub-steps of 0.1 ms.
  const LegModel<double> m = make_leg_model<double>(Subject<double>{1.75, 70});
  ClosedLoopRun<double> rc;
  ClosedLoopRun<double> rr;
  const std::vector<State<double>> xc = session_on(CvodePlant{m, CvodeOptions{}}, 1000, &rc);
  const std::vector<State<double>> xr = session_on(Rk4Plant<double>{m, 10}, 1000, &rr);
  REQUIRE(rc.finite);
  REQUIRE(rr.finite);
  REQUIRE(xc.size() == xr.size());
  double worst = 0;
  for (std::size_t i = 0; i < xc.size(); ++i) {
    worst = std::max(worst, (angles(xc[i]) - angles(xr[i])).cwiseAbs().maxCoeff());
  }
  CHECK(worst < 1e-5);  // [rad]
  // The loop moved the leg (10 deg): the agreement is not that of two resting legs.
  CHECK((angles(xr.back()) - angles(xr.front())).cwiseAbs().maxCoeff() > deg_to_rad(5.0));
}

TEST_CASE("run_closed_loop: a failing CvodePlant stops the loop",
          "[control][closed_loop]") {
  const LegModel<double> m = make_leg_model<double>(Subject<double>{1.75, 70});
  CvodeOptions starved;
  starved.max_steps = 1;
  const CvodePlant plant{m, starved};
  ClosedLoopRun<double> run;
  (void)session_on(plant, 100, &run);
  CHECK_FALSE(run.finite);
  CHECK(run.ticks == 1);
  CHECK(plant.failure.status == SimulationStatus::integrator_failure);
}
#endif
