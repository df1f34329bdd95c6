// exoleg._core: what the binding's files share (docs/python.md, "How the package is built").
//
// The extension binds the library (include/exoleg) and the io target (io/) and nothing else:
// every function takes numbers and arrays, calls a library function that validates them
// (exoleg::Error), and returns typed results; no text is parsed or produced for another layer.
// A library Error becomes a ValueError whose message is the library's line (exoleg::to_string)
// with the field written as the Python argument (python_argument: one table).
#pragma once

#include <nanobind/nanobind.h>
#include <nanobind/ndarray.h>

#include <cstddef>
#include <initializer_list>
#include <string>

#include "exoleg/exoleg.hpp"

namespace exoleg::python {

namespace nb = nanobind;

/// The model of one subject (Python's LegModel): the subject, its options, the anthropometry,
/// the model and its coefficients, made once by make_model (model.cpp).
struct Model {
  Subject<double> subject{};
  ModelOptions<double> options{};
  Anthropometry<double> anthropometry{};
  LegModeld leg{};
  DynamicsCoefficients<double> k{};
};

/// The 3-link model of one subject (Python's LegModel with links=3): the subject, its options,
/// its anthropometry and the chain (model/chain.hpp), made once by make_model3 (model.cpp).
struct Model3 {
  Subject<double> subject{};
  ThreeLinkOptions<double> options{};
  Anthropometry<double> anthropometry{};
  LegChain<double, 3> leg{};
};

/// The Python argument that a library Error's field names: "friction_ankle" ->
/// "friction (b2)", "t_end" -> "t_end"; `prefix` is prepended ("plant_" for the real leg of a
/// control session). Fields without an entry are returned as they are.
std::string python_argument(const std::string& field);

/// The library's line for `e` with its field written as the Python argument (python_argument),
/// preceded by `context` when not empty ("subjects[3]: height = ...").
std::string error_message(const Error& e, const std::string& context = "");

/// Throws ValueError (bad input) with error_message(e).
[[noreturn]] void raise_value_error(const Error& e, const std::string& context = "");

/// Throws RuntimeError (a computation that failed) with error_message(e).
[[noreturn]] void raise_runtime_error(const Error& e, const std::string& context = "");

/// Rows of n states or vectors, C-contiguous float64 (the Python layer broadcasts and copies).
using Rows = nb::ndarray<const double, nb::ndim<2>, nb::c_contig, nb::device::cpu>;
using Column = nb::ndarray<const double, nb::ndim<1>, nb::c_contig, nb::device::cpu>;
/// A new NumPy float64 array owned by Python.
using Array = nb::ndarray<nb::numpy, double>;

/// The return policy of a property that makes a new array (the array owns its memory).
inline constexpr auto kNew = nb::rv_policy::move;

/// A new C-contiguous float64 array of `shape`; `data` points at its elements.
inline Array new_array(std::initializer_list<std::size_t> shape, double*& data) {
  std::size_t n = 1;
  for (const std::size_t s : shape) n *= s;
  data = new double[n == 0 ? 1 : n];
  nb::capsule owner(data, [](void* p) noexcept { delete[] static_cast<double*>(p); });
  return Array(data, shape.size(), shape.begin(), owner);
}

void bind_model(nb::module_& m);
void bind_simulation(nb::module_& m);
void bind_linear(nb::module_& m);
void bind_export(nb::module_& m);
void bind_ident(nb::module_& m);
void bind_control(nb::module_& m);
void bind_io(nb::module_& m);

}  // namespace exoleg::python
