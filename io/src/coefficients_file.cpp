#include "io/coefficients_file.hpp"

#include <cmath>
#include <nlohmann/json.hpp>

#include "io/error.hpp"
#include "exoleg/ident/regressor.hpp"
#include "io/bounded_read.hpp"

namespace exoleg::io {

namespace {

/// The finite number `object`.`key`, or InputError naming `where`, `name` (the object) and key.
double finite_member(const nlohmann::json& object, const char* key, const std::string& where,
                     const std::string& name, const std::string& needs) {
  if (!object.contains(key)) {
    throw InputError(where + ": \"" + name + "\" has no \"" + key + "\" (needs " + needs + ")");
  }
  const nlohmann::json& x = object[key];
  if (!x.is_number() || !std::isfinite(x.get<double>())) {
    throw InputError(where + ": \"" + name + "\".\"" + key + "\" must be a finite number");
  }
  return x.get<double>();
}

}  // namespace

CoefficientsFile parse_coefficients_file(const std::string& text, const std::string& where) {
  const nlohmann::json j = nlohmann::json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded()) {
    throw InputError(where + ": not valid JSON (expected the output of exoleg identify --json)");
  }
  if (!j.is_object() || !j.contains("parameters") || !j["parameters"].is_object()) {
    throw InputError(where +
                     ": no \"parameters\" object (expected the output of exoleg "
                     "identify --json)");
  }
  if (j.contains("links") && !(j["links"].is_number_integer() && j["links"].get<long>() == 2)) {
    throw InputError(where +
                     ": \"links\" is not 2: the file is another leg's identification (a 3-link "
                     "leg's is exoleg identify --links 3 --json); allowed: 2, or no \"links\"");
  }
  const nlohmann::json& p = j["parameters"];
  double v[7] = {};
  for (int i = 0; i < 7; ++i) {
    v[i] = finite_member(p, ident::kParameterNames[i], where, "parameters",
                         "k1, k4, k5, g1, g2, b1, b2");
  }
  const BaseParameters<double> b{v[0], v[1], v[2], v[3], v[4], v[5], v[6]};
  const Result<DynamicsCoefficients<double>> k = try_make_coefficients(b);
  if (!k.ok()) throw InputError(where + ": " + to_string(k.error()));
  CoefficientsFile file{k.value(), std::nullopt};
  if (j.contains("subject")) {
    const nlohmann::json& s = j["subject"];
    if (!s.is_object()) {
      throw InputError(where + ": \"subject\" must be an object {\"height\", \"mass\"}");
    }
    const Subject<double> subject{finite_member(s, "height", where, "subject", "height, mass"),
                                  finite_member(s, "mass", where, "subject", "height, mass")};
    if (const Error e = validate(subject)) {
      throw InputError(where + ": \"subject\"." + to_string(e));
    }
    file.subject = subject;
  }
  return file;
}

CoefficientsFile read_coefficients_file(const std::string& path, const std::string& option) {
  return parse_coefficients_file(read_text_file(path, option), option + " " + path);
}

}  // namespace exoleg::io
