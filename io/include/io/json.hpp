// exoleg io: the JSON helpers of every subcommand — Eigen vectors as flat arrays, matrices
// as nested arrays (rows first), complex eigenvalues as {re, im}, integrator statistics.
#pragma once

#include <Eigen/Core>
#include <complex>
#include <nlohmann/json.hpp>

#include "exoleg/sim/simulate.hpp"

namespace exoleg::io {

/// A matrix as nested JSON arrays, rows first.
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

/// Complex numbers (e.g. eigenvalues) as a list of {re, im}.
template <class Derived>
nlohmann::json complex_json(const Eigen::MatrixBase<Derived>& ev) {
  nlohmann::json a = nlohmann::json::array();
  for (Eigen::Index i = 0; i < ev.size(); ++i) {
    const std::complex<double> z = ev(i);
    a.push_back({{"re", z.real()}, {"im", z.imag()}});
  }
  return a;
}

/// The integrator statistics of a simulation (sim/simulate.hpp, IntegratorStats).
nlohmann::json stats_json(const IntegratorStats& s);

}  // namespace exoleg::io
