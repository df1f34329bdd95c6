// exoleg control: closed-loop simulation of a therapy session — one of the four controllers,
// sampled at a fixed rate with zero-order hold on the torque, on the nonlinear leg (a plant of
// sim/plant.hpp or sim/cvode.hpp), behind the reference limiter and the safety supervisor;
// the loop is the library's control::run_closed_loop_checked (control/closed_loop.hpp).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iomanip>
#include <iostream>
#include <memory>
#include <ostream>
#include <sstream>

#include "commands/control_reference.hpp"
#include "commands/control_summary.hpp"
#include "common/cli.hpp"
#include "exoleg/control/control.hpp"
#include "io/atomic_file.hpp"
#if EXOLEG_CLI_WITH_CVODE
#include "exoleg/sim/cvode.hpp"
#endif

namespace exoleg::cli {
namespace {

using control::Fault;
using control::SafetyLimits;

#if EXOLEG_CLI_WITH_CVODE
constexpr const char* kDefaultPlant = "cvode";
#else
constexpr const char* kDefaultPlant = "rk4";
#endif

/// Parsed options of the subcommand; the numbers' defaults are written here once.
struct ControlArgs {
  ModelArgs model;
  std::string controller;
  std::string reference;
  double rate = 1000;  ///< [Hz]
  double t_end = 10;   ///< [s]
  std::string plant_height;
  std::string plant_mass;
  std::string output;
  int substeps = Rk4Plant<double>{}.substeps;
  std::string initial;
  std::string rom;
  std::string safe_damping;
  std::string plant = kDefaultPlant;
};

/// Why the plant stopped at t, for RunFailure.
std::string plant_failure(const Rk4Plant<double>&) { return "the state became non-finite"; }
#if EXOLEG_CLI_WITH_CVODE
std::string plant_failure(const CvodePlant& p) {
  const Simulation<double>& s = p.failure;
  if (s.status == SimulationStatus::invalid_input)
    return "CVODE rejected the sample: " + describe(s.input_error);
  if (s.status == SimulationStatus::integrator_failure)
    return "CVODE failed: " + to_string(s.failure);
  return "the state became non-finite";
}
#endif

/// Runs the session with one controller on one plant: ticks 0..ticks (the last one measured
/// but not advanced); CSV rows into `csv`.
template <class Controller, class Plant>
Summary run_session(const Controller& controller, const ReferenceSource& src,
                    const control::ReferenceLimits<double>& ref_limits,
                    const SafetyLimits<double>& safety, const Plant& plant,
                    const State<double>* initial, double dt, long ticks, std::string& csv) {
  control::ControlSession<double, Controller> session(controller, ref_limits, safety);
  control::MirrorOptions<double> mo = src.mirror_options;
  mo.limits = ref_limits;
  control::MirrorReference<double> mirror(mo);
  auto raw = [&](double t, const State<double>&) {
    if (src.recording) return mirror.update(src.recording->at(t), dt).ref;
    return src.sample(t);
  };
  // Start at rest on the limited reference of t = 0 unless an initial state is given.
  control::ReferenceLimiter<double> first(ref_limits);
  const control::Reference<double> r0 =
      src.recording
          ? control::set_point(first.limit(control::set_point(src.recording->at(0)), dt).ref.q)
          : first.limit(src.sample(0), dt).ref;
  const State<double> x0 = initial != nullptr ? *initial : r0.state();
  Summary s;
  auto observe = [&](double t, const State<double>& x, const control::TickResult<double>& r) {
    record(t, x, r, s, csv);
  };
  const control::ClosedLoopRun<double> run =
      control::run_closed_loop_checked(session, plant, x0, raw, dt, ticks, observe);
  const double t_last = static_cast<double>(run.ticks) * dt;
  if (!run.finite) {
    char when[64];
    std::snprintf(when, sizeof when, " on the sample at t = %g s", t_last - dt);
    throw RunFailure("the plant failed" + std::string(when) + ": " + plant_failure(plant));
  }
  // The last sample is measured and recorded, not advanced.
  observe(t_last, run.x, session.tick(run.x, raw(t_last, run.x), dt));
  return s;
}

/// The operating point of the LQR design: the mean reference posture over the session
/// (limited to the range of motion, at rest).
Eigen::Vector2d mean_reference(const ReferenceSource& src, const JointLimits<double>& range,
                               double t_end, long ticks) {
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  const long n = std::min<long>(ticks, 10000);
  for (long k = 0; k <= n; ++k) {
    const double t = t_end * static_cast<double>(k) / static_cast<double>(n);
    mean += range.clamp(src.angles_at(t));
  }
  return mean / static_cast<double>(n + 1);
}

void run_control(const ControlArgs& a, std::ostream& out) {
  const LegModeld believed = a.model.model();
  // The real leg: another subject if --plant-height/--plant-mass are given (same overrides).
  LegModeld real = believed;
  if (!a.plant_height.empty() || !a.plant_mass.empty()) {
    ModelArgs p = a.model;
    if (!a.plant_height.empty()) {
      p.height = a.plant_height;
      p.height_option = "--plant-height";
    }
    if (!a.plant_mass.empty()) {
      p.mass = a.plant_mass;
      p.mass_option = "--plant-mass";
    }
    real = p.model();
  }
  if (!(a.t_end > 0) || a.t_end > 3600) throw UsageError("--t-end: allowed (0, 3600] s");
  const double dt = 1 / a.rate;
  const long ticks = std::lround(a.t_end * a.rate);
  if (ticks < 1) throw UsageError("--t-end: shorter than one sample at --rate");
  // The CSV is built in memory (about 130 bytes a row): bound it.
  constexpr long kMaxSamples = 2000000;
  if (ticks > kMaxSamples) {
    throw UsageError("--t-end x --rate = " + std::to_string(ticks) + " samples; at most " +
                     std::to_string(kMaxSamples) + " (shorten --t-end or lower --rate)");
  }

  RangeOfMotion<double> rom;
  if (!a.rom.empty()) {
    const std::vector<double> v = parse_vector(a.rom, 4, "--rom",
                                               "knee flexion min,max, dorsiflexion max, "
                                               "plantarflexion max in deg");
    rom = RangeOfMotion<double>{deg_to_rad(v[0]), deg_to_rad(v[1]), deg_to_rad(v[2]),
                                deg_to_rad(v[3])};
    if (const Error e = validate(rom)) throw UsageError("--rom: " + to_string(e));
  }
  control::ReferenceLimits<double> ref_limits;
  ref_limits.range = joint_limits(rom);
  SafetyLimits<double> safety;
  safety.range = ref_limits.range;
  safety.torque_limit = believed.torque_limit;
  if (!a.safe_damping.empty()) {
    safety.safe_damping = parse_vector2(a.safe_damping, "--safe-damping", "D1,D2 in N m s/rad");
    if (safety.safe_damping.minCoeff() < 0 || safety.safe_damping.maxCoeff() > 100) {
      throw UsageError("--safe-damping: allowed 0 to 100 N m s/rad");
    }
  }
  State<double> initial;
  const bool has_initial = !a.initial.empty();
  if (has_initial) {
    initial = parse_vector4(a.initial, "--initial", "theta1,omega1,theta2,omega2");
  }
  const State<double>* x0 = has_initial ? &initial : nullptr;

  const ReferenceSource src = parse_reference(a.reference);
#if !EXOLEG_CLI_WITH_CVODE
  if (a.plant == "cvode") throw UsageError("--plant cvode: this exoleg is built without SUNDIALS");
#endif
  const Rk4Plant<double> rk4_plant{real, a.substeps};
#if EXOLEG_CLI_WITH_CVODE
  const CvodePlant cvode_plant{real, CvodeOptions{}};
#endif
  std::string csv = "t,theta1,omega1,theta2,omega2,ref_theta1,ref_theta2,tau1,tau2,clipped,fault\n";
  csv.reserve(static_cast<std::size_t>(ticks + 2) * 130);
  auto run = [&](const auto& controller, const SafetyLimits<double>& limits) {
#if EXOLEG_CLI_WITH_CVODE
    if (a.plant == "cvode") {
      return run_session(controller, src, ref_limits, limits, cvode_plant, x0, dt, ticks, csv);
    }
#endif
    return run_session(controller, src, ref_limits, limits, rk4_plant, x0, dt, ticks, csv);
  };

  Summary s;
  const std::string& c = a.controller;
  if (c == "gravity") {
    // Gravity compensation does not track: the tracking-error check is off (docs/control.md).
    SafetyLimits<double> g = safety;
    g.check_tracking = false;
    s = run(control::GravityCompensation<double>(believed), g);
  } else if (c == "pd-gravity") {
    s = run(control::PdGravity<double>(believed), safety);
  } else if (c == "computed-torque") {
    s = run(control::ComputedTorque<double>(believed), safety);
  } else {  // lqr (CLI::IsMember checked the name)
    const Result<control::LqrDesign<double>> d =
        control::design_lqr(believed, mean_reference(src, joint_limits(rom), a.t_end, ticks));
    if (!d.ok()) throw RunFailure("LQR design failed: " + to_string(d.error()));
    s = run(control::Lqr<double>(believed, d.value().K), safety);
  }

  // The whole CSV exists in memory before anything is written: no half-written file.
  if (a.output.empty()) {
    out << csv;
  } else {
    write_file_atomically(a.output, csv, "--output");
  }
  std::ostringstream plant;
  if (a.plant == "cvode") {
    plant << "CVODE BDF, restarted every sample";
  } else {
    plant << "RK4, " << a.substeps << " sub-steps per sample";
  }
  std::cerr << summary_text(s, "controller " + c + ", reference " + src.description, a.rate,
                            a.t_end, plant.str(), safety);
}

}  // namespace

void add_control_command(CLI::App& app, Action& action) {
  auto* sub = app.add_subcommand(
      "control",
      "Closed-loop therapy session: a controller sampled at --rate (zero-order hold) on the "
      "nonlinear leg, with reference limits and the safety supervisor. CSV on stdout (or "
      "--output): t,theta1,omega1,theta2,omega2,ref_theta1,ref_theta2,tau1,tau2,clipped,fault "
      "(SI units, fault = latched code, docs/control.md); summary on stderr");
  auto args = std::make_shared<ControlArgs>();
  args->model.add_to(*sub);
  sub->add_option("--controller", args->controller, "gravity | pd-gravity | computed-torque | lqr")
      ->required()
      ->check(CLI::IsMember({"gravity", "pd-gravity", "computed-torque", "lqr"}));
  sub->add_option("--reference", args->reference, kReferenceHelp);
  sub->add_option("--rate", args->rate, "Controller sample rate [Hz]")
      ->check(finite_number())
      ->check(CLI::Range(10.0, 100000.0))
      ->capture_default_str();
  sub->add_option("--t-end", args->t_end, "Session length [s], (0, 3600]")
      ->check(finite_number())
      ->capture_default_str();
  sub->add_option("--plant-height", args->plant_height,
                  "Height of the real leg [m] if it differs from the model's (--height)");
  sub->add_option("--plant-mass", args->plant_mass,
                  "Mass of the real leg's subject [kg] if it differs from --mass");
  sub->add_option("--output", args->output, "Write the CSV to FILE instead of stdout");
#if EXOLEG_CLI_WITH_CVODE
  const std::string cvode_tolerances = "rtol " + CLI::detail::to_string(CvodeOptions{}.rtol);
#else
  const std::string cvode_tolerances = "not in this build";
#endif
  sub->add_option("--plant", args->plant,
                  "Integrator of the real leg: cvode (BDF, " + cvode_tolerances +
                      ", restarted at every sample) or rk4 (fixed sub-steps)")
      ->check(CLI::IsMember({"rk4", "cvode"}))
      ->capture_default_str();
  sub->add_option("--substeps", args->substeps,
                  "RK4 steps of the plant per controller sample with --plant rk4")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
  sub->add_option("--initial", args->initial,
                  "Initial state theta1,omega1,theta2,omega2 [rad, rad/s] (default: the "
                  "reference at t = 0, at rest)");
  sub->add_option("--rom", args->rom,
                  "Range of motion: knee flexion min,max, ankle dorsiflexion max, "
                  "plantarflexion max [deg] (default AAOS 0,135,20,50)");
  sub->add_option("--safe-damping", args->safe_damping,
                  "Damping D1,D2 [N m s/rad] after a fault: the output is then -D qd saturated "
                  "at the torque limit (default 0,0: zero torque)");
  sub->callback(
      [&action, args] { action = [args](std::ostream& out) { run_control(*args, out); }; });
}

}  // namespace exoleg::cli
