// The plants of a sampled loop (sim/plant.hpp, sim/cvode.hpp): fixed-step RK4 and CVODE,
// advanced period by period with the torque held, against each other and against one
// uninterrupted CVODE run of the same constant-torque problem.
#include <catch2/catch.hpp>
#include <cmath>

#include "exoleg/sim/plant.hpp"
#include "support/test_support.hpp"
#ifdef EXOLEG_TEST_WITH_CVODE
#include "exoleg/sim/cvode.hpp"
#endif

using namespace exoleg;

namespace {

/// Advances `plant` over `periods` controller periods of dt [s] with tau held throughout.
template <class S, class Plant>
State<S> hold(const Plant& plant, State<S> x, const Vector2<S>& tau, S dt, int periods) {
  for (int k = 0; k < periods; ++k) x = plant.advance(x, tau, S(k) * dt, dt);
  return x;
}

}  // namespace

TEST_CASE("Rk4Plant: at the hanging rest with no torque the leg stays at rest", "[sim][plant]") {
  // The hanging rest is an equilibrium of the leg (docs/model.md, erratum 6): G = 0, qd = 0.
  const LegModel<double> m = make_leg_model<double>(Subject<double>{1.75, 70});
  const State<double> rest =
      make_state<double>(Vector2<double>(-kHalfPi, 0.0), Vector2<double>::Zero());
  const Rk4Plant<double> plant{m, 4};
  const State<double> x = hold(plant, rest, Vector2<double>::Zero().eval(), 0.001, 1000);
  CHECK((x - rest).cwiseAbs().maxCoeff() < 1e-12);
}

TEST_CASE("Rk4Plant: float and double agree over a second of held torque", "[sim][plant]") {
  const LegModel<double> md = make_leg_model<double>(Subject<double>{1.9, 90});
  const Rk4Plant<double> pd{md, 10};
  const Rk4Plant<float> pf{md.cast<float>(), 10};
  const State<double> xd =
      hold(pd, State<double>::Zero().eval(), Vector2<double>(2.0, 0.5), 0.001, 1000);
  const State<float> xf =
      hold(pf, State<float>::Zero().eval(), Vector2<float>(2.0f, 0.5f), 0.001f, 1000);
  // float rounding over 10^4 RK4 steps of a swinging leg: bound 1e-3 rad, rad/s.
  CHECK((xf.cast<double>() - xd).cwiseAbs().maxCoeff() < 1e-3);
}

#ifdef EXOLEG_TEST_WITH_CVODE
TEST_CASE("CvodePlant and Rk4Plant agree with one uninterrupted CVODE run", "[sim][plant]") {
  // With a constant torque the restarts at every period change nothing but the error: the
  // period-by-period plants (BDF restarted 200 times; RK4 with 20 steps of 0.25 ms) must match
  // a single CVODE run of the same 1 s at tight tolerances.
  const LegModel<double> m = make_leg_model<double>(Subject<double>{1.9, 90});
  const Vector2<double> tau(3.0, 0.4);
  CvodeOptions tight;
  tight.rtol = 1e-11;
  tight.atol = 1e-13;
  SimulationProblem<double> p;
  p.torque.constant = tau;
  p.t_end = 1.0;
  p.dt_out = 1.0;
  const Simulation<double> whole = simulate(m, p, tight);
  REQUIRE(whole.ok());
  const State<double> reference = whole.trajectory.state.back();

  const CvodePlant cvode{m, CvodeOptions{}};
  const Rk4Plant<double> rk4{m, 20};
  const State<double> xc = hold(cvode, State<double>::Zero().eval(), tau, 0.005, 200);
  const State<double> xr = hold(rk4, State<double>::Zero().eval(), tau, 0.005, 200);
  CHECK(cvode.failure.ok());
  CHECK((xc - reference).cwiseAbs().maxCoeff() < 1e-5);  // rtol 1e-8 restarted 200 times
  CHECK((xr - reference).cwiseAbs().maxCoeff() < 1e-7);  // RK4 O(h^4), h = 0.25 ms
}

TEST_CASE("CvodePlant: a failed period gives a non-finite state and says why", "[sim][plant]") {
  const LegModel<double> m = make_leg_model<double>(Subject<double>{1.75, 70});
  CvodeOptions starved;
  starved.max_steps = 1;  // not enough for any period
  const CvodePlant plant{m, starved};
  const State<double> x = plant.advance(State<double>::Zero(), Vector2<double>::Zero(), 0.0, 0.01);
  CHECK_FALSE(all_finite(x));
  CHECK(plant.failure.status == SimulationStatus::integrator_failure);
  CHECK(plant.failure.failure.flag_name == "CV_TOO_MUCH_WORK");

  CvodeOptions bad;
  bad.rtol = -1;  // rejected input, not a failure of the integrator
  const CvodePlant rejected{m, bad};
  CHECK_FALSE(
      all_finite(rejected.advance(State<double>::Zero(), Vector2<double>::Zero(), 0, 0.01)));
  CHECK(rejected.failure.status == SimulationStatus::invalid_input);
  CHECK(std::string(rejected.failure.input_error.field) == "rtol");
}

TEST_CASE("CvodePlantOf<3> and Rk4Plant<double, 3> agree with one CVODE run of the 3-link leg",
          "[sim][plant][three_link]") {
  // The 2-link test above for the hip, knee and ankle: a constant torque held over 200 periods
  // of 5 ms by each plant against one uninterrupted run at tight tolerances.
  const LegChain<double, 3> c = try_make_leg_chain3(Subject<double>{1.75, 70}).value();
  const Eigen::Vector3d tau(8.0, 3.0, 0.4);
  JointState<double, 3> x0;
  x0 << -1.3, 0.0, 0.4, 0.0, 0.1, 0.0;
  CvodeOptions tight;
  tight.rtol = 1e-11;
  tight.atol = 1e-13;
  SimulationProblem<double, 3> p;
  p.initial_state = x0;
  p.torque.constant = tau;
  p.t_end = 1.0;
  p.dt_out = 1.0;
  const Simulation<double, 3> whole = simulate(c, p, tight);
  REQUIRE(whole.ok());
  const JointState<double, 3> reference = whole.trajectory.state.back();
  const CvodePlantOf<3> cvode{c, CvodeOptions{}};
  const Rk4Plant<double, 3> rk4{c, 20};
  JointState<double, 3> xc = x0;
  JointState<double, 3> xr = x0;
  for (int k = 0; k < 200; ++k) {
    xc = cvode.advance(xc, tau, 0.005 * k, 0.005);
    xr = rk4.advance(xr, tau, 0.005 * k, 0.005);
  }
  CHECK(cvode.failure.ok());
  CHECK((xc - reference).cwiseAbs().maxCoeff() < 1e-5);  // rtol 1e-8 restarted 200 times
  CHECK((xr - reference).cwiseAbs().maxCoeff() < 1e-7);  // RK4 O(h^4), h = 0.25 ms
  CvodeOptions starved;
  starved.max_steps = 1;
  const CvodePlantOf<3> failing{c, starved};
  CHECK_FALSE(all_finite(failing.advance(x0, tau, 0.0, 0.01)));
  CHECK(failing.failure.status == SimulationStatus::integrator_failure);
}
#endif
