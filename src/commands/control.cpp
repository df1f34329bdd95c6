// exoleg control: closed-loop simulation of a therapy session — the command-line face of the
// library's control::simulate_session (control/simulate_session.hpp): the options become a
// SessionOptions (checked by control::validate), the rows are written as CSV, the summary as
// text or JSON.
#include <cstdio>
#include <functional>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <ostream>
#include <sstream>

#include "commands/control_patient.hpp"
#include "commands/control_summary.hpp"
#include "common/cli.hpp"
#include "exoleg/control/simulate_session.hpp"
#include "io/atomic_file.hpp"
#include "io/csv.hpp"
#include "io/json.hpp"
#include "io/session_reference.hpp"
#if EXOLEG_CLI_WITH_CVODE
#include "exoleg/sim/cvode.hpp"
#endif

namespace exoleg::cli {

/// The help text of --reference: the kinds, their keys and defaults (io/session_reference.hpp).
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
    "      linear interpolation, low-pass cutoff [Hz], scale about knee 90 / ankle 0 deg\n"
    "  gait[:period=1.1]  (with --links 3: hip, knee and ankle, the default there)\n"
    "      normal walking (Schwartz et al. 2008, data/gait/), stride time period [s]\n"
    "  with --links 3 also mirror:FILE.csv[,cutoff=2,hip-scale=1,knee-scale=1,ankle-scale=1]\n"
    "      columns t and theta1,theta2,theta3 [s, rad] (or hip_flexion_deg,knee_flexion_deg,\n"
    "      ankle_dorsiflexion_deg), e.g. exoleg excite --links 3; scale about standing rest";
namespace {

/// A number as text that parse_number reads back as the same double.
std::string number_text(double v) {
  std::ostringstream s;
  s.precision(17);
  s << v;
  return s.str();
}

#if EXOLEG_CLI_WITH_CVODE
constexpr const char* kDefaultPlant = "cvode";
#else
constexpr const char* kDefaultPlant = "rk4";
#endif

/// Parsed options of the subcommand; the numbers' defaults are the library's SessionOptions'.
struct ControlArgs {
  ModelArgs model;
  std::string controller;
  std::string reference;
  double rate = control::SessionOptions{}.rate;    ///< [Hz]
  double t_end = control::SessionOptions{}.t_end;  ///< [s]
  std::string plant_height;
  std::string plant_mass;
  std::string output;
  int substeps = control::SessionOptions{}.substeps;
  std::string initial;
  std::string rom;
  std::string safe_damping;
  std::string plant = kDefaultPlant;
  // Patient-cooperative control (docs/control.md, "Patient-cooperative control").
  std::string patient;
  bool patient_given = false;  ///< --patient appeared (an empty specification is an error)
  bool plant_given = false;    ///< --plant appeared (--links 3: RK4 unless it says cvode)
  std::string stiffness;
  std::string damping;
  std::string compensation = "full";
  double forgetting = control::SessionOptions{}.assist.forgetting;
  std::string learning_gain;
  double initial_support = control::SessionOptions{}.assist.initial_support;
  bool json = false;
};

/// Why the plant stopped, for RunFailure.
std::string plant_failure(const Rk4Plant<double>&) { return "the state became non-finite"; }
std::string plant_failure(const Rk4Plant<double, 3>&) { return "the state became non-finite"; }
#if EXOLEG_CLI_WITH_CVODE
template <int N>
std::string plant_failure(const CvodePlantOf<N>& p) {
  const Simulation<double, N>& s = p.failure;
  if (s.status == SimulationStatus::invalid_input)
    return "CVODE rejected the sample: " + describe(s.input_error);
  if (s.status == SimulationStatus::integrator_failure)
    return "CVODE failed: " + to_string(s.failure);
  return "the state became non-finite";
}
#endif

/// RunFailure (exit 3) naming the sample and why, when the session's plant failed.
template <class Summary, class Plant>
void throw_if_plant_failed(const Summary& s, const Plant& plant) {
  if (!s.plant_failed) return;
  char when[64];
  std::snprintf(when, sizeof when, " on the sample at t = %g s", s.plant_failure_time);
  throw RunFailure("the plant failed" + std::string(when) + ": " + plant_failure(plant));
}

/// The CSV rows on their way out: collected in `text` and handed to `sink` (the --output
/// file's temporary file, or stdout) whenever about 1 MB has gathered, so that memory stays
/// flat however long the session (docs/control.md); no sink: the rows are dropped (--json
/// without --output).
struct CsvRows {
  static constexpr std::size_t kChunk = std::size_t{1} << 20;  ///< [bytes]
  std::string text;
  std::function<void(const std::string&)> sink;
  /// After each row: passes the buffer on once it holds a chunk.
  void row_done() {
    if (text.size() >= kChunk) flush();
  }
  void flush() {
    if (sink) sink(text);
    text.clear();
  }
};

/// The options of the library's fields (control::validate(SessionOptions)) whose message is
/// "OPTION: allowed MIN to MAX UNIT".
const std::map<std::string, std::string> kGainOption = {{"safe_damping", "--safe-damping"},
                                                        {"stiffness", "--stiffness"},
                                                        {"damping", "--damping"},
                                                        {"learning_gain", "--learning-gain"}};

/// Throws the UsageError of the first option the library rejects (control::validate of the
/// options so far, and of the reference when given): every option not yet set has its valid
/// default, and the library checks the fields in the order this command reads them, so the
/// error is the one of the option just read.
void check(const control::SessionOptions& o, const control::SessionReference* reference = nullptr) {
  const Error e = reference != nullptr ? control::validate(o, *reference) : control::validate(o);
  if (!e) return;
  const std::string field = e.field;
  if (field == "t_end") throw UsageError("--t-end: allowed (0, 3600] s");
  if (field == "samples") {
    if (e.value < 1) throw UsageError("--t-end: shorter than one sample at --rate");
    // The rows are streamed (CsvRows): the bound is for the disk and the time, not memory. An
    // hour at 10 kHz, about 4.7 GB of CSV.
    throw UsageError("--t-end x --rate = " + std::to_string(o.ticks()) + " samples; at most " +
                     std::to_string(control::kMaxSessionSamples) +
                     " (shorten --t-end or lower --rate)");
  }
  if (field.rfind("knee_flexion", 0) == 0 || field.rfind("ankle", 0) == 0) {
    throw UsageError("--rom: " + to_string(e));
  }
  if (const auto it = kGainOption.find(field); it != kGainOption.end()) {
    std::ostringstream m;
    m << it->second << ": allowed " << e.min << " to " << e.max << " " << e.unit;
    throw UsageError(m.str());
  }
  if (field == "reference_period") {
    throw UsageError(
        "--controller assist-as-needed: needs a periodic reference (--reference sine:...)");
  }
  throw UsageError(describe(e));
}

/// The real leg's subject of --plant-height and --plant-mass in `p` (the model's arguments,
/// those options named in its messages); false when neither is given (the real leg is the
/// believed one).
bool plant_subject(const ControlArgs& a, ModelArgs& p) {
  if (a.plant_height.empty() && a.plant_mass.empty()) return false;
  if (!a.plant_height.empty()) {
    p.height = a.plant_height;
    p.height_option = "--plant-height";
  }
  if (!a.plant_mass.empty()) {
    p.mass = a.plant_mass;
    p.mass_option = "--plant-mass";
  }
  return true;
}

/// The CSV rows of a session to --output (its temporary file, committed at the end), to
/// stdout, or nowhere (--json without --output).
struct SessionOutput {
  CsvRows csv;
  std::unique_ptr<StreamedOutput> file;
  SessionOutput(const ControlArgs& a, std::ostream& out, const std::string& header) {
    if (!a.output.empty()) file = std::make_unique<StreamedOutput>(a.output, "--output");
    if (file) {
      csv.sink = [this](const std::string& rows) { file->write(rows); };
    } else if (!a.json) {
      csv.sink = [&out](const std::string& rows) { out << rows; };
    }
    csv.text.reserve(CsvRows::kChunk + 512);
    csv.text.append(header);
  }
  /// The last rows; the file appears whole at --output only now (a failure or a signal before
  /// leaves no file: the temporary file is removed).
  void finish() {
    csv.flush();
    if (file) file->commit();
  }
};

/// control --links 3: the hip, knee and ankle leg (control::simulate_session of SessionLegs3)
/// on the RK4 plant, with gravity compensation, PD + gravity or computed torque, following
/// gait[:period=S] or mirror:FILE; the 2-link leg's extras are refused, each by name.
void run_control3(const ControlArgs& a, std::ostream& out) {
  const std::pair<bool, const char*> two_link_only[] = {{!a.initial.empty(), "--initial"},
                                                       {!a.rom.empty(), "--rom"},
                                                       {!a.safe_damping.empty(), "--safe-damping"}};
  for (const auto& [given, option] : two_link_only) {
    if (given) {
      throw UsageError(std::string(option) +
                       ": the 2-link leg's only so far (not with --links 3)");
    }
  }
  control::SessionLegs3 legs;
  legs.believed = a.model.chain3();
  legs.real = legs.believed;
  ModelArgs real_args = a.model;
  if (a.model.has_coefficients()) {
    // As for two links: the real leg is anthropometric (of the prior's subject, or of
    // --plant-height/--plant-mass); the identified leg is the controller's belief.
    const Subject<double> prior = a.model.subject();
    real_args.coefficients_file.clear();
    real_args.height = number_text(prior.height);
    real_args.mass = number_text(prior.mass);
    legs.real = real_args.chain3();
  }
  if (plant_subject(a, real_args)) legs.real = real_args.chain3();
  // The patient's legs alone (no hardware, no friction): the believed subject's for the
  // cooperative controllers, the real subject's for the simulated patient.
  for (const auto& [leg, args] :
       {std::pair{&legs.believed_patient, &a.model}, {&legs.real_patient, &real_args}}) {
    ModelArgs anthropometric = *args;
    anthropometric.coefficients_file.clear();
    if (args->has_coefficients()) {
      const Subject<double> prior = args->subject();
      anthropometric.height = number_text(prior.height);
      anthropometric.mass = number_text(prior.mass);
    }
    const Result<LegChain<double, 3>> p =
        control::patient_leg_model(anthropometric.subject(), anthropometric.options3());
    if (!p.ok()) throw UsageError(anthropometric.describe(p.error()));
    *leg = p.value();
  }
  control::SessionOptions o;
  o.controller = control::controller_kind(a.controller).value();  // CLI::IsMember checked it
  o.rate = a.rate;
  o.t_end = a.t_end;
  o.substeps = a.substeps;
  const bool has_patient = a.patient_given;
  std::optional<control::PatientOptions<double>> patient;  // as given (the summary's line)
  if (has_patient) {
    patient = parse_patient(a.patient, o.dt());
    o.patient3 = patient3_of(*patient);
  }
  if (!a.stiffness.empty()) {
    o.gains3.stiffness = parse_fixed_vector<3>(a.stiffness, "--stiffness",
                                               "K1,K2,K3 in N m/rad with --links 3");
  }
  if (!a.damping.empty()) {
    o.gains3.damping = parse_fixed_vector<3>(a.damping, "--damping",
                                             "D1,D2,D3 in N m s/rad with --links 3");
  }
  if (!a.learning_gain.empty()) {
    o.assist_gain3 = parse_fixed_vector<3>(a.learning_gain, "--learning-gain",
                                           "g1,g2,g3 in N m/rad with --links 3");
  }
  o.compensation = a.compensation == "gravity" ? control::Compensation::gravity_only
                                                : control::Compensation::full;
  o.assist.forgetting = a.forgetting;
  o.assist.initial_support = a.initial_support;
  if (const Error e = control::validate3(o)) {
    const std::string field = e.field == nullptr ? "" : e.field;
    if (field == "passive") {
      throw UsageError("--patient passive=on: the passive moments (Riener & Edrich) are the "
                       "2-link leg's only so far (not with --links 3)");
    }
    if (field == "stiffness" || field == "damping" || field == "learning_gain") {
      static const char* const kJointNames[3] = {"hip", "knee", "ankle"};
      std::ostringstream m;
      m << kGainOption.at(field) << " (" << kJointNames[e.index >= 0 && e.index < 3 ? e.index : 0]
        << ") = " << e.value << " is out of range; allowed: [" << e.min << ", " << e.max << "] "
        << e.unit;
      throw UsageError(m.str());
    }
    check(o);
  }
  const ReferenceSource3 src = parse_reference3(a.reference);
  SessionOutput output(a, out, session_csv_header3(has_patient));
  auto row = [&](const control::SessionRowOf<3>& r) {
    append_csv_row(r, output.csv.text, has_patient);
    output.csv.row_done();
  };
  // The RK4 plant unless --plant cvode is given (the 2-link leg's default is CVODE).
  const bool cvode = a.plant_given && a.plant == "cvode";
#if !EXOLEG_CLI_WITH_CVODE
  if (cvode) throw UsageError("--plant cvode: this exoleg is built without SUNDIALS");
#endif
  auto session = [&](const auto& plant) {
    const Result<control::SessionSummaryOf<3>> r =
        control::simulate_session(legs, src.reference, o, plant, row);
    if (!r.ok()) throw UsageError(describe(r.error()));
    throw_if_plant_failed(r.value(), plant);
    return r.value();
  };
#if EXOLEG_CLI_WITH_CVODE
  const control::SessionSummaryOf<3> s =
      cvode ? session(CvodePlantOf<3>{legs.real, CvodeOptions{}})
            : session(Rk4Plant<double, 3>{legs.real, a.substeps});
#else
  const control::SessionSummaryOf<3> s = session(Rk4Plant<double, 3>{legs.real, a.substeps});
#endif
  output.finish();
  std::ostringstream plant;
  if (cvode) {
    plant << "CVODE BDF, restarted every sample";
  } else {
    plant << "RK4, " << a.substeps << " sub-steps per sample";
  }
  const std::string what = "controller " + a.controller + ", reference " + src.description +
                           ", 3 links (hip, knee, ankle)";
  std::string text = summary_text(s, what, a.rate, a.t_end, plant.str());
  const bool cooperative = has_patient || control::is_cooperative(o.controller);
  if (cooperative) {
    if (has_patient) {
      text += "  " + patient_description(*patient) + "\n";
    }
    text += cooperative_text<3>(s);
  }
  std::cerr << text;
  if (a.json) {
    nlohmann::json j = {{"links", 3},
                        {"controller", a.controller},
                        {"reference", src.description},
                        {"rate", a.rate},
                        {"t_end", a.t_end},
                        {"period", s.period},
                        {"rms_tracking_error", vector_json(s.rms_tracking_error())},
                        {"rms_tracking_error_after_first_period",
                         vector_json(s.rms_tracking_error_settled())},
                        {"peak_torque", vector_json(s.peak_torque)},
                        {"rms_torque", vector_json(s.rms_torque())},
                        {"torque_limit", vector_json(s.safety.torque_limit)},
                        {"saturated_ticks", s.saturated_ticks},
                        {"clipped_ticks", s.clipped_ticks},
                        {"fault", control::fault_name(s.fault)}};
    if (cooperative) {
      j["patient"] = has_patient;
      j["measures"] = cooperative_json<3>(s);
    }
    out << j.dump(2) << "\n";
  }
}

void run_control(const ControlArgs& a, std::ostream& out) {
  if (a.model.three_links()) {
    run_control3(a, out);
    return;
  }
  control::SessionLegs legs;
  legs.believed = a.model.model();
  // The real leg: another subject if --plant-height/--plant-mass are given (same overrides).
  legs.real = legs.believed;
  ModelArgs real_model_args = a.model;
  if (a.model.has_coefficients()) {
    // The real leg (and the patient's, with --patient) is anthropometric: of the prior's
    // subject, or of --plant-height/--plant-mass; the identified leg is the controller's belief.
    const Subject<double> prior = a.model.subject();
    real_model_args.coefficients_file.clear();
    real_model_args.height = number_text(prior.height);
    real_model_args.mass = number_text(prior.mass);
  }
  if (plant_subject(a, real_model_args)) legs.real = real_model_args.model();
  control::SessionOptions o;
  o.controller = control::controller_kind(a.controller).value();  // CLI::IsMember checked it
  o.rate = a.rate;
  o.t_end = a.t_end;
  o.substeps = a.substeps;
  check(o);
  if (!a.rom.empty()) {
    const std::vector<double> v = parse_vector(a.rom, 4, "--rom",
                                               "knee flexion min,max, dorsiflexion max, "
                                               "plantarflexion max in deg");
    o.rom = RangeOfMotion<double>{deg_to_rad(v[0]), deg_to_rad(v[1]), deg_to_rad(v[2]),
                                  deg_to_rad(v[3])};
    check(o);
  }
  if (!a.safe_damping.empty()) {
    o.safe_damping = parse_vector2(a.safe_damping, "--safe-damping", "D1,D2 in N m s/rad");
    check(o);
  }
  if (!a.initial.empty()) {
    o.initial = parse_vector4(a.initial, "--initial", "theta1,omega1,theta2,omega2");
  }

  const ReferenceSource src = parse_reference(a.reference);
#if !EXOLEG_CLI_WITH_CVODE
  if (a.plant == "cvode") throw UsageError("--plant cvode: this exoleg is built without SUNDIALS");
#endif
  // The simulated patient and the patient's leg alone (of the real subject), with --patient.
  const bool has_patient = a.patient_given;
  if (has_patient) o.patient = parse_patient(a.patient, o.dt());
  const Subject<double> real_subject = real_model_args.subject();
  const Result<LegModeld> real_patient_leg =
      control::patient_leg_model(real_subject, real_model_args.options());
  const Result<LegModeld> believed_patient_leg =
      control::patient_leg_model(a.model.subject(), a.model.options());
  if (!real_patient_leg.ok()) throw UsageError(real_model_args.describe(real_patient_leg.error()));
  if (!believed_patient_leg.ok()) throw UsageError(a.model.describe(believed_patient_leg.error()));
  legs.real_patient = real_patient_leg.value();
  legs.believed_patient = believed_patient_leg.value();

  // The cooperative controllers' parameters.
  if (!a.stiffness.empty()) {
    o.gains.stiffness = parse_vector2(a.stiffness, "--stiffness", "K1,K2 in N m/rad");
    check(o);
  }
  if (!a.damping.empty()) {
    o.gains.damping = parse_vector2(a.damping, "--damping", "D1,D2 in N m s/rad");
    check(o);
  }
  o.compensation = a.compensation == "gravity" ? control::Compensation::gravity_only
                                                : control::Compensation::full;
  o.assist.forgetting = a.forgetting;
  o.assist.initial_support = a.initial_support;
  if (!a.learning_gain.empty()) {
    o.assist.gain = parse_vector2(a.learning_gain, "--learning-gain", "g1,g2 in N m/rad");
  }
  check(o, &src.reference);

  // The rows go out as they are computed: to the --output file's temporary file (which
  // appears at --output, whole, only after the last row: StreamedOutput::commit), or to
  // stdout; memory stays flat.
  SessionOutput output(a, out, session_csv_header(has_patient));
  auto row = [&](const control::SessionRow& r) {
    append_csv_row(r, has_patient, output.csv.text);
    output.csv.row_done();
  };
  auto session = [&](const auto& plant) {
    const Result<control::SessionSummary> s =
        control::simulate_session(legs, src.reference, o, plant, row);
    // validate() passed above: what fails here is the LQR design
    if (!s.ok()) throw RunFailure("LQR design failed: " + to_string(s.error()));
    throw_if_plant_failed(s.value(), plant);
    return s.value();
  };
#if EXOLEG_CLI_WITH_CVODE
  const control::SessionSummary s = a.plant == "cvode"
                                        ? session(CvodePlant{legs.real, CvodeOptions{}})
                                        : session(Rk4Plant<double>{legs.real, a.substeps});
#else
  const control::SessionSummary s = session(Rk4Plant<double>{legs.real, a.substeps});
#endif

  output.finish();
  std::ostringstream plant;
  if (a.plant == "cvode") {
    plant << "CVODE BDF, restarted every sample";
  } else {
    plant << "RK4, " << a.substeps << " sub-steps per sample";
  }
  const std::string& c = a.controller;
  const std::string what = "controller " + c + ", reference " + src.description;
  std::string text = summary_text(s, what, a.rate, a.t_end, plant.str());
  if (has_patient || control::is_cooperative(o.controller)) {
    if (has_patient) text += "  " + patient_description(*o.patient) + "\n";
    text += cooperative_text<2>(s);
  }
  std::cerr << text;
  if (a.json) {
    nlohmann::json j = {{"controller", c},
                        {"reference", src.description},
                        {"rate", a.rate},
                        {"t_end", a.t_end},
                        {"rms_tracking_error", vector_json(s.rms_tracking_error())},
                        {"peak_torque", vector_json(s.peak_torque)},
                        {"saturated_ticks", s.saturated_ticks},
                        {"clipped_ticks", s.clipped_ticks},
                        {"fault", control::fault_name(s.fault)},
                        {"patient", has_patient},
                        {"measures", cooperative_json<2>(s)}};
    out << j.dump(2) << "\n";
  }
}

}  // namespace

void add_control_command(CLI::App& app, Action& action) {
  auto* sub = app.add_subcommand(
      "control",
      "Closed-loop therapy session: a controller sampled at --rate (zero-order hold) on the "
      "nonlinear leg, with reference limits and the safety supervisor. CSV on stdout (or "
      "--output): t,theta1,omega1,theta2,omega2,ref_theta1,ref_theta2,tau1,tau2,clipped,fault "
      "(SI units, fault = latched code, docs/control.md), with --patient followed by "
      "tau_patient1,tau_patient2; with --links 3 "
      "t,theta1,omega1,theta2,omega2,theta3,omega3,ref_theta1,ref_theta2,ref_theta3,tau1,tau2,"
      "tau3,clipped,fault; summary on stderr (--json: on stdout as JSON)");
  auto args = std::make_shared<ControlArgs>();
  args->model.add_to(*sub);
  args->model.add_links_to(*sub);
  sub->add_option("--controller", args->controller,
                  "gravity | pd-gravity | computed-torque | lqr | transparent | impedance | "
                  "assist-as-needed")
      ->required()
      ->check(CLI::IsMember({"gravity", "pd-gravity", "computed-torque", "lqr", "transparent",
                             "impedance", "assist-as-needed"}));
  sub->add_option("--reference", args->reference, kReferenceHelp);
  sub->add_option("--rate", args->rate, "Controller sample rate [Hz]")
      ->check(finite_number())
      ->check(CLI::Range(10.0, 100000.0))
      ->capture_default_str();
  sub->add_option("--t-end", args->t_end, "Session length [s], (0, 3600]")
      ->check(finite_number())
      ->capture_default_str();
  sub->add_option("--plant-height", args->plant_height,
                  "Height of the real leg [m] if it differs from the model's (--height; with "
                  "--coefficients the real leg is the identified one unless --plant-height or "
                  "--plant-mass make it the anthropometric leg of that subject)");
  sub->add_option("--plant-mass", args->plant_mass,
                  "Mass of the real leg's subject [kg] if it differs from --mass");
  sub->add_option("--output", args->output, "Write the CSV to FILE instead of stdout");
#if EXOLEG_CLI_WITH_CVODE
  const std::string cvode_tolerances = "rtol " + CLI::detail::to_string(CvodeOptions{}.rtol);
#else
  const std::string cvode_tolerances = "not in this build";
#endif
  CLI::Option* plant =
      sub->add_option("--plant", args->plant,
                      "Integrator of the real leg: cvode (BDF, " + cvode_tolerances +
                          ", restarted at every sample) or rk4 (fixed sub-steps); with --links "
                          "3 the default is rk4")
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
  CLI::Option* patient = sub->add_option("--patient", args->patient, kPatientHelp);
  sub->add_option(
      "--stiffness", args->stiffness,
      "Impedance / assist-as-needed virtual stiffness K1,K2 [N m/rad] (default 100,10)");
  sub->add_option("--damping", args->damping,
                  "Impedance / assist-as-needed virtual damping D1,D2 [N m s/rad] (default "
                  "10,0.6)");
  sub->add_option("--compensate", args->compensation,
                  "What the cooperative controllers cancel of the exoskeleton: full (hardware "
                  "gravity, inertia, friction) or gravity (the hardware's gravity alone)")
      ->check(CLI::IsMember({"full", "gravity"}))
      ->capture_default_str();
  sub->add_option("--forgetting", args->forgetting,
                  "Assist-as-needed forgetting factor f in u <- f u + g e, (0, 1)")
      ->check(finite_number())
      ->check(CLI::Range(1e-6, 0.999999))
      ->capture_default_str();
  sub->add_option("--learning-gain", args->learning_gain,
                  "Assist-as-needed learning gain g1,g2 [N m/rad] (default 60,6)");
  sub->add_option("--initial-support", args->initial_support,
                  "Assist-as-needed first-repetition support, fraction of the leg's inverse "
                  "dynamics along the reference, [0, 2]")
      ->check(finite_number())
      ->check(CLI::Range(0.0, 2.0))
      ->capture_default_str();
  sub->add_flag("--json", args->json,
                "The summary and the measures as one JSON object on stdout (SI units); the CSV "
                "then goes only to --output");
  sub->callback([&action, args, patient, plant] {
    args->patient_given = patient->count() > 0;
    args->plant_given = plant->count() > 0;
    action = [args](std::ostream& out) { run_control(*args, out); };
  });
}

}  // namespace exoleg::cli
