#include "io/session_reference.hpp"

#include <algorithm>
#include <array>
#include <map>
#include <sstream>

#include "io/bounded_read.hpp"
#include "io/csv_reader.hpp"
#include "io/error.hpp"
#include "io/number.hpp"

namespace exoleg::io {


namespace {

/// key=value pairs of a reference specification.
using Params = std::map<std::string, std::string>;

Params parse_params(const std::string& text, const std::string& kind,
                    const std::vector<std::string>& allowed, std::string* first_positional,
                    const std::string& option) {
  Params p;
  bool first = true;
  for (const std::string& item : text.empty() ? std::vector<std::string>{} : split_list(text)) {
    const std::size_t eq = item.find('=');
    if (first && first_positional != nullptr) {
      if (eq != std::string::npos || item.empty()) {
        throw InputError(option + " " + kind + ": expected a file name first, got '" + item +
                         "'");
      }
      *first_positional = item;
    } else {
      if (eq == std::string::npos || eq == 0) {
        throw InputError(option + " " + kind + ": expected key=value, got '" + item + "'");
      }
      const std::string key = item.substr(0, eq);
      if (std::find(allowed.begin(), allowed.end(), key) == allowed.end()) {
        std::string list;
        for (const std::string& a : allowed) list += (list.empty() ? "" : ", ") + a;
        throw InputError(option + " " + kind + ": unknown key '" + key + "' (allowed: " + list +
                         ")");
      }
      if (p.count(key) != 0) {
        throw InputError(option + " " + kind + ": key '" + key + "' given twice");
      }
      p[key] = item.substr(eq + 1);
    }
    first = false;
  }
  if (first_positional != nullptr && first_positional->empty()) {
    throw InputError(option + " " + kind + ": missing FILE.csv");
  }
  return p;
}

double param(const Params& p, const std::string& key, double fallback, double min, double max,
             const std::string& kind, const std::string& option) {
  const auto it = p.find(key);
  if (it == p.end()) return fallback;
  const double v = parse_number(it->second, option + " " + kind + " " + key);
  if (v < min || v > max) {
    std::ostringstream s;
    s << option << " " << kind << ": " << key << " = " << v << " is out of range; allowed: ["
      << min << ", " << max << "]";
    throw InputError(s.str());
  }
  return v;
}

}  // namespace

namespace {

/// The recording of a mirror's CSV of N joints: the columns t and `model` [s, rad], or t and
/// `clinical` [s, deg] converted by `to_model`; `needs` words the header the message asks for.
template <int N>
using ColumnNames = std::array<const char*, static_cast<std::size_t>(N)>;

template <int N, class ToModel>
control::RecordedMotionOf<N> parse_recording_of(const std::string& text, const std::string& path,
                                               const std::string& option,
                                               const ColumnNames<N>& model,
                                               const ColumnNames<N>& clinical,
                                               ToModel&& to_model, const char* needs) {
  CsvReader csv(text, path, option + " mirror");
  if (!csv.read_header()) throw InputError(option + " mirror: '" + path + "' is empty");
  const long ct = csv.column("t");
  std::array<long, static_cast<std::size_t>(N)> c{};
  bool is_clinical = false;
  for (int pass = 0; pass < 2; ++pass) {
    const ColumnNames<N>& names = pass == 0 ? model : clinical;
    for (std::size_t j = 0; j < c.size(); ++j) c[j] = csv.column(names[j]);
    is_clinical = pass == 1;
    if (*std::min_element(c.begin(), c.end()) >= 0) break;
  }
  if (ct < 0 || *std::min_element(c.begin(), c.end()) < 0) {
    throw InputError(option + " mirror: '" + path + "' needs a header with columns " + needs);
  }
  control::RecordedMotionOf<N> r;
  const std::size_t need = static_cast<std::size_t>(std::max(ct, *std::max_element(c.begin(),
                                                                                   c.end())));
  while (csv.next_row()) {
    const std::vector<std::string>& f = csv.fields();
    if (f.size() <= need) csv.fail("too few columns");
    auto num = [&](long col) {
      const auto i = static_cast<std::size_t>(col);
      return parse_number(f[i], csv.where() + "column " + csv.header()[i]);
    };
    const double t = num(ct);
    JointVector<double, N> q;
    for (std::size_t j = 0; j < c.size(); ++j) q(static_cast<Eigen::Index>(j)) = num(c[j]);
    if (!r.t.empty() && !(t > r.t.back())) csv.fail("t must increase");
    r.t.push_back(t);
    r.q.push_back(is_clinical ? to_model(q) : q);
  }
  if (r.t.size() < 2) throw InputError(option + " mirror: '" + path + "' has fewer than 2 rows");
  return r;
}

}  // namespace

Recording parse_recording(const std::string& text, const std::string& path,
                          const std::string& option) {
  return parse_recording_of<2>(
      text, path, option, {"theta1", "theta2"}, {"knee_flexion_deg", "ankle_dorsiflexion_deg"},
      [](const Eigen::Vector2d& deg) { return control::seated_angles_deg(deg(0), deg(1)); },
      "t,theta1,theta2 or t,knee_flexion_deg,ankle_dorsiflexion_deg");
}

Recording read_recording(const std::string& path, const std::string& option) {
  return parse_recording(read_text_file(path, option + " mirror"), path, option);
}

Recording3 parse_recording3(const std::string& text, const std::string& path,
                            const std::string& option) {
  return parse_recording_of<3>(
      text, path, option, {"theta1", "theta2", "theta3"},
      {"hip_flexion_deg", "knee_flexion_deg", "ankle_dorsiflexion_deg"},
      [](const Eigen::Vector3d& deg) {
        return from_clinical(ClinicalAngles3<double>{deg_to_rad(deg(0)), deg_to_rad(deg(1)),
                                                     deg_to_rad(deg(2))});
      },
      "t,theta1,theta2,theta3 or t,hip_flexion_deg,knee_flexion_deg,ankle_dorsiflexion_deg "
      "(--links 3)");
}

ReferenceSource parse_reference(const std::string& spec_in, const std::string& option) {
  return parse_reference(
      spec_in, [&option](const std::string& file) { return read_recording(file, option); },
      option);
}

ReferenceSource parse_reference(const std::string& spec_in, const RecordingReader& read,
                                const std::string& option) {
  const std::string spec = spec_in.empty() ? "sine" : spec_in;
  const std::size_t colon = spec.find(':');
  const std::string kind = spec.substr(0, colon);
  const std::string rest = colon == std::string::npos ? "" : spec.substr(colon + 1);
  ReferenceSource src;
  src.description = spec;
  if (kind == "sine") {
    const Params p =
        parse_params(rest, kind, {"knee", "knee-amp", "ankle", "ankle-amp", "period"}, nullptr,
                     option);
    const double knee = param(p, "knee", 75, -30, 180, kind, option);
    const double knee_amp = param(p, "knee-amp", 15, 0, 180, kind, option);
    const double ankle = param(p, "ankle", 0, -90, 90, kind, option);
    const double ankle_amp = param(p, "ankle-amp", 10, 0, 90, kind, option);
    const double period = param(p, "period", 4, 0.05, 3600, kind, option);
    src.reference = control::sine_reference(knee, knee_amp, ankle, ankle_amp, period);
  } else if (kind == "minjerk") {
    const Params p = parse_params(
        rest, kind, {"knee-from", "knee-to", "ankle-from", "ankle-to", "start", "duration"},
        nullptr, option);
    const double knee_from = param(p, "knee-from", 90, -30, 180, kind, option);
    const double ankle_from = param(p, "ankle-from", 0, -90, 90, kind, option);
    const double knee_to = param(p, "knee-to", 60, -30, 180, kind, option);
    const double ankle_to = param(p, "ankle-to", 10, -90, 90, kind, option);
    const double start = param(p, "start", 0.5, 0, 3600, kind, option);
    const double duration = param(p, "duration", 3, 0.01, 3600, kind, option);
    src.reference =
        control::minimum_jerk_reference(knee_from, knee_to, ankle_from, ankle_to, start, duration);
  } else if (kind == "mirror") {
    std::string file;
    const Params p =
        parse_params(rest, kind, {"cutoff", "knee-scale", "ankle-scale"}, &file, option);
    const double cutoff = param(p, "cutoff", 2, 0.01, 1000, kind, option);
    const double knee_scale = param(p, "knee-scale", 1, 0, 10, kind, option);
    const double ankle_scale = param(p, "ankle-scale", 1, 0, 10, kind, option);
    src.reference = control::mirror_reference(read(file), cutoff, knee_scale, ankle_scale);
  } else {
    throw InputError(option + ": unknown kind '" + kind + "' (sine, minjerk or mirror:FILE.csv)");
  }
  return src;
}

ReferenceSource3 parse_reference3(const std::string& spec_in, const std::string& option) {
  return parse_reference3(
      spec_in,
      [&option](const std::string& file) {
        return parse_recording3(read_text_file(file, option + " mirror"), file, option);
      },
      option);
}

ReferenceSource3 parse_reference3(const std::string& spec_in, const RecordingReader3& read,
                                  const std::string& option) {
  const std::string spec = spec_in.empty() ? "gait" : spec_in;
  const std::size_t colon = spec.find(':');
  const std::string kind = spec.substr(0, colon);
  const std::string rest = colon == std::string::npos ? "" : spec.substr(colon + 1);
  ReferenceSource3 src;
  src.description = spec;
  if (kind == "gait") {
    const Params p = parse_params(rest, kind, {"period"}, nullptr, option);
    const double period = param(p, "period", control::kGaitDefaultPeriod, control::kGaitMinPeriod,
                                control::kGaitMaxPeriod, kind, option);
    src.reference = control::gait_reference(period);
  } else if (kind == "mirror") {
    std::string file;
    const Params p = parse_params(rest, kind, {"cutoff", "hip-scale", "knee-scale", "ankle-scale"},
                                  &file, option);
    const double cutoff = param(p, "cutoff", 2, 0.01, 1000, kind, option);
    const Eigen::Vector3d scale(param(p, "hip-scale", 1, 0, 10, kind, option),
                                param(p, "knee-scale", 1, 0, 10, kind, option),
                                param(p, "ankle-scale", 1, 0, 10, kind, option));
    src.reference = control::mirror_reference3(read(file), cutoff, scale);
  } else {
    throw InputError(option + ": unknown kind '" + kind +
                     "' with --links 3 (gait[:period=S] or mirror:FILE.csv; sine and minjerk "
                     "are the 2-link leg's)");
  }
  return src;
}

}  // namespace exoleg::io
