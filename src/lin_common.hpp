// exoleg CLI: helpers shared by `exoleg linearize` and `exoleg equilibria`.
#pragma once

#include <complex>
#include <string>

#include "cli_common.hpp"

namespace exoleg::cli::lin {

/// A fixed-size Eigen matrix as nested JSON arrays, rows first.
template <class Derived>
nlohmann::json matrix_json(const Eigen::MatrixBase<Derived>& m) {
  nlohmann::json rows = nlohmann::json::array();
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    nlohmann::json row = nlohmann::json::array();
    for (Eigen::Index j = 0; j < m.cols(); ++j) row.push_back(m(i, j));
    rows.push_back(row);
  }
  return rows;
}

/// A vector as a flat JSON array.
template <class Derived>
nlohmann::json vector_json(const Eigen::MatrixBase<Derived>& v) {
  nlohmann::json a = nlohmann::json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) a.push_back(v(i));
  return a;
}

/// Eigenvalues as a list of {re, im}.
inline nlohmann::json eigenvalues_json(const ComplexVector4<double>& ev) {
  nlohmann::json a = nlohmann::json::array();
  for (int i = 0; i < 4; ++i) a.push_back({{"re", ev(i).real()}, {"im", ev(i).imag()}});
  return a;
}

/// "a + b i" with 6 significant digits.
std::string complex_text(const std::complex<double>& z);

/// The error of an equilibrium request beyond the limit torques, naming the option.
[[noreturn]] void throw_no_equilibrium(const Error& e, const std::string& option);

}  // namespace exoleg::cli::lin
