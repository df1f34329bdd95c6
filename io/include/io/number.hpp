// exoleg io: strict parsing of the numbers a user or a file gives (the CLI's options, the
// fields of a CSV, the keys of --reference and --patient): one finite number, or a comma list
// (io/csv_reader.hpp's split_list) of exactly so many. A rejected text throws InputError, one
// line that begins with `option` (an option, or "FILE:LINE: column NAME").
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <string>
#include <vector>

namespace exoleg::io {

/// One finite number ("1e999", "nan", "inf", "", "1x" are refused); `option` names the option
/// in the error message.
double parse_number(const std::string& text, const std::string& option);

/// A comma-separated list of exactly `count` finite numbers ("-1.5708,0,0,0"); `meaning` says
/// what they are in the message ("theta1,omega1,theta2,omega2").
std::vector<double> parse_vector(const std::string& text, std::size_t count,
                                 const std::string& option, const std::string& meaning);

/// parse_vector's N numbers as a fixed-size vector (a state or torque of an N-link leg).
template <int N>
Eigen::Matrix<double, N, 1> parse_fixed_vector(const std::string& text, const std::string& option,
                                               const std::string& meaning) {
  const std::vector<double> v = parse_vector(text, static_cast<std::size_t>(N), option, meaning);
  return Eigen::Map<const Eigen::Matrix<double, N, 1>>(v.data());
}

Eigen::Vector2d parse_vector2(const std::string& text, const std::string& option,
                              const std::string& meaning);
Eigen::Vector4d parse_vector4(const std::string& text, const std::string& option,
                              const std::string& meaning);

}  // namespace exoleg::io
