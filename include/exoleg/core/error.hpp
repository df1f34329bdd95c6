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

/// What went wrong: with an input (1, 2, 6-10), in a numerical computation (3-5) or in an
/// integrator's run (11-14). Stable numeric values: firmware reports them as codes; a new code
/// is added after the last one, never in between.
enum class Errc : std::uint8_t {
  ok = 0,
  not_finite = 1,        ///< NaN or infinity where a finite number is required
  out_of_range = 2,      ///< finite but outside the allowed interval [min, max]
  singular = 3,          ///< a linear system of the computation is singular
  not_converged = 4,     ///< an iteration did not converge (`value`: iterations done)
  not_stabilizable = 5,  ///< no stabilizing solution exists (e.g. (A, B) not stabilizable)
  bad_row = 6,           ///< a row of a log or table is rejected: `index` the row (a sample of
                         ///< the log), `field` its column, `value` what it held; [min, max] the
                         ///< interval it had to lie in (e.g. after the previous time)
  decimated = 7,         ///< too few samples are left once a log is filtered and decimated
                         ///< (`value`: samples left, `min`: samples needed)
  malformed = 8,         ///< a file or text is not in its format (`index`: its line, when known)
  unsupported = 9,       ///< a valid input that this function, integrator or build does not take
                         ///< (`field`: the input, e.g. "integrator" for a CVODE name without
                         ///< SUNDIALS, "torque.law" for an integrator of constant torques)
  unknown_name = 10,     ///< a name that is not one of those allowed (`field`: which name)
  too_much_work = 11,    ///< an integrator spent its step budget before the end (`field`: the
                         ///< method, `value`: time reached [s], `index`: steps taken)
  step_too_small = 12,   ///< an integrator's step fell below its minimum or the round-off limit
                         ///< (or more accuracy was asked than the precision gives)
  nonfinite_state = 13,  ///< the state or the right-hand side of a run became NaN or infinite, or
                         ///< the right-hand side (a torque law) failed
  integrator_failed = 14,  ///< any other failure of an integrator (e.g. CVODE's error test or
                           ///< Newton iteration failing repeatedly, a failed set-up)
};

/// What Error::index counts.
enum class IndexKind : std::uint8_t {
  none = 0,    ///< no index (`index` is -1)
  row = 1,     ///< a sample (row) of a log or table, from 0; a reader maps it to its file line
  line = 2,    ///< a line of a file, from 1
  step = 3,    ///< an integrator's step, from 0 (for a failed run: the steps taken)
  element = 4  ///< an entry of a vector or matrix input, from 0
};

/// A rejected input (which field, the value it had, the interval that is allowed) or a failed
/// computation (`field` names it, e.g. "care", "lyapunov", "lqr"; `code` says why).
/// Plain data (no strings, no allocation), so it can travel through firmware code.
/// Invariants: `field` is an input's name, the C++ member or argument ("height", "t_end",
/// "foot.com", "torque.law"), or the computation's ("care", "rk4"), never a sentence, so that
/// a face maps it to its own name (the CLI's option, Python's argument); `unit` is the SI unit
/// of value, min and max only; [min, max] is set only when an interval applies (out_of_range,
/// not_finite, bad_row); `index` is -1 exactly when `index_kind` is none.
struct Error {
  Errc code = Errc::ok;
  const char* field = "";  ///< name of the offending input, e.g. "height"
  double value = 0.0;      ///< the value that was given
  double min = 0.0;        ///< smallest allowed value
  double max = 0.0;        ///< largest allowed value
  const char* unit = "";   ///< SI unit of value/min/max, e.g. "m"
  long index = -1;         ///< which row, line, step or element (-1: none), see index_kind
  IndexKind index_kind = IndexKind::none;  ///< what `index` counts

  constexpr explicit operator bool() const noexcept { return code != Errc::ok; }
};

/// `e` with an index: `at(Error{...}, i, IndexKind::row)`.
constexpr Error at(Error e, long index, IndexKind kind) noexcept {
  e.index = index;
  e.index_kind = kind;
  return e;
}

/// The code's name, e.g. "out_of_range", "bad_row" (as in the enum; "unknown" for a value the
/// enum does not have).
constexpr const char* errc_name(Errc c) noexcept {
  switch (c) {
    case Errc::ok: return "ok";
    case Errc::not_finite: return "not_finite";
    case Errc::out_of_range: return "out_of_range";
    case Errc::singular: return "singular";
    case Errc::not_converged: return "not_converged";
    case Errc::not_stabilizable: return "not_stabilizable";
    case Errc::bad_row: return "bad_row";
    case Errc::decimated: return "decimated";
    case Errc::malformed: return "malformed";
    case Errc::unsupported: return "unsupported";
    case Errc::unknown_name: return "unknown_name";
    case Errc::too_much_work: return "too_much_work";
    case Errc::step_too_small: return "step_too_small";
    case Errc::nonfinite_state: return "nonfinite_state";
    case Errc::integrator_failed: return "integrator_failed";
  }
  return "unknown";
}

/// Whether `c` is a failure of an integrator's run (too_much_work .. integrator_failed), not a
/// rejected input.
constexpr bool is_integrator_failure(Errc c) noexcept {
  return c == Errc::too_much_work || c == Errc::step_too_small || c == Errc::nonfinite_state ||
         c == Errc::integrator_failed;
}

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

/// One readable line for an error: "height = 3 m is out of range; allowed: [0.5, 2.5] m", for
/// a failed computation "lyapunov failed: the linear system is singular", for a rejected row
/// "t of row 12 = 0.5 s is out of range; allowed: [0.5, inf] s", for a failed run "dop853
/// failed: the step budget was spent at t = 0.25 s after 10 steps". The faces name the field
/// their own way first (the CLI its option: src/common/cli.cpp's describe()).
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
  auto steps = [&e] {
    return e.index_kind == IndexKind::step ? " after " + std::to_string(e.index) + " steps"
                                           : std::string();
  };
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
    case Errc::bad_row:
      return std::string(e.field) + " of row " + std::to_string(e.index) +
             (std::isfinite(e.value)
                  ? " = " + num(e.value) + unit + " is out of range; " + allowed
                  : std::string(" is not finite (got ") +
                        (std::isnan(e.value) ? "nan" : (e.value > 0 ? "inf" : "-inf")) + ")");
    case Errc::decimated:
      return std::string(e.field) + ": " + num(e.value) +
             " left after filtering and decimation; at least " + num(e.min) + " are needed";
    case Errc::malformed:
      return std::string(e.field) + " is malformed" +
             (e.index_kind == IndexKind::line ? " at line " + std::to_string(e.index)
                                              : std::string());
    case Errc::unsupported:
      return std::string(e.field) +
             " is not supported here (by this function, integrator or build)";
    case Errc::unknown_name:
      return std::string(e.field) + ": not one of the names allowed";
    case Errc::too_much_work:
      return std::string(e.field) + " failed: the step budget was spent at t = " + num(e.value) +
             " s" + steps();
    case Errc::step_too_small:
      return std::string(e.field) + " failed: the step size fell below its minimum at t = " +
             num(e.value) + " s" + steps();
    case Errc::nonfinite_state:
      return std::string(e.field) + " failed: the state became NaN or infinite at t = " +
             num(e.value) + " s" + steps();
    case Errc::integrator_failed:
      return std::string(e.field) + " failed at t = " + num(e.value) + " s" + steps();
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
