// exoleg: batch least squares for the base parameters, with a Gaussian prior.
//
// The samples enter through their normal equations, accumulated per joint k (knee, ankle; hip,
// knee, ankle for the 3-link regressor's P = 12 or 15):
//   A_k = sum Y_k' Y_k,  b_k = sum Y_k' tau_k,  c_k = sum tau_k^2
// (Y_k the k-th row of the regressor, regressor.hpp), so the accumulator is fixed size and
// allocation-free whatever the log's length. The estimate is the maximum a posteriori one of
// tau_k = Y_k theta + e_k with e_k white, variance sigma_k^2, and theta ~ N(theta0, diag(s^2)):
//
//   theta = (sum_k A_k / sigma_k^2 + S^-2)^-1 (sum_k b_k / sigma_k^2 + S^-2 theta0)
//
// (Tikhonov regularisation toward the prior; Kaipio and Somersalo, "Statistical and
// Computational Inverse Problems", 2005, sec. 3.3), solved on the column-scaled system
// (each column divided by its norm; Golub and Van Loan, "Matrix Computations", 4th ed.,
// sec. 3.5.2) with an LDL' factorisation. sigma_k^2 is estimated from the residuals of a first
// pass (feasible generalised least squares, two passes). The covariance of the estimate is the
// inverse of the matrix above (with no prior: sigma^2 (Y'Y)^-1, the textbook standard errors),
// the standard errors its diagonal's square roots. The condition number is that of the
// column-scaled data regressor alone, sqrt(lambda_max / lambda_min) of its scaled Y'Y.
// docs/identification.md explains the choices and the prior's weight.
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <cmath>
#include <cstddef>
#include <limits>

#include "exoleg/core/error.hpp"
#include "exoleg/ident/regressor.hpp"

namespace exoleg::ident {

/// Relative column norm below which a regressor column counts as not excited.
inline constexpr double kUnexcitedColumn = 1e-6;

/// The normal equations of a log, per joint; add() one sample at a time.
template <class Scalar, int P = kBaseParameters>
struct NormalEquations {
  static constexpr int N = kJointsOfParameters<P>;  ///< joints (regressor rows)
  using Matrix = Eigen::Matrix<Scalar, P, P>;
  using Vector = ParameterVector<Scalar, P>;
  static constexpr std::size_t kRows = static_cast<std::size_t>(N);
  Matrix A[kRows];  ///< sum Y_k' Y_k per joint
  Vector b[kRows];  ///< sum Y_k' tau_k [N m ...]
  Scalar c[kRows];  ///< sum tau_k^2 [N^2 m^2]
  long samples = 0;  ///< number of samples (each N equations)

  NormalEquations() noexcept {
    for (int k = 0; k < N; ++k) {
      A[k].setZero();
      b[k].setZero();
      c[k] = Scalar(0);
    }
  }

  /// Adds one sample: regressor Y (regressor.hpp) and measured torque tau [N m].
  void add(const Regressor<Scalar, P>& Y, const JointVector<Scalar, N>& tau) noexcept {
    for (int k = 0; k < N; ++k) {
      const Eigen::Matrix<Scalar, 1, P> y = Y.row(k);
      A[k].noalias() += y.transpose() * y;
      b[k].noalias() += y.transpose() * tau(k);
      c[k] += tau(k) * tau(k);
    }
    ++samples;
  }

  /// The sum of squared residuals of joint k for theta [N^2 m^2].
  [[nodiscard]] Scalar residual_sum(int k, const Vector& theta) const noexcept {
    const Scalar r = c[k] - Scalar(2) * theta.dot(b[k]) + theta.dot(A[k] * theta);
    return r > Scalar(0) ? r : Scalar(0);
  }
};

/// A Gaussian prior theta ~ N(mean, diag(std_dev^2)); a std_dev <= 0 or non-finite entry means
/// "no prior on this parameter".
template <class Scalar, int P = kBaseParameters>
struct Prior {
  ParameterVector<Scalar, P> mean = ParameterVector<Scalar, P>::Zero();
  ParameterVector<Scalar, P> std_dev = ParameterVector<Scalar, P>::Zero();
};

/// The prior of `exoleg identify --prior-weight W` about the model's parameter vector `mean`
/// (Coulomb terms zero): standard deviation |theta0_j| / sqrt(W) (W = 1 / r^2 for a relative
/// uncertainty r; the default 10 is r = 32 %, the tens of percent of anthropometric tables),
/// the Coulomb terms 0 +- 1 N m / sqrt(W). W = 0: no prior.
template <class Scalar, int P>
Prior<Scalar, P> relative_prior_of(const ParameterVector<Scalar, P>& mean,
                                   const Scalar& weight) noexcept {
  using std::abs;
  using std::sqrt;
  constexpr int base = kBaseParametersOf<kJointsOfParameters<P>>;
  Prior<Scalar, P> p;
  p.mean = mean;
  if (!(weight > Scalar(0))) return p;
  const Scalar r = Scalar(1) / sqrt(weight);
  for (int j = 0; j < P; ++j) p.std_dev(j) = (j < base ? abs(p.mean(j)) : Scalar(1)) * r;
  return p;
}

/// relative_prior_of the 2-link model's base parameters.
template <class Scalar, int P = kBaseParameters>
Prior<Scalar, P> relative_prior(const BaseParameters<Scalar>& model,
                                const Scalar& weight) noexcept {
  return relative_prior_of<Scalar, P>(parameter_vector<Scalar, P>(model), weight);
}

/// relative_prior_of the 3-link model's closed-form constants.
template <class Scalar, int P = kBaseParameters3>
Prior<Scalar, P> relative_prior(const ThreeLinkCoefficients<Scalar>& model,
                                const Scalar& weight) noexcept {
  return relative_prior_of<Scalar, P>(parameter_vector<Scalar, P>(model), weight);
}

/// The result of a batch identification.
template <class Scalar, int P = kBaseParameters>
struct Estimate {
  ParameterVector<Scalar, P> theta;                        ///< the estimate (regressor.hpp's order)
  ParameterVector<Scalar, P> std_errors;                   ///< sqrt(diag(covariance))
  Eigen::Matrix<Scalar, P, P> covariance;                  ///< of the estimate
  Scalar condition_number = Scalar(0);                     ///< of the column-scaled data regressor
  JointVector<Scalar, kJointsOfParameters<P>> rms_residual =
      JointVector<Scalar, kJointsOfParameters<P>>::Zero();  ///< per joint [N m]
  long samples = 0;
};

/// The estimate of the normal equations (with `prior`, or none if nullptr). Errc::singular
/// when the system cannot be solved (a parameter neither excited nor in the prior, or fewer
/// equations than parameters without a prior).
template <class Scalar, int P>
Result<Estimate<Scalar, P>> solve(const NormalEquations<Scalar, P>& ne,
                                  const Prior<Scalar, P>* prior = nullptr) noexcept {
  using std::isfinite;
  using std::sqrt;
  using Matrix = Eigen::Matrix<Scalar, P, P>;
  using Vector = ParameterVector<Scalar, P>;
  constexpr int N = kJointsOfParameters<P>;
  Matrix A = ne.A[0];
  for (int k = 1; k < N; ++k) A += ne.A[k];
  Vector precision = Vector::Zero();  // S^-2 of the prior
  if (prior != nullptr) {
    for (int j = 0; j < P; ++j) {
      const Scalar s = prior->std_dev(j);
      if (s > Scalar(0) && isfinite(s)) precision(j) = Scalar(1) / (s * s);
    }
  }
  // Column scaling of the data regressor: 1 / ||column||. A column whose norm is below
  // kUnexcitedColumn times the largest is not excited (rounding noise, which the scaling would
  // otherwise blow up to a unit column): the condition number is then infinite.
  Vector scale;
  const Scalar largest = A.diagonal().maxCoeff();
  bool unexcited = !(largest > Scalar(0));
  for (int j = 0; j < P; ++j) {
    scale(j) = A(j, j) > Scalar(0) ? Scalar(1) / sqrt(A(j, j)) : Scalar(1);
    if (!(A(j, j) > largest * Scalar(kUnexcitedColumn * kUnexcitedColumn))) unexcited = true;
  }
  Estimate<Scalar, P> e;
  e.samples = ne.samples;
  if (unexcited) {
    e.condition_number = std::numeric_limits<Scalar>::infinity();
  } else {
    const Matrix As = scale.asDiagonal() * A * scale.asDiagonal();
    Eigen::SelfAdjointEigenSolver<Matrix> eig(As, Eigen::EigenvaluesOnly);
    const Scalar lo = eig.eigenvalues()(0);
    const Scalar hi = eig.eigenvalues()(P - 1);
    e.condition_number =
        lo > Scalar(0) ? Scalar(sqrt(hi / lo)) : std::numeric_limits<Scalar>::infinity();
  }
  const long equations = N * ne.samples;
  // w: each joint's weight 1 / sigma_k^2.
  auto solve_weighted = [&](const Scalar* w, Vector& theta, Matrix& cov) noexcept -> bool {
    Matrix W = Matrix::Zero();
    Vector rhs = Vector::Zero();
    for (int k = 0; k < N; ++k) {
      W += w[k] * ne.A[k];
      rhs += w[k] * ne.b[k];
    }
    if (prior != nullptr) {
      W.diagonal() += precision;
      rhs += precision.cwiseProduct(prior->mean);
    }
    const Matrix Ns = scale.asDiagonal() * W * scale.asDiagonal();
    Eigen::LDLT<Matrix> ldlt(Ns);
    if (ldlt.info() != Eigen::Success || !ldlt.isPositive()) return false;
    const Scalar dmin = ldlt.vectorD().minCoeff();
    const Scalar dmax = ldlt.vectorD().maxCoeff();
    if (!(dmin > dmax * Scalar(P) * std::numeric_limits<Scalar>::epsilon())) return false;
    theta = scale.cwiseProduct(ldlt.solve(Vector(scale.cwiseProduct(rhs))));
    cov = scale.asDiagonal() * ldlt.solve(Matrix(Matrix::Identity())) * scale.asDiagonal();
    return theta.allFinite() && cov.allFinite();
  };
  // Pass 1: each joint's variance from the prior model's residuals (or 1 without a prior), so
  // that the prior weighs about right; pass 2 and 3: the variances from the previous residuals.
  constexpr std::size_t kRows = static_cast<std::size_t>(N);
  Scalar var[kRows];
  for (int k = 0; k < N; ++k) var[k] = Scalar(1);
  if (prior != nullptr && ne.samples > 0) {
    for (int k = 0; k < N; ++k) {
      const Scalar v = ne.residual_sum(k, prior->mean) / Scalar(ne.samples);
      var[k] = v > Scalar(0) ? v : Scalar(1);
    }
  }
  Vector theta;
  Matrix cov;
  const Scalar dof = Scalar(equations) - Scalar(P);
  for (int pass = 0; pass < 3; ++pass) {
    Scalar weight[kRows];
    for (int k = 0; k < N; ++k) weight[k] = Scalar(1) / var[k];
    if (!solve_weighted(weight, theta, cov)) {
      // value: the condition number; a parameter is neither excited nor in the prior.
      return exoleg::detail::computation_error("regressor", Errc::singular,
                                               static_cast<double>(e.condition_number));
    }
    if (pass == 2) break;
    for (int k = 0; k < N; ++k) {
      // Degrees of freedom shared by the joints in proportion (P parameters in all).
      const Scalar d = dof > Scalar(0) ? dof / Scalar(N) : Scalar(1);
      const Scalar v = ne.residual_sum(k, theta) / d;
      // Floor: 1e-12 of the torque's mean square (noise-free data would give weights of 1/0).
      const Scalar floor =
          Scalar(1e-12) * ne.c[k] / Scalar(ne.samples) + std::numeric_limits<Scalar>::min();
      var[k] = v > floor ? v : floor;
    }
  }
  e.theta = theta;
  e.covariance = cov;
  e.std_errors = cov.diagonal().cwiseMax(Scalar(0)).cwiseSqrt();
  for (int k = 0; k < N; ++k) {
    e.rms_residual(k) =
        ne.samples > 0 ? Scalar(sqrt(ne.residual_sum(k, theta) / Scalar(ne.samples))) : Scalar(0);
  }
  return e;
}

}  // namespace exoleg::ident
