#include "commands/control_patient.hpp"

#include <iomanip>
#include <map>
#include <sstream>

#include "common/cli.hpp"
#include "io/csv_reader.hpp"
#include "io/json.hpp"

namespace exoleg::cli {

const char* const kPatientHelp =
    "Simulated patient in the leg: effort=F[,delay=S][,spasticity=K][,threshold=V]"
    "[,passive=on|off][,fatigue=F2@T]. Torques = F x the inverse dynamics of the patient's leg "
    "alone (no exoskeleton hardware, no friction) along the reference, delayed by S s, plus "
    "the patient's intrinsic stiffness about it; spasticity K [N m s/rad] above the threshold "
    "speed V [rad/s] (default 0.5); passive = Riener & Edrich 1999 passive elastic moments; "
    "fatigue: effort F2 from time T [s] on. F, F2 in [0, 2]. Adds tau_patient1,tau_patient2 "
    "to the CSV";

namespace {

[[noreturn]] void bad(const std::string& what) {
  throw UsageError("--patient: " + what +
                   " (allowed: effort=F[,delay=S][,spasticity=K][,threshold=V][,passive=on|off]"
                   "[,fatigue=F2@T])");
}

/// The number of `key` (finite, else the --patient error).
double number(const std::string& key, const std::string& text) {
  try {
    return parse_number(text, "--patient " + key);
  } catch (const UsageError&) {
    bad(key + "='" + text + "' is not a finite number");
  }
}

/// The library's check of the options so far (control::validate(PatientOptions, dt): its
/// fields are checked in the order the keys are read, so the first bad one is the one just
/// set), as the --patient error naming `key`, its `text` and the allowed interval.
void check(const control::PatientOptions<double>& p, double dt, const std::string& key,
           const std::string& text, const std::string& unit) {
  const Error e = control::validate(p, dt);
  if (!e) return;
  std::ostringstream o;
  o << key << "=" << text << " is out of range [" << e.min << ", " << e.max << "]" << unit;
  bad(o.str());
}

}  // namespace

control::PatientOptions<double> parse_patient(const std::string& spec, double dt) {
  std::map<std::string, std::string> kv;
  if (spec.empty()) bad("empty specification");
  for (const std::string& item : split_list(spec)) {
    const std::size_t eq = item.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == item.size()) {
      bad("expected key=value, got '" + item + "'");
    }
    const std::string key = item.substr(0, eq);
    if (key != "effort" && key != "delay" && key != "spasticity" && key != "threshold" &&
        key != "passive" && key != "fatigue") {
      bad("unknown key '" + key + "'");
    }
    if (kv.count(key) != 0) bad("key '" + key + "' given twice");
    kv[key] = item.substr(eq + 1);
  }
  if (kv.count("effort") == 0) bad("effort=F is required");
  control::PatientOptions<double> p;
  p.effort = number("effort", kv["effort"]);
  check(p, dt, "effort", kv["effort"], "");
  if (kv.count("delay") != 0) {
    p.delay = number("delay", kv["delay"]);
    check(p, dt, "delay", kv["delay"], " s at this --rate");
  }
  if (kv.count("spasticity") != 0) {
    p.spasticity = number("spasticity", kv["spasticity"]);
    check(p, dt, "spasticity", kv["spasticity"], " N m s/rad");
  }
  if (kv.count("threshold") != 0) {
    p.spastic_threshold = number("threshold", kv["threshold"]);
    check(p, dt, "threshold", kv["threshold"], " rad/s");
  }
  if (kv.count("passive") != 0) {
    const std::string& v = kv["passive"];
    if (v != "on" && v != "off") bad("passive='" + v + "': on or off");
    p.passive = v == "on";
  }
  if (kv.count("fatigue") != 0) {
    const std::string& v = kv["fatigue"];
    const std::size_t at = v.find('@');
    if (at == std::string::npos || at == 0 || at + 1 == v.size()) {
      bad("fatigue='" + v + "': expected F2@T (effort F2 from time T s on)");
    }
    p.effort_after = number("fatigue effort", v.substr(0, at));
    check(p, dt, "fatigue effort", v.substr(0, at), "");
    const std::string time = v.substr(at + 1);
    p.effort_switch_time = number("fatigue time", time);
    // A negative switch time is the library's "never"; as a fatigue time it is out of range.
    if (p.effort_switch_time < 0) {
      std::ostringstream o;
      o << "fatigue time=" << time << " is out of range [0, " << control::kPatientMaxSwitchTime
        << "] s";
      bad(o.str());
    }
    check(p, dt, "fatigue time", time, " s");
  }
  return p;
}

std::string patient_description(const control::PatientOptions<double>& p) {
  std::ostringstream o;
  o << std::setprecision(4) << "patient: effort " << p.effort;
  if (p.effort_switch_time >= 0)
    o << " (" << p.effort_after << " from t = " << p.effort_switch_time << " s)";
  o << ", delay " << p.delay << " s";
  if (p.spasticity > 0) {
    o << ", spasticity " << p.spasticity << " N m s/rad above " << p.spastic_threshold << " rad/s";
  }
  if (p.passive) o << ", passive moments (Riener & Edrich 1999)";
  return o.str();
}

control::PatientOptions<double, 3> patient3_of(const control::PatientOptions<double>& p) {
  control::PatientOptions<double, 3> q;  // the three joints' default stiffness and damping
  q.effort = p.effort;
  q.delay = p.delay;
  q.spasticity = p.spasticity;
  q.spastic_threshold = p.spastic_threshold;
  q.passive = p.passive;
  q.effort_after = p.effort_after;
  q.effort_switch_time = p.effort_switch_time;
  return q;
}

namespace {

/// "knee 1.2 N m, ankle 0.3 N m" (or with the hip first) of the values v [unit].
template <int N>
std::string per_joint(const JointVector<double, N>& v, const char* unit) {
  static const char* const names2[2] = {"knee", "ankle"};
  static const char* const names3[3] = {"hip", "knee", "ankle"};
  std::ostringstream o;
  o << std::setprecision(4);
  for (int i = 0; i < N; ++i) {
    o << (i > 0 ? ", " : "") << (N == 2 ? names2[i] : names3[i]) << " " << v(i) << " " << unit;
  }
  return o.str();
}

}  // namespace

template <int N>
std::string cooperative_text(const control::SessionSummaryOf<N>& r) {
  const control::CooperativeMeasures<double, N>& m = r.measures;
  std::ostringstream o;
  o << std::setprecision(4);
  o << "  RMS exoskeleton torque: " << per_joint<N>(m.rms_exo(), "N m")
    << "; RMS patient torque: " << per_joint<N>(m.rms_patient(), "N m") << "\n";
  o << "  patient's share of the positive work: " << 100 * m.patient_work_share() << " % (patient "
    << m.patient_positive_work << " J, exoskeleton " << m.exo_positive_work << " J)\n";
  if (!r.repetitions.empty()) {
    const auto& a = r.repetitions.front();
    const auto& b = r.repetitions.back();
    const int j = N == 2 ? 0 : 1;  // the knee
    o << "  repetitions of " << r.period << " s: " << r.repetitions.size()
      << "; first / last: knee RMS error " << rad_to_deg(a.rms_error()(j)) << " / "
      << rad_to_deg(b.rms_error()(j)) << " deg, RMS exoskeleton torque " << a.rms_exo()(j)
      << " / " << b.rms_exo()(j) << " N m, RMS support " << a.rms_support()(j) << " / "
      << b.rms_support()(j) << " N m\n";
  }
  return o.str();
}
template std::string cooperative_text<2>(const control::SessionSummaryOf<2>& r);
template std::string cooperative_text<3>(const control::SessionSummaryOf<3>& r);

template <int N>
nlohmann::json cooperative_json(const control::SessionSummaryOf<N>& r) {
  auto measures = [](const control::CooperativeMeasures<double, N>& m) {
    const JointVector<double, N> e = m.rms_error();
    JointVector<double, N> e_deg;
    for (int i = 0; i < N; ++i) e_deg(i) = rad_to_deg(e(i));
    return nlohmann::json{{"rms_error", vector_json(e)},
                          {"rms_error_deg", vector_json(e_deg)},
                          {"rms_exo_torque", vector_json(m.rms_exo())},
                          {"rms_patient_torque", vector_json(m.rms_patient())},
                          {"rms_support", vector_json(m.rms_support())},
                          {"exo_positive_work", m.exo_positive_work},
                          {"patient_positive_work", m.patient_positive_work},
                          {"patient_work_share", m.patient_work_share()},
                          {"samples", m.samples}};
  };
  nlohmann::json j = measures(r.measures);
  j["work_share_definition"] =
      "patient positive work / (patient + exoskeleton positive work), every joint, W = tau . dq "
      "per tick";
  nlohmann::json reps = nlohmann::json::array();
  for (const auto& m : r.repetitions) reps.push_back(measures(m));
  j["period"] = r.period;
  j["repetitions"] = reps;
  return j;
}
template nlohmann::json cooperative_json<2>(const control::SessionSummaryOf<2>& r);
template nlohmann::json cooperative_json<3>(const control::SessionSummaryOf<3>& r);

}  // namespace exoleg::cli
