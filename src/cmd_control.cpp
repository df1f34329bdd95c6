// exoleg control: closed-loop simulation of a therapy session — one of the four controllers,
// sampled at a fixed rate with zero-order hold on the torque, on the nonlinear leg (fixed-step
// RK4 sub-steps between samples), behind the reference limiter and the safety supervisor.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <memory>
#include <ostream>
#include <sstream>

#include "cli_common.hpp"
#include "exoleg/control/control.hpp"
#if EXOLEG_CLI_WITH_CVODE
#include "exoleg/sim/cvode.hpp"
#endif

namespace exoleg::cli {
namespace {

using control::Fault;
using control::Reference;
using control::SafetyLimits;
using control::fault_name;

constexpr const char* kReferenceHelp =
    "Therapy reference, clinical degrees and seconds (knee = flexion, ankle = dorsiflexion):\n"
    "  sine[:knee=75,knee-amp=15,ankle=0,ankle-amp=10,period=4]\n"
    "      flexion(t) = knee + knee-amp cos(2 pi t / period), likewise the ankle\n"
    "      (the default session: knee 60..90 deg, ankle -10..10 deg, 4 s cycles)\n"
    "  minjerk[:knee-from=90,knee-to=60,ankle-from=0,ankle-to=10,start=0.5,duration=3]\n"
    "      minimum-jerk move (Flash & Hogan 1985), held before and after\n"
    "  mirror:FILE.csv[,cutoff=2,knee-scale=1,ankle-scale=1]\n"
    "      master-slave mirroring of a recorded healthy leg: CSV with a header naming the\n"
    "      columns t and theta1,theta2 [s, rad] (or knee_flexion_deg,ankle_dorsiflexion_deg);\n"
    "      linear interpolation, low-pass cutoff [Hz], scale about knee 90 / ankle 0 deg";

/// key=value pairs of a reference specification.
using Params = std::map<std::string, std::string>;

Params parse_params(const std::string& text, const std::string& kind,
                    const std::vector<std::string>& allowed, std::string* first_positional) {
  Params p;
  std::size_t start = 0;
  bool first = true;
  while (start <= text.size() && !text.empty()) {
    const std::size_t comma = text.find(',', start);
    const std::string item =
        text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    const std::size_t eq = item.find('=');
    if (first && first_positional != nullptr) {
      if (eq != std::string::npos || item.empty()) {
        throw UsageError("--reference " + kind + ": expected a file name first, got '" + item +
                         "'");
      }
      *first_positional = item;
    } else {
      if (eq == std::string::npos || eq == 0) {
        throw UsageError("--reference " + kind + ": expected key=value, got '" + item + "'");
      }
      const std::string key = item.substr(0, eq);
      if (std::find(allowed.begin(), allowed.end(), key) == allowed.end()) {
        std::string list;
        for (const std::string& a : allowed) list += (list.empty() ? "" : ", ") + a;
        throw UsageError("--reference " + kind + ": unknown key '" + key + "' (allowed: " + list +
                         ")");
      }
      if (p.count(key) != 0) {
        throw UsageError("--reference " + kind + ": key '" + key + "' given twice");
      }
      p[key] = item.substr(eq + 1);
    }
    first = false;
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  if (first_positional != nullptr && first_positional->empty()) {
    throw UsageError("--reference " + kind + ": missing FILE.csv");
  }
  return p;
}

double param(const Params& p, const std::string& key, double fallback, double min, double max,
             const std::string& kind) {
  const auto it = p.find(key);
  if (it == p.end()) return fallback;
  const double v = parse_number(it->second, "--reference " + kind + " " + key);
  if (v < min || v > max) {
    std::ostringstream s;
    s << "--reference " << kind << ": " << key << " = " << v << " is out of range; allowed: ["
      << min << ", " << max << "]";
    throw UsageError(s.str());
  }
  return v;
}

Eigen::Vector2d seated_deg(double knee_flexion, double dorsiflexion) {
  return from_clinical(ClinicalAngles<double>{deg_to_rad(knee_flexion), deg_to_rad(dorsiflexion)});
}

/// A recorded master trajectory, linearly interpolated.
struct Recording {
  std::vector<double> t;
  std::vector<Eigen::Vector2d> q;

  [[nodiscard]] Eigen::Vector2d at(double time) const {
    if (time <= t.front()) return q.front();
    if (time >= t.back()) return q.back();
    const auto it = std::upper_bound(t.begin(), t.end(), time);
    const std::size_t i = static_cast<std::size_t>(it - t.begin());
    const double a = (time - t[i - 1]) / (t[i] - t[i - 1]);
    return (1 - a) * q[i - 1] + a * q[i];
  }
};

std::vector<std::string> split_csv_line(const std::string& line) {
  std::vector<std::string> f;
  std::size_t start = 0;
  for (;;) {
    const std::size_t comma = line.find(',', start);
    std::string item = line.substr(start, comma == std::string::npos ? comma : comma - start);
    while (!item.empty() && (item.back() == '\r' || item.back() == ' ')) item.pop_back();
    while (!item.empty() && item.front() == ' ') item.erase(item.begin());
    f.push_back(item);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return f;
}

Recording read_recording(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw UsageError("--reference mirror: cannot open '" + path + "'");
  std::string line;
  if (!std::getline(in, line)) throw UsageError("--reference mirror: '" + path + "' is empty");
  const std::vector<std::string> header = split_csv_line(line);
  auto column = [&](const std::string& name) -> int {
    const auto it = std::find(header.begin(), header.end(), name);
    return it == header.end() ? -1 : static_cast<int>(it - header.begin());
  };
  const int ct = column("t");
  int c1 = column("theta1");
  int c2 = column("theta2");
  bool clinical = false;
  if (c1 < 0 || c2 < 0) {
    c1 = column("knee_flexion_deg");
    c2 = column("ankle_dorsiflexion_deg");
    clinical = true;
  }
  if (ct < 0 || c1 < 0 || c2 < 0) {
    throw UsageError("--reference mirror: '" + path +
                     "' needs a header with columns t,theta1,theta2 or "
                     "t,knee_flexion_deg,ankle_dorsiflexion_deg");
  }
  Recording r;
  int row = 1;
  while (std::getline(in, line)) {
    ++row;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    const std::vector<std::string> f = split_csv_line(line);
    const std::size_t need = static_cast<std::size_t>(std::max(ct, std::max(c1, c2)));
    const std::string where = "--reference mirror: " + path + " line " + std::to_string(row);
    if (f.size() <= need) throw UsageError(where + ": too few columns");
    const double t = parse_number(f[static_cast<std::size_t>(ct)], where);
    const double a = parse_number(f[static_cast<std::size_t>(c1)], where);
    const double b = parse_number(f[static_cast<std::size_t>(c2)], where);
    if (!r.t.empty() && !(t > r.t.back())) throw UsageError(where + ": t must increase");
    r.t.push_back(t);
    r.q.push_back(clinical ? seated_deg(a, b) : Eigen::Vector2d(a, b));
  }
  if (r.t.size() < 2) throw UsageError("--reference mirror: '" + path + "' has fewer than 2 rows");
  return r;
}

/// The reference source of a session: a function of time (sine, minjerk) or the mirror.
struct ReferenceSource {
  std::string description;
  std::function<Reference<double>(double t)> sample;  ///< sine, minjerk
  std::shared_ptr<Recording> recording;               ///< mirror
  control::MirrorOptions<double> mirror_options;
};

ReferenceSource parse_reference(const std::string& spec_in) {
  const std::string spec = spec_in.empty() ? "sine" : spec_in;
  const std::size_t colon = spec.find(':');
  const std::string kind = spec.substr(0, colon);
  const std::string rest = colon == std::string::npos ? "" : spec.substr(colon + 1);
  ReferenceSource src;
  src.description = spec;
  if (kind == "sine") {
    const Params p =
        parse_params(rest, kind, {"knee", "knee-amp", "ankle", "ankle-amp", "period"}, nullptr);
    const double knee = param(p, "knee", 75, -30, 180, kind);
    const double knee_amp = param(p, "knee-amp", 15, 0, 180, kind);
    const double ankle = param(p, "ankle", 0, -90, 90, kind);
    const double ankle_amp = param(p, "ankle-amp", 10, 0, 90, kind);
    const double period = param(p, "period", 4, 0.05, 3600, kind);
    control::Sinusoid<double> s;
    s.center = seated_deg(knee, ankle);
    // flexion = knee + amp cos(w t): theta1 = -flexion, so a negative knee amplitude.
    s.amplitude = Eigen::Vector2d(-deg_to_rad(knee_amp), deg_to_rad(ankle_amp));
    s.frequency = Eigen::Vector2d::Constant(1 / period);
    s.phase = Eigen::Vector2d::Constant(kPi / 2);
    src.sample = [s](double t) { return s.sample(t); };
  } else if (kind == "minjerk") {
    const Params p = parse_params(
        rest, kind, {"knee-from", "knee-to", "ankle-from", "ankle-to", "start", "duration"},
        nullptr);
    control::MinimumJerk<double> m;
    m.from = seated_deg(param(p, "knee-from", 90, -30, 180, kind),
                        param(p, "ankle-from", 0, -90, 90, kind));
    m.to = seated_deg(param(p, "knee-to", 60, -30, 180, kind),
                      param(p, "ankle-to", 10, -90, 90, kind));
    m.start = param(p, "start", 0.5, 0, 3600, kind);
    m.duration = param(p, "duration", 3, 0.01, 3600, kind);
    src.sample = [m](double t) { return m.sample(t); };
  } else if (kind == "mirror") {
    std::string file;
    const Params p = parse_params(rest, kind, {"cutoff", "knee-scale", "ankle-scale"}, &file);
    src.mirror_options.cutoff = param(p, "cutoff", 2, 0.01, 1000, kind);
    src.mirror_options.scale = Eigen::Vector2d(param(p, "knee-scale", 1, 0, 10, kind),
                                               param(p, "ankle-scale", 1, 0, 10, kind));
    src.recording = std::make_shared<Recording>(read_recording(file));
  } else {
    throw UsageError("--reference: unknown kind '" + kind + "' (sine, minjerk or mirror:FILE.csv)");
  }
  return src;
}

#if EXOLEG_CLI_WITH_CVODE
/// The real leg integrated by CVODE (BDF, analytic Jacobian; sim/cvode.hpp) over each
/// controller period with the torque held. CVODE restarts at every sample: the held torque
/// jumps there, and a multistep method must not step across a discontinuity of f.
struct CvodePlant {
  LegModeld model;
  CvodeOptions options{};

  [[nodiscard]] State<double> advance(const State<double>& x, const Eigen::Vector2d& tau, double t,
                                      double dt) const {
    SimulationProblem<double> p;
    p.initial_state = x;
    p.torque.constant = tau;
    p.t_end = dt;
    p.dt_out = dt;
    const Simulation<double> s = simulate(model, p, options);
    if (!s.ok() || s.trajectory.state.empty()) {
      const std::string why = s.status == SimulationStatus::invalid_input
                                  ? to_string(s.input_error)
                                  : s.failure.flag_name + " " + s.failure.message;
      throw RunFailure("CVODE failed on the sample at t = " + std::to_string(t) + " s: " + why);
    }
    return s.trajectory.state.back();
  }
};
#endif

/// Parsed options of the subcommand.
struct ControlArgs {
  ModelArgs model;
  std::string controller;
  std::string reference;
  std::string rate = "1000";
  std::string t_end = "10";
  std::string plant_height;
  std::string plant_mass;
  std::string output;
  std::string substeps = "10";
  std::string initial;
  std::string rom;
  std::string safe_damping;
  std::string plant;
};

struct Summary {
  Eigen::Vector2d sum_sq = Eigen::Vector2d::Zero();
  long samples = 0;
  Eigen::Vector2d peak_torque = Eigen::Vector2d::Zero();
  long clipped_ticks = 0;
  long saturated_ticks = 0;
  Fault fault = Fault::none;
  double fault_time = 0;
};

/// Runs the session with one controller type on one plant; writes the CSV rows to `csv`.
template <class Controller, class Plant>
Summary run_session(const Controller& controller, const ReferenceSource& src,
                    const control::ReferenceLimits<double>& ref_limits,
                    const SafetyLimits<double>& safety, const Plant& plant,
                    const State<double>* initial, double dt, long ticks, std::ostream& csv) {
  control::ControlSession<double, Controller> session(controller, ref_limits, safety);
  control::MirrorOptions<double> mo = src.mirror_options;
  mo.limits = ref_limits;
  control::MirrorReference<double> mirror(mo);
  auto raw = [&](double t) {
    if (src.recording) return mirror.update(src.recording->at(t), dt).ref;
    return src.sample(t);
  };
  Summary s;
  // Start at rest on the limited reference of t = 0 unless an initial state is given.
  control::ReferenceLimiter<double> first(ref_limits);
  const Reference<double> r0 =
      src.recording
          ? control::set_point(first.limit(control::set_point(src.recording->at(0)), dt).ref.q)
          : first.limit(src.sample(0), dt).ref;
  State<double> x = initial != nullptr ? *initial : r0.state();
  char line[512];
  for (long k = 0; k <= ticks; ++k) {
    const double t = static_cast<double>(k) * dt;
    const control::TickResult<double> r = session.tick(x, raw(t), dt);
    std::snprintf(line, sizeof line, "%.6f,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%d,%d\n", t,
                  x(0), x(1), x(2), x(3), r.ref.q(0), r.ref.q(1), r.torque(0), r.torque(1),
                  r.clipped != 0 ? 1 : 0, static_cast<int>(r.fault));
    csv << line;
    if (r.fault == Fault::none) {
      const Eigen::Vector2d e = r.ref.q - angles(x);
      s.sum_sq += e.cwiseAbs2();
      ++s.samples;
    } else if (s.fault == Fault::none) {
      s.fault = r.fault;
      s.fault_time = t;
    }
    s.peak_torque = s.peak_torque.cwiseMax(r.torque.cwiseAbs());
    s.clipped_ticks += r.clipped != 0 ? 1 : 0;
    s.saturated_ticks += r.command.is_saturated() ? 1 : 0;
    if (k < ticks) {
      x = plant.advance(x, r.torque, t, dt);
      if (!x.allFinite()) {
        throw RunFailure("the plant state became non-finite at t = " + std::to_string(t) + " s");
      }
    }
  }
  return s;
}

void run_control(const ControlArgs& a, std::ostream& out) {
  const LegModeld believed = a.model.model();
  // The real leg: another subject if --plant-height/--plant-mass are given (same overrides).
  LegModeld real = believed;
  if (!a.plant_height.empty() || !a.plant_mass.empty()) {
    ModelArgs p = a.model;
    if (!a.plant_height.empty()) p.height = a.plant_height;
    if (!a.plant_mass.empty()) p.mass = a.plant_mass;
    try {
      real = p.model();
    } catch (const UsageError& e) {
      std::string msg = e.what();
      for (const auto& [from, to] :
           {std::pair<std::string, std::string>{"--height", "--plant-height"},
            {"--mass", "--plant-mass"}}) {
        const std::size_t at = msg.find(from);
        if (at != std::string::npos) msg.replace(at, from.size(), to);
      }
      throw UsageError(msg);
    }
  }
  const double rate = parse_number(a.rate, "--rate");
  if (rate < 10 || rate > 100000) throw UsageError("--rate: allowed 10 to 100000 Hz");
  const double t_end = parse_number(a.t_end, "--t-end");
  if (!(t_end > 0) || t_end > 3600) throw UsageError("--t-end: allowed (0, 3600] s");
  const double sub = parse_number(a.substeps, "--substeps");
  if (sub < 1 || sub > 1000 || sub != std::floor(sub)) {
    throw UsageError("--substeps: an integer from 1 to 1000");
  }
  const double dt = 1 / rate;
  const long ticks = std::lround(t_end * rate);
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
  auto x0_ptr = [&]() -> const State<double>* { return has_initial ? &initial : nullptr; };

  const ReferenceSource src = parse_reference(a.reference);
#if EXOLEG_CLI_WITH_CVODE
  const std::string plant_kind = a.plant.empty() ? "cvode" : a.plant;
#else
  const std::string plant_kind = a.plant.empty() ? "rk4" : a.plant;
  if (plant_kind == "cvode")
    throw UsageError("--plant cvode: this exoleg is built without SUNDIALS");
#endif
  if (plant_kind != "rk4" && plant_kind != "cvode") {
    throw UsageError("--plant: '" + plant_kind + "' is not rk4 or cvode");
  }
  const control::Rk4Plant<double> rk4_plant{real, static_cast<int>(sub)};
#if EXOLEG_CLI_WITH_CVODE
  const CvodePlant cvode_plant{real, CvodeOptions{}};
#endif
  auto run = [&](const auto& controller, const SafetyLimits<double>& limits,
                 std::ostream& csv_out) {
#if EXOLEG_CLI_WITH_CVODE
    if (plant_kind == "cvode") {
      return run_session(controller, src, ref_limits, limits, cvode_plant, x0_ptr(), dt, ticks,
                         csv_out);
    }
#endif
    return run_session(controller, src, ref_limits, limits, rk4_plant, x0_ptr(), dt, ticks,
                       csv_out);
  };

  std::ostringstream csv;
  csv << "t,theta1,omega1,theta2,omega2,ref_theta1,ref_theta2,tau1,tau2,clipped,fault\n";
  Summary s;
  const std::string& c = a.controller;
  if (c == "gravity") {
    // Gravity compensation does not track: the tracking-error check is off (docs/control.md).
    SafetyLimits<double> g = safety;
    g.check_tracking = false;
    s = run(control::GravityCompensation<double>(believed), g, csv);
  } else if (c == "pd-gravity") {
    s = run(control::PdGravity<double>(believed), safety, csv);
  } else if (c == "computed-torque") {
    s = run(control::ComputedTorque<double>(believed), safety, csv);
  } else if (c == "lqr") {
    // Operating point: the mean reference posture over the session (limited, at rest).
    Eigen::Vector2d mean = Eigen::Vector2d::Zero();
    const long n = std::min<long>(ticks, 10000);
    for (long k = 0; k <= n; ++k) {
      const double t = t_end * static_cast<double>(k) / static_cast<double>(n);
      mean += joint_limits(rom).clamp(src.recording ? src.recording->at(t) : src.sample(t).q);
    }
    mean /= static_cast<double>(n + 1);
    const Result<control::LqrDesign<double>> d = control::design_lqr(believed, mean);
    if (!d.ok()) throw RunFailure("LQR design failed: no stabilizing Riccati solution");
    s = run(control::Lqr<double>(believed, d.value().K), safety, csv);
  } else {
    throw UsageError("--controller: '" + c +
                     "' is not one of gravity, pd-gravity, computed-torque, lqr");
  }

  // The whole CSV exists in memory before anything is written: no half-written file.
  if (a.output.empty()) {
    out << csv.str();
  } else {
    const std::string tmp = a.output + ".part";
    {
      std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
      if (!f) throw UsageError("--output: cannot write '" + a.output + "'");
      f << csv.str();
      f.close();
      if (!f) {
        std::remove(tmp.c_str());
        throw RunFailure("--output: writing '" + a.output + "' failed");
      }
    }
    if (std::rename(tmp.c_str(), a.output.c_str()) != 0) {
      std::remove(tmp.c_str());
      throw RunFailure("--output: cannot rename to '" + a.output + "'");
    }
  }
  const Eigen::Vector2d rms =
      (s.sum_sq / static_cast<double>(std::max<long>(s.samples, 1))).cwiseSqrt();
  std::ostringstream sum;
  sum << std::setprecision(4);
  sum << "exoleg control: controller " << c << ", reference " << src.description << ", " << rate
      << " Hz for " << t_end << " s (plant: "
      << (plant_kind == "cvode"
              ? std::string("CVODE BDF, restarted every sample")
              : "RK4, " + std::to_string(static_cast<int>(sub)) + " sub-steps per sample")
      << ", zero-order hold)\n";
  sum << "  RMS tracking error: knee " << rad_to_deg(rms(0)) << " deg, ankle " << rad_to_deg(rms(1))
      << " deg" << (s.fault != Fault::none ? " (before the fault)" : "") << "\n";
  sum << "  peak torque: knee " << s.peak_torque(0) << " N m, ankle " << s.peak_torque(1)
      << " N m (limit " << believed.torque_limit(0) << ", " << believed.torque_limit(1)
      << "); saturated ticks " << s.saturated_ticks << "; clipped reference ticks "
      << s.clipped_ticks << "\n";
  if (s.fault == Fault::none) {
    sum << "  faults: none\n";
  } else {
    sum << "  fault: " << static_cast<int>(s.fault) << " " << fault_name(s.fault)
        << " latched at t = " << s.fault_time << " s (zero torque from then on)\n";
  }
  std::cerr << sum.str();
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
      ->required();
  sub->add_option("--reference", args->reference, kReferenceHelp);
  sub->add_option("--rate", args->rate, "Controller sample rate [Hz] (default 1000)");
  sub->add_option("--t-end", args->t_end, "Session length [s] (default 10)");
  sub->add_option("--plant-height", args->plant_height,
                  "Height of the real leg [m] if it differs from the model's (--height)");
  sub->add_option("--plant-mass", args->plant_mass,
                  "Mass of the real leg's subject [kg] if it differs from --mass");
  sub->add_option("--output", args->output, "Write the CSV to FILE instead of stdout");
  sub->add_option("--plant", args->plant,
                  "Integrator of the real leg: cvode (default when built with SUNDIALS: BDF, "
                  "rtol 1e-8, restarted at every sample) or rk4 (fixed sub-steps)");
  sub->add_option("--substeps", args->substeps,
                  "RK4 steps of the plant per controller sample with --plant rk4 (default 10)");
  sub->add_option("--initial", args->initial,
                  "Initial state theta1,omega1,theta2,omega2 [rad, rad/s] (default: the "
                  "reference at t = 0, at rest)");
  sub->add_option("--rom", args->rom,
                  "Range of motion: knee flexion min,max, ankle dorsiflexion max, "
                  "plantarflexion max [deg] (default AAOS 0,135,20,50)");
  sub->add_option("--safe-damping", args->safe_damping,
                  "Damping D1,D2 [N m s/rad] applied after a fault (default 0,0: zero torque)");
  sub->callback(
      [&action, args] { action = [args](std::ostream& out) { run_control(*args, out); }; });
}

}  // namespace exoleg::cli
