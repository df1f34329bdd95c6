// exoleg: the one vocabulary of failure: `Errc`, `Error`, `Result<T>` (and, with exceptions,
// `to_string`, `InvalidInput`, `value_or_throw`).
//
// The library must build with -fno-exceptions (the motor-controller firmware), so every
// validation goes through one status type (`exoleg::Error`, `exoleg::Result<T>`). The
// throwing desktop API is a thin layer on top of it, compiled only when exceptions exist.
#pragma once

#include <cmath>
#include <cstdint>
#include <type_traits>
#include <utility>

#include "exoleg/core/config.hpp"

namespace exoleg {

/// What went wrong: with an input (1, 2) or in a numerical computation (3-5). Stable numeric
/// values: firmware reports them as codes.
enum class Errc : std::uint8_t {
  ok = 0,
  not_finite = 1,        ///< NaN or infinity where a finite number is required
  out_of_range = 2,      ///< finite but outside the allowed interval [min, max]
  singular = 3,          ///< a linear system of the computation is singular
  not_converged = 4,     ///< an iteration did not converge (`value`: iterations done)
  not_stabilizable = 5,  ///< no stabilizing solution exists (e.g. (A, B) not stabilizable)
};

/// A rejected input (which field, the value it had, the interval that is allowed) or a failed
/// computation (`field` names it, e.g. "care", "lyapunov", "lqr"; `code` says why).
/// Plain data (no strings, no allocation), so it can travel through firmware code.
struct Error {
  Errc code = Errc::ok;
  const char* field = "";  ///< name of the offending input, e.g. "height"
  double value = 0.0;      ///< the value that was given
  double min = 0.0;        ///< smallest allowed value
  double max = 0.0;        ///< largest allowed value
  const char* unit = "";   ///< SI unit of value/min/max, e.g. "m"

  constexpr explicit operator bool() const noexcept { return code != Errc::ok; }
};

/// A value or the first error met while producing it (an `expected`-like type for C++17).
/// Invariant: `value()` is meaningful only when `ok()`.
template <class T>
class Result {
 public:
  constexpr Result(const T& value) noexcept(std::is_nothrow_copy_constructible_v<T>)  // NOLINT
      : value_(value) {}
  constexpr Result(const Error& error) noexcept : error_(error) {}  // NOLINT

  [[nodiscard]] constexpr bool ok() const noexcept { return error_.code == Errc::ok; }
  [[nodiscard]] constexpr const T& value() const noexcept { return value_; }
  [[nodiscard]] constexpr const Error& error() const noexcept { return error_; }

 private:
  T value_{};
  Error error_{};
};

namespace detail {

/// Checks `min <= value <= max` (and finiteness); returns a default Error when it holds.
template <class Scalar>
constexpr Error check_range(const char* field, const Scalar& value, double min, double max,
                            const char* unit) noexcept {
  using std::isfinite;
  const auto v = static_cast<double>(value);
  if (!isfinite(v)) {
    return Error{Errc::not_finite, field, v, min, max, unit};
  }
  if (v < min || v > max) {
    return Error{Errc::out_of_range, field, v, min, max, unit};
  }
  return Error{};
}

/// The error of a failed computation `what` ("care", "lyapunov", ...) for a reason `code`
/// (singular, not_converged with the iterations done, not_stabilizable).
constexpr Error computation_error(const char* what, Errc code, double value = 0.0) noexcept {
  return Error{code, what, value, 0.0, 0.0, ""};
}

}  // namespace detail
}  // namespace exoleg

#if EXOLEG_HAS_EXCEPTIONS
#include <stdexcept>
#include <string>

namespace exoleg {

/// One readable line for an error: "height = 3 m is out of range; allowed: [0.5, 2.5] m", or
/// for a failed computation "lyapunov failed: the linear system is singular".
inline std::string to_string(const Error& e) {
  auto num = [](double x) {
    std::string s = std::to_string(x);
    // std::to_string prints 6 decimals; trim trailing zeros for readability.
    if (s.find('.') != std::string::npos) {
      while (!s.empty() && s.back() == '0') s.pop_back();
      if (!s.empty() && s.back() == '.') s.pop_back();
    }
    return s;
  };
  const std::string unit =
      (e.unit != nullptr && e.unit[0] != '\0') ? std::string(" ") + e.unit : "";
  const std::string allowed = "allowed: [" + num(e.min) + ", " + num(e.max) + "]" + unit;
  switch (e.code) {
    case Errc::ok:
      return "no error";
    case Errc::not_finite:
      return std::string(e.field) + " must be a finite number (got " +
             (std::isnan(e.value) ? "nan" : (e.value > 0 ? "inf" : "-inf")) + "); " + allowed;
    case Errc::out_of_range:
      return std::string(e.field) + " = " + num(e.value) + unit + " is out of range; " + allowed;
    case Errc::singular:
      return std::string(e.field) + " failed: the linear system is singular";
    case Errc::not_converged:
      return std::string(e.field) + " failed: the iteration did not converge" +
             (e.value > 0 ? " in " + num(e.value) + " iterations" : std::string());
    case Errc::not_stabilizable:
      return std::string(e.field) +
             " failed: no stabilizing solution (the pair (A, B) is not stabilizable, or a mode on "
             "the imaginary axis is not observable through Q)";
  }
  return "unknown error";
}

/// Thrown by the desktop API when an input is rejected (or a computation fails); carries the
/// plain Error.
class InvalidInput : public std::invalid_argument {
 public:
  explicit InvalidInput(const Error& e) : std::invalid_argument(to_string(e)), error_(e) {}
  [[nodiscard]] const Error& error() const noexcept { return error_; }

 private:
  Error error_;
};

/// Returns the value of a Result or throws InvalidInput with its error.
template <class T>
T value_or_throw(const Result<T>& r) {
  if (!r.ok()) throw InvalidInput(r.error());
  return r.value();
}

}  // namespace exoleg
#endif
