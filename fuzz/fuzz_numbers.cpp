// Harness: the CLI's number and vector parsing (src/common/cli.hpp: parse_number, parse_vector,
// the finite_number validator of typed options). Input: one byte choosing the count (1-6: the
// 3-link leg's torque and friction lists have 3 entries, its state 6),
// then the text. Contract: accepted -> exactly `count` finite numbers, each what strtod reads
// from its field; rejected -> UsageError whose message starts with the option's name; the
// validator accepts exactly what parse_number accepts.
#include <cmath>
#include <cstdlib>

#include "common/cli.hpp"
#include "harness.hpp"

using exoleg::cli::UsageError;

EXOLEG_FUZZ_TARGET(numbers) {
  exoleg::fuzz::Input in(data, size);
  const std::size_t count = 1 + in.byte() % 6;
  const std::string text = in.rest();

  bool number_ok = false;
  try {
    const double v = exoleg::cli::parse_number(text, "--opt");
    number_ok = true;
    EXOLEG_FUZZ_CHECK(std::isfinite(v), text);
    EXOLEG_FUZZ_CHECK(v == std::strtod(text.c_str(), nullptr), text);
  } catch (const UsageError& e) {
    EXOLEG_FUZZ_CHECK(std::string(e.what()).rfind("--opt: '", 0) == 0, e.what());
  }
  std::string copy = text;
  const std::string verdict = exoleg::cli::finite_number()(copy);
  EXOLEG_FUZZ_CHECK(verdict.empty() == number_ok, text + " -> " + verdict);

  try {
    const std::vector<double> v = exoleg::cli::parse_vector(text, count, "--vec", "a,b");
    EXOLEG_FUZZ_CHECK(v.size() == count, text);
    std::size_t start = 0;
    for (std::size_t i = 0; i < count; ++i) {
      EXOLEG_FUZZ_CHECK(std::isfinite(v[i]), text);
      const std::size_t comma = text.find(',', start);
      const std::string field =
          text.substr(start, comma == std::string::npos ? comma : comma - start);
      EXOLEG_FUZZ_CHECK(v[i] == std::strtod(field.c_str(), nullptr), text);
      start = comma + 1;
    }
    if (count == 2) {
      const Eigen::Vector2d v2 = exoleg::cli::parse_vector2(text, "--vec", "a,b");
      EXOLEG_FUZZ_CHECK(v2(0) == v[0] && v2(1) == v[1], text);
    }
    if (count == 4) {
      const Eigen::Vector4d v4 = exoleg::cli::parse_vector4(text, "--vec", "a,b,c,d");
      EXOLEG_FUZZ_CHECK(v4(0) == v[0] && v4(3) == v[3], text);
    }
    if (count == 3) {
      const Eigen::Vector3d v3 = exoleg::cli::parse_fixed_vector<3>(text, "--vec", "a,b,c");
      EXOLEG_FUZZ_CHECK(v3(0) == v[0] && v3(2) == v[2], text);
    }
    if (count == 6) {
      const Eigen::Matrix<double, 6, 1> v6 =
          exoleg::cli::parse_fixed_vector<6>(text, "--vec", "a,b,c,d,e,f");
      EXOLEG_FUZZ_CHECK(v6(0) == v[0] && v6(5) == v[5], text);
    }
  } catch (const UsageError& e) {
    EXOLEG_FUZZ_CHECK(std::string(e.what()).rfind("--vec: ", 0) == 0, e.what());
  }
  return 0;
}
