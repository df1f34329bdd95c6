// exoleg control: the continuous algebraic Riccati equation (CARE)
//
//   A'P + P A - P B R^-1 B' P + Q = 0,
//
// solved for its stabilizing solution P = P' >= 0 by the matrix sign function of the
// Hamiltonian (Roberts 1971/1980; Gardiner & Laub, "A generalization of the matrix-sign-function
// solution for algebraic Riccati equations", Int. J. Control 44, 1986; Higham, "Functions of
// Matrices", SIAM 2008, ch. 5 and sec. 2.4), and independently by Kleinman's Newton iteration
// (Kleinman, "On an iterative technique for Riccati equation computations", IEEE TAC 13, 1968)
// on Lyapunov equations solved through their Kronecker form.
//
// Fixed size (n states, m inputs as template parameters), no allocation, noexcept. Meant for
// design time (desktop or once at start-up), not for every tick.
#pragma once

#include <Eigen/Core>
#include <Eigen/LU>
#include <Eigen/QR>

#include "exoleg/core/error.hpp"
#include "exoleg/core/types.hpp"

namespace exoleg::control {

/// A stabilizing Riccati solution. The solvers return it in a Result: its Error (field "care"
/// or "care_kleinman") says why there is none: Errc::not_stabilizable (e.g. (A, B) not
/// stabilizable), Errc::not_converged (no convergence in max_iterations), Errc::singular.
template <class Scalar, int N>
struct CareSolution {
  Eigen::Matrix<Scalar, N, N> P = Eigen::Matrix<Scalar, N, N>::Zero();
  int iterations = 0;
};

/// Residual A'P + P A - P B R^-1 B' P + Q of a candidate P (zero for a solution).
template <class Scalar, int N, int M>
Eigen::Matrix<Scalar, N, N> care_residual(const Eigen::Matrix<Scalar, N, N>& A,
                                          const Eigen::Matrix<Scalar, N, M>& B,
                                          const Eigen::Matrix<Scalar, N, N>& Q,
                                          const Eigen::Matrix<Scalar, M, M>& R,
                                          const Eigen::Matrix<Scalar, N, N>& P) noexcept {
  const Eigen::Matrix<Scalar, M, N> RinvBtP = R.partialPivLu().solve(B.transpose() * P);
  return A.transpose() * P + P * A - P * B * RinvBtP + Q;
}

/// Stabilizing solution of the CARE by the matrix sign function of the Hamiltonian
///   H = [A, -B R^-1 B'; -Q, -A'].
/// Newton's iteration Z <- (c Z + (c Z)^-1) / 2 with determinant scaling c = |det Z|^(-1/2n)
/// (Byers 1987) converges to W = sign(H); the stable invariant subspace is the null space of
/// W + I, spanned by [I; P], so P solves the overdetermined (2n x n) system
///   [W12; W22 + I] P = -[W11 + I; W21]
/// (least squares by column-pivoting Householder QR), then is symmetrized.
/// \param[in] Q state weight, symmetric >= 0; R input weight, symmetric > 0
template <class Scalar, int N, int M>
Result<CareSolution<Scalar, N>> solve_care(const Eigen::Matrix<Scalar, N, N>& A,
                                           const Eigen::Matrix<Scalar, N, M>& B,
                                           const Eigen::Matrix<Scalar, N, N>& Q,
                                           const Eigen::Matrix<Scalar, M, M>& R,
                                           int max_iterations = 100) noexcept {
  using std::abs;
  using std::exp;
  using std::log;
  using std::sqrt;
  using Mat2N = Eigen::Matrix<Scalar, 2 * N, 2 * N>;
  using MatN = Eigen::Matrix<Scalar, N, N>;
  CareSolution<Scalar, N> out;

  const MatN G = B * R.partialPivLu().solve(B.transpose());
  if (!all_finite(G)) return detail::computation_error("care", Errc::singular);  // R singular
  Mat2N Z;
  Z.template topLeftCorner<N, N>() = A;
  Z.template topRightCorner<N, N>() = -G;
  Z.template bottomLeftCorner<N, N>() = -Q;
  Z.template bottomRightCorner<N, N>() = -A.transpose();

  const Scalar tol = Scalar(100) * Eigen::NumTraits<Scalar>::epsilon();
  const Scalar loose = sqrt(tol);
  Scalar previous_change = Eigen::NumTraits<Scalar>::highest();
  bool converged = false;
  for (int k = 0; k < max_iterations; ++k) {
    const Eigen::PartialPivLU<Mat2N> lu(Z);
    // log|det Z| from the LU factors (avoids overflow of det itself in float).
    Scalar log_det = Scalar(0);
    for (int i = 0; i < 2 * N; ++i) log_det += log(abs(lu.matrixLU()(i, i)));
    // Singular Z: H has an eigenvalue on the imaginary axis (no stabilizing solution).
    if (!(log_det > -Eigen::NumTraits<Scalar>::highest())) {
      return detail::computation_error("care", Errc::not_stabilizable);
    }
    // Scaling only while far from convergence; plain Newton at the end converges quadratically.
    const Scalar c = k < 10 ? exp(-log_det / Scalar(2 * N)) : Scalar(1);
    const Mat2N Zinv = lu.inverse();
    const Mat2N next = Scalar(0.5) * (c * Z + Zinv / c);
    const Scalar change = (next - Z).cwiseAbs().colwise().sum().maxCoeff();
    const Scalar size = next.cwiseAbs().colwise().sum().maxCoeff();
    Z = next;
    out.iterations = k + 1;
    if (!is_finite(change)) {
      return detail::computation_error("care", Errc::not_converged, out.iterations);
    }
    // Converged, or stagnated at rounding level (float) after getting close.
    if (change <= tol * size || (change <= loose * size && change >= previous_change)) {
      converged = true;
      break;
    }
    previous_change = change;
  }
  if (!converged) return detail::computation_error("care", Errc::not_converged, out.iterations);

  const MatN I = MatN::Identity();
  Eigen::Matrix<Scalar, 2 * N, N> lhs;
  lhs.template topRows<N>() = Z.template topRightCorner<N, N>();
  lhs.template bottomRows<N>() = Z.template bottomRightCorner<N, N>() + I;
  Eigen::Matrix<Scalar, 2 * N, N> rhs;
  rhs.template topRows<N>() = -(Z.template topLeftCorner<N, N>() + I);
  rhs.template bottomRows<N>() = -Z.template bottomLeftCorner<N, N>();
  const Eigen::ColPivHouseholderQR<Eigen::Matrix<Scalar, 2 * N, N>> qr(lhs);
  // No n-dimensional stable subspace: not stabilizable.
  if (qr.rank() < N) return detail::computation_error("care", Errc::not_stabilizable);
  const MatN P = qr.solve(rhs);
  out.P = Scalar(0.5) * (P + P.transpose());
  if (!all_finite(out.P)) return detail::computation_error("care", Errc::singular);
  return out;
}

/// Solution X of the Lyapunov equation F'X + X F + S = 0 through the Kronecker form
/// (I (x) F' + F' (x) I) vec(X) = -vec(S) (Horn & Johnson, "Topics in Matrix Analysis", 4.4).
/// Unique when no two eigenvalues of F sum to zero (e.g. F Hurwitz); otherwise the Kronecker
/// system is singular and the Error is {Errc::singular, "lyapunov"} (detected by a pivot of
/// the LU below N^2 eps times the largest).
template <class Scalar, int N>
Result<Eigen::Matrix<Scalar, N, N>> solve_lyapunov(const Eigen::Matrix<Scalar, N, N>& F,
                                                   const Eigen::Matrix<Scalar, N, N>& S) noexcept {
  using MatK = Eigen::Matrix<Scalar, N * N, N * N>;
  MatK K = MatK::Zero();
  const Eigen::Matrix<Scalar, N, N> Ft = F.transpose();
  // vec(F'X) = (I (x) F') vec X;  vec(X F) = (F' (x) I) vec X  (column-major vec).
  for (int j = 0; j < N; ++j) {
    K.template block<N, N>(j * N, j * N) += Ft;
    for (int i = 0; i < N; ++i) {
      K.template block<N, N>(i * N, j * N).diagonal().array() += Ft(i, j);
    }
  }
  Eigen::Matrix<Scalar, N * N, 1> s;
  for (int j = 0; j < N; ++j) s.template segment<N>(j * N) = S.col(j);
  const Eigen::PartialPivLU<MatK> lu(K);
  const Eigen::Matrix<Scalar, N * N, 1> pivots = lu.matrixLU().diagonal().cwiseAbs();
  if (!(pivots.minCoeff() >
        Scalar(N * N) * Eigen::NumTraits<Scalar>::epsilon() * pivots.maxCoeff())) {
    return detail::computation_error("lyapunov", Errc::singular);
  }
  const Eigen::Matrix<Scalar, N * N, 1> x = lu.solve(Eigen::Matrix<Scalar, N * N, 1>(-s));
  Eigen::Matrix<Scalar, N, N> X;
  for (int j = 0; j < N; ++j) X.col(j) = x.template segment<N>(j * N);
  return Eigen::Matrix<Scalar, N, N>(Scalar(0.5) * (X + X.transpose()));
}

/// Stabilizing CARE solution by Kleinman's iteration from a stabilizing gain K0 (A - B K0
/// Hurwitz): solve (A - B K)'P + P (A - B K) + Q + K'R K = 0, set K = R^-1 B' P, repeat.
/// Converges monotonically and quadratically (Kleinman 1968). An independent check of
/// solve_care.
template <class Scalar, int N, int M>
Result<CareSolution<Scalar, N>> solve_care_kleinman(const Eigen::Matrix<Scalar, N, N>& A,
                                                    const Eigen::Matrix<Scalar, N, M>& B,
                                                    const Eigen::Matrix<Scalar, N, N>& Q,
                                                    const Eigen::Matrix<Scalar, M, M>& R,
                                                    const Eigen::Matrix<Scalar, M, N>& K0,
                                                    int max_iterations = 50) noexcept {
  CareSolution<Scalar, N> out;
  Eigen::Matrix<Scalar, M, N> K = K0;
  Eigen::Matrix<Scalar, N, N> P_prev = Eigen::Matrix<Scalar, N, N>::Zero();
  const Eigen::PartialPivLU<Eigen::Matrix<Scalar, M, M>> Rlu(R);
  using std::sqrt;
  const Scalar tol = Scalar(100) * Eigen::NumTraits<Scalar>::epsilon();
  Scalar previous_change = Eigen::NumTraits<Scalar>::highest();
  for (int k = 0; k < max_iterations; ++k) {
    const Eigen::Matrix<Scalar, N, N> F = A - B * K;
    const Result<Eigen::Matrix<Scalar, N, N>> lyap =
        solve_lyapunov<Scalar, N>(F, Eigen::Matrix<Scalar, N, N>(Q + K.transpose() * R * K));
    // A singular Lyapunov system: A - B K has eigenvalues summing to zero (K not stabilizing).
    if (!lyap.ok()) return detail::computation_error("care_kleinman", Errc::singular);
    const Eigen::Matrix<Scalar, N, N>& P = lyap.value();
    K = Rlu.solve(B.transpose() * P);
    out.iterations = k + 1;
    if (!all_finite(P)) {
      return detail::computation_error("care_kleinman", Errc::not_converged, out.iterations);
    }
    const Scalar change = (P - P_prev).cwiseAbs().maxCoeff();
    P_prev = P;
    const Scalar size = P.cwiseAbs().maxCoeff();
    if (k > 0 &&
        (change <= tol * size || (change <= sqrt(tol) * size && change >= previous_change))) {
      out.P = P;
      return out;
    }
    previous_change = change;
  }
  return detail::computation_error("care_kleinman", Errc::not_converged, out.iterations);
}

}  // namespace exoleg::control
