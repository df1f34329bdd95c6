#include "io/number.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>

#include "io/csv_reader.hpp"
#include "io/error.hpp"

namespace exoleg::io {

double parse_number(const std::string& text, const std::string& option) {
  const char* begin = text.c_str();
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(begin, &end);
  const bool blank = text.find_first_not_of(" \t") == std::string::npos;
  if (blank || end == begin || *end != '\0' || errno == ERANGE) {
    throw InputError(option + ": '" + text + "' is not a number");
  }
  if (!std::isfinite(v)) {
    throw InputError(option + ": '" + text + "' is not a finite number");
  }
  return v;
}

std::vector<double> parse_vector(const std::string& text, std::size_t count,
                                 const std::string& option, const std::string& meaning) {
  const std::vector<std::string> fields = split_list(text);
  if (fields.size() != count) {
    throw InputError(option + ": expected " + std::to_string(count) + " comma-separated numbers (" +
                     meaning + "), got " + std::to_string(fields.size()) + " in '" + text + "'");
  }
  std::vector<double> out;
  out.reserve(count);
  for (const std::string& f : fields) out.push_back(parse_number(f, option));
  return out;
}

Eigen::Vector2d parse_vector2(const std::string& text, const std::string& option,
                              const std::string& meaning) {
  const std::vector<double> v = parse_vector(text, 2, option, meaning);
  return {v[0], v[1]};
}

Eigen::Vector4d parse_vector4(const std::string& text, const std::string& option,
                              const std::string& meaning) {
  const std::vector<double> v = parse_vector(text, 4, option, meaning);
  return {v[0], v[1], v[2], v[3]};
}

}  // namespace exoleg::io
