// The integrator chosen by name (sim/integrator.hpp): every name round-trips, a bad name and
// a CVODE name without SUNDIALS give their Errors, each kind's run is the run of that
// integrator called directly with the same settings (set by hand here, not by the mapping),
// each setting reaches the integrator that takes it, and a failed run's error() is the one
// Error of the failure vocabulary (core/error.hpp).
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <string>

#include "exoleg/linear/linearize.hpp"
#include "exoleg/sim/integrator.hpp"
#include "support/release.hpp"
#include "support/test_support.hpp"

using namespace exoleg;
using exoleg::test::release;

namespace {

/// Settings unlike every default, so that a setting the mapping drops changes the run.
IntegratorSettings odd_settings() {
  IntegratorSettings s;
  s.rk4_step = 0.0037;
  s.rtol = 3e-7;
  s.atol = 2e-9;
  s.max_steps = 20000;
  s.initial_step = 1e-3;
  s.min_step = 1e-12;
  s.taylor_order = 11;
  return s;
}

/// Two runs are the same run: same status, times, states and statistics, bit for bit.
void check_same(const Simulation<double>& a, const Simulation<double>& b) {
  REQUIRE(a.status == b.status);
  REQUIRE(a.trajectory.size() == b.trajectory.size());
  for (std::size_t i = 0; i < a.trajectory.size(); ++i) {
    CHECK(a.trajectory.time[i] == b.trajectory.time[i]);
    CHECK(a.trajectory.state[i] == b.trajectory.state[i]);
  }
  CHECK(a.stats.steps == b.stats.steps);
  CHECK(a.stats.rhs_evals == b.stats.rhs_evals);
  CHECK(a.stats.error_test_failures == b.stats.error_test_failures);
  CHECK(std::string(a.stats.method) == b.stats.method);
}

}  // namespace

TEST_CASE("Integrator names: every kind round-trips, bad names are unknown_name", "[integrator]") {
  int available = 0;
  for (const IntegratorKind k : kIntegratorKinds) {
    const std::string name = integrator_name(k);
    INFO(name);
    CHECK(std::string(kIntegratorNames).find(name) != std::string::npos);
    const Result<IntegratorKind> r = integrator_from_name(name);
    if (integrator_available(k)) {
      ++available;
      REQUIRE(r.ok());
      CHECK(r.value() == k);
    } else {
      REQUIRE_FALSE(r.ok());
      CHECK(r.error().code == Errc::unsupported);
      CHECK(std::string(r.error().field) == "integrator");
    }
  }
  CHECK(available == (kHaveCvode ? 6 : 4));
  CHECK(integrator_available(kDefaultIntegrator));
  CHECK(kDefaultIntegrator == (kHaveCvode ? IntegratorKind::cvode_bdf : IntegratorKind::rk4));
  for (const char* bad : {"", "RK4", "rk5", "cvode", "dop853 ", "dopri"}) {
    INFO("'" << bad << "'");
    const Result<IntegratorKind> r = integrator_from_name(bad);
    REQUIRE_FALSE(r.ok());
    CHECK(r.error().code == Errc::unknown_name);
    CHECK(std::string(r.error().field) == "integrator");
  }
  // Names are known at compile time (constexpr): the list is the enum's.
  static_assert(integrator_from_name("dop853").value() == IntegratorKind::dop853);
  static_assert(!integrator_from_name("euler").ok());
}

TEST_CASE("The default settings are the library's option structs' defaults", "[integrator]") {
  const IntegratorSettings s;
  CHECK(s.rk4_step == Rk4Options<double>{}.step);
  CHECK(s.rtol == Dopri5Options<double>{}.rtol);
  CHECK(s.atol == Dop853Options<double>{}.atol);
  CHECK(s.max_steps == TaylorOptions<double>{}.max_steps);
  CHECK(s.min_step == DormandPrinceOptions<double>{}.min_step);
  CHECK(s.taylor_order == TaylorOptions<double>{}.order);
  CHECK(s.rtol == TaylorOptions<double>{}.rtol);
#if EXOLEG_WITH_CVODE
  const CvodeOptions c;
  CHECK(s.rtol == c.rtol);
  CHECK(s.atol == c.atol);
  CHECK(s.max_steps == c.max_steps);
  CHECK(s.initial_step == c.initial_step);
#endif
}

TEST_CASE("Each kind's run is that integrator's run with the same settings", "[integrator]") {
  const LegModeld m = test::paper_model<double>();
  const SimulationProblem<double> p = release(1.5, 0.05);
  const IntegratorSettings s = odd_settings();
  DormandPrinceOptions<double> dp;
  dp.rtol = 3e-7;
  dp.atol = 2e-9;
  dp.max_steps = 20000;
  dp.initial_step = 1e-3;
  dp.min_step = 1e-12;
  TaylorOptions<double> ty;
  ty.rtol = 3e-7;
  ty.atol = 2e-9;
  ty.max_steps = 20000;
  ty.order = 11;
  SECTION("rk4") {
    check_same(simulate(m, p, IntegratorKind::rk4, s), simulate(m, p, Rk4Options<double>{0.0037}));
  }
  SECTION("dopri5") {
    check_same(simulate(m, p, IntegratorKind::dopri5, s),
               simulate(m, p, Dopri5Options<double>{dp}));
  }
  SECTION("dop853") {
    check_same(simulate(m, p, IntegratorKind::dop853, s),
               simulate(m, p, Dop853Options<double>{dp}));
  }
  SECTION("taylor") { check_same(simulate(m, p, IntegratorKind::taylor, s), simulate(m, p, ty)); }
#if EXOLEG_WITH_CVODE
  SECTION("cvode-bdf and cvode-adams") {
    for (const CvodeMethod method : {CvodeMethod::bdf, CvodeMethod::adams}) {
      CvodeOptions c;
      c.method = method;
      c.rtol = 3e-7;
      c.atol = 2e-9;
      c.max_steps = 20000;
      c.initial_step = 1e-3;
      const IntegratorKind k =
          method == CvodeMethod::bdf ? IntegratorKind::cvode_bdf : IntegratorKind::cvode_adams;
      check_same(simulate(m, p, k, s), simulate(m, p, c));
    }
  }
#endif
  SECTION("a linear model: the kind's simulate_linear; taylor is unsupported") {
    const LinearDynamics<double> lin(linearize_at_rest(m));
    check_same(simulate(m, p, IntegratorKind::rk4, s, &lin),
               simulate_linear(m, lin, p, Rk4Options<double>{0.0037}));
    check_same(simulate(m, p, IntegratorKind::dop853, s, &lin),
               simulate_linear(m, lin, p, Dop853Options<double>{dp}));
    const Simulation<double> t = simulate(m, p, IntegratorKind::taylor, s, &lin);
    CHECK(t.status == SimulationStatus::invalid_input);
    CHECK(t.error().code == Errc::unsupported);
    CHECK(std::string(t.error().field) == "linear");
    CHECK(t.trajectory.size() == 0);
  }
  SECTION("the kinds agree with each other on the release (each its own tolerance)") {
    IntegratorSettings tight;
    tight.rtol = 1e-10;
    tight.atol = 1e-12;
    tight.rk4_step = 1e-3;
    const Simulation<double> ref = simulate(m, p, IntegratorKind::dop853, tight);
    REQUIRE(ref.ok());
    for (const IntegratorKind k : kIntegratorKinds) {
      if (!integrator_available(k)) continue;
      INFO(integrator_name(k));
      const Simulation<double> r = simulate(m, p, k, tight);
      REQUIRE(r.ok());
      CHECK(std::string(r.stats.method) == integrator_name(k));
      CHECK(test::max_error(r.trajectory, ref.trajectory) < 1e-6);
    }
  }
}

TEST_CASE("A CVODE kind without SUNDIALS is rejected before the run", "[integrator]") {
  const LegModeld m = test::paper_model<double>();
  const Simulation<double> r = simulate(m, release(1.0, 0.1), IntegratorKind::cvode_adams, {});
  if (kHaveCvode) {
    CHECK(r.ok());
  } else {
    CHECK(r.status == SimulationStatus::invalid_input);
    CHECK(r.error().code == Errc::unsupported);
    CHECK(std::string(r.error().field) == "integrator");
    CHECK(IntegratorSettings{}.validate(IntegratorKind::cvode_bdf, release(1.0, 0.1)).code ==
          Errc::unsupported);
  }
}

TEST_CASE("validate(kind, problem): the kind's own checks, with the settings' field names",
          "[integrator]") {
  const SimulationProblem<double> p = release(2.0, 0.1);
  const auto field = [&p](IntegratorKind k, const IntegratorSettings& s) {
    const Error e = s.validate(k, p);
    return e ? std::string(e.field) : std::string("(valid)");
  };
  IntegratorSettings s;
  for (const IntegratorKind k : kIntegratorKinds) {
    if (integrator_available(k)) CHECK(field(k, s) == "(valid)");
  }
  s.rk4_step = 0;
  CHECK(field(IntegratorKind::rk4, s) == "rk4_step");
  CHECK(field(IntegratorKind::dop853, s) == "(valid)");  // RK4's step is RK4's alone
  s = IntegratorSettings{};
  s.rtol = 0.5;
  CHECK(field(IntegratorKind::dopri5, s) == "rtol");
  CHECK(field(IntegratorKind::taylor, s) == "rtol");
  CHECK(field(IntegratorKind::rk4, s) == "(valid)");
  s = IntegratorSettings{};
  s.min_step = 3.0;  // beyond t_end
  CHECK(field(IntegratorKind::dop853, s) == "min_step");
  CHECK(field(IntegratorKind::taylor, s) == "(valid)");
  s = IntegratorSettings{};
  s.taylor_order = 3;
  CHECK(field(IntegratorKind::taylor, s) == "taylor_order");
  CHECK(s.validate(IntegratorKind::taylor, p).code == Errc::out_of_range);
  CHECK(field(IntegratorKind::dopri5, s) == "(valid)");
  s = IntegratorSettings{};
  s.max_steps = 0;
  CHECK(field(IntegratorKind::dop853, s) == "max_steps");
  // The same Error as the run's rejection.
  const Simulation<double> r = simulate(test::paper_model<double>(), p, IntegratorKind::dop853, s);
  CHECK(r.status == SimulationStatus::invalid_input);
  CHECK(std::string(r.error().field) == "max_steps");
  CHECK(r.error().value == 0.0);
}

TEST_CASE("A failed run's error(): the kind of failure, the method, the time and the steps",
          "[integrator][failure]") {
  const LegModeld m = test::paper_model<double>();
  SECTION("the step budget: too_much_work, for every adaptive kind") {
    IntegratorSettings s;
    s.max_steps = 10;
    for (const IntegratorKind k : kIntegratorKinds) {
      if (!integrator_available(k) || k == IntegratorKind::rk4) continue;
      INFO(integrator_name(k));
      const Simulation<double> r = simulate(m, release(10.0, 0.1), k, s);
      REQUIRE(r.status == SimulationStatus::integrator_failure);
      const Error e = r.error();
      CHECK(e.code == Errc::too_much_work);
      CHECK(r.failure.code == Errc::too_much_work);
      CHECK(std::string(e.field) == integrator_name(k));
      CHECK(e.value == r.failure.t_reached);
      CHECK(e.value < 10.0);
      CHECK(e.index_kind == IndexKind::step);
      CHECK(e.index == r.stats.steps);
      CHECK(is_integrator_failure(e.code));
      CHECK(to_string(e).find(std::string(integrator_name(k)) + " failed: the step budget") == 0);
    }
  }
  SECTION("a minimum step the motion needs to go below: step_too_small") {
    IntegratorSettings s;
    s.min_step = 0.05;
    s.rtol = 1e-10;
    const Simulation<double> r = simulate(m, release(10.0, 0.1), IntegratorKind::dopri5, s);
    REQUIRE(r.status == SimulationStatus::integrator_failure);
    CHECK(r.error().code == Errc::step_too_small);
    CHECK(r.failure.flag_name == "DOPRI5_STEP_TOO_SMALL");
  }
  SECTION("a torque that turns NaN: nonfinite_state (RK4; CVODE's right-hand side)") {
    SimulationProblem<double> p = release(1.0, 0.1);
    p.torque.law = [](double t, const State<double>&) {
      return Vector2<double>(t < 0.45 ? 0.0 : std::numeric_limits<double>::quiet_NaN(), 0.0);
    };
    const Simulation<double> r = simulate(m, p, IntegratorKind::rk4, {});
    REQUIRE(r.status == SimulationStatus::integrator_failure);
    CHECK(r.error().code == Errc::nonfinite_state);
    CHECK(r.error().value == Approx(0.4));
#if EXOLEG_WITH_CVODE
    const Simulation<double> c = simulate(m, p, IntegratorKind::cvode_bdf, {});
    REQUIRE(c.status == SimulationStatus::integrator_failure);
    CHECK(c.error().code == Errc::nonfinite_state);
#endif
  }
  SECTION("a complete run has no error; a rejected one its input error") {
    CHECK_FALSE(simulate(m, release(1.0, 0.1), IntegratorKind::rk4, {}).error());
    const Simulation<double> r = simulate(m, release(-1.0, 0.1), IntegratorKind::dop853, {});
    CHECK(r.error().code == Errc::out_of_range);
    CHECK(std::string(r.error().field) == "t_end");
    CHECK_FALSE(is_integrator_failure(r.error().code));
  }
}

TEST_CASE("Errc keeps its numbers (firmware reports them), new codes come after",
          "[integrator][errc]") {
  static_assert(static_cast<int>(Errc::ok) == 0);
  static_assert(static_cast<int>(Errc::not_finite) == 1);
  static_assert(static_cast<int>(Errc::out_of_range) == 2);
  static_assert(static_cast<int>(Errc::singular) == 3);
  static_assert(static_cast<int>(Errc::not_converged) == 4);
  static_assert(static_cast<int>(Errc::not_stabilizable) == 5);
  // Every code has its name, and the names differ.
  std::string seen;
  for (int c = 0; c <= static_cast<int>(Errc::integrator_failed); ++c) {
    const std::string name = errc_name(static_cast<Errc>(c));
    INFO(c << " " << name);
    CHECK(name != "unknown");
    CHECK(seen.find("," + name + ",") == std::string::npos);
    seen += "," + name + ",";
    // Every code has its own line (no "unknown error").
    Error e{static_cast<Errc>(c), "x", 1.0, 0.0, 2.0, ""};
    CHECK(to_string(e) != "unknown error");
  }
  CHECK(std::string(errc_name(static_cast<Errc>(200))) == "unknown");
}
