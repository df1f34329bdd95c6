// exoleg: analysis of a linear(ized) model xdot = A x + B u, y = C x (linearize.hpp).
//
// Modes (eigenvalues, natural frequencies, damping ratios), the controllability and
// observability matrices of the paper's section 4 (eq. 34-35) and their numerical rank, the
// per-input / per-output matrices (the paper's Co1, Co2, O1, O2), the Popov-Belevitch-Hautus
// test per eigenvalue, and the Gramians from a continuous Lyapunov equation when A is stable.
// References: Chen, "Linear System Theory and Design", 3rd ed., sec. 6.2 (controllability,
// Gramians, PBH), sec. 5.4 (Lyapunov equation); Golub & Van Loan, "Matrix Computations",
// 4th ed., sec. 2.4.8 and 5.4.1 (numerical rank from the SVD).
//
// Everything is fixed size, templated on the number of states S (4 for the 2-link leg, 6 for
// the 3-link one, model/chain.hpp) and deduced from A. Eigen's EigenSolver and JacobiSVD on
// fixed-size matrices, and the fixed S^2 x S^2 LU of the Lyapunov solve, do not allocate
// (tests/noalloc/test_noalloc_linear.cpp).
// Real scalars only (float, double): eigenvalue and singular-value decompositions are not
// differentiable here.
#pragma once

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <Eigen/SVD>
#include <algorithm>
#include <array>
#include <complex>
#include <limits>

#include "exoleg/linear/linearize.hpp"

namespace exoleg {

template <class Scalar, int S = 4>
using ComplexVector = Eigen::Matrix<std::complex<Scalar>, S, 1>;
template <class Scalar>
using ComplexVector4 = ComplexVector<Scalar, 4>;

/// The modes of A (S states): eigenvalues, sorted by natural frequency, then by imaginary part.
template <class Scalar, int S = 4>
struct Modes {
  ComplexVector<Scalar, S> eigenvalues;            ///< lambda_i [1/s]
  Eigen::Matrix<Scalar, S, 1> natural_frequency;  ///< wn_i = |lambda_i| [rad/s]
  /// zeta_i = -Re(lambda_i) / |lambda_i| (= -cos(arg lambda_i), MATLAB's `damp` convention,
  /// which gives -1 for lambda = 0); < 0 for an unstable mode.
  Eigen::Matrix<Scalar, S, 1> damping_ratio;
};

/// Eigenvalues of A with their natural frequencies and damping ratios.
template <class Scalar, int S>
Modes<Scalar, S> modes(const Eigen::Matrix<Scalar, S, S>& A) noexcept {
  using std::abs;
  const Eigen::EigenSolver<Eigen::Matrix<Scalar, S, S>> es(A, /*computeEigenvectors=*/false);
  std::array<std::complex<Scalar>, static_cast<std::size_t>(S)> ev;
  for (int i = 0; i < S; ++i) ev[static_cast<std::size_t>(i)] = es.eigenvalues()(i);
  std::sort(ev.begin(), ev.end(), [](const std::complex<Scalar>& a, const std::complex<Scalar>& b) {
    const Scalar ra = abs(a);
    const Scalar rb = abs(b);
    if (ra != rb) return ra < rb;
    return a.imag() < b.imag();
  });
  Modes<Scalar, S> md;
  for (int i = 0; i < S; ++i) {
    const std::complex<Scalar> l = ev[static_cast<std::size_t>(i)];
    const Scalar wn = abs(l);
    md.eigenvalues(i) = l;
    md.natural_frequency(i) = wn;
    md.damping_ratio(i) = wn > Scalar(0) ? -l.real() / wn : Scalar(-1);
  }
  return md;
}

/// Largest real part of the eigenvalues of A [1/s] (the spectral abscissa).
template <class Scalar, int S>
Scalar spectral_abscissa(const Eigen::Matrix<Scalar, S, S>& A) noexcept {
  const Eigen::EigenSolver<Eigen::Matrix<Scalar, S, S>> es(A, false);
  return es.eigenvalues().real().maxCoeff();
}

/// Margin below which a real part counts as zero: sqrt(eps) max(1, max |lambda|). A frictionless
/// leg has purely imaginary modes that a 4x4 eigensolver returns with real parts of order
/// eps |A|; this keeps them from being called stable.
template <class Scalar, int S>
Scalar stability_margin(const Modes<Scalar, S>& md) noexcept {
  using std::sqrt;
  return sqrt(std::numeric_limits<Scalar>::epsilon()) *
         std::max(Scalar(1), md.natural_frequency.maxCoeff());
}

/// Asymptotically stable: every eigenvalue has Re(lambda) < -stability_margin.
template <class Scalar, int S>
bool is_stable(const Modes<Scalar, S>& md) noexcept {
  return md.eigenvalues.real().maxCoeff() < -stability_margin(md);
}

/// Controllability matrix Co = [B, AB, ..., A^(S-1) B] (S x S NU; 4 x 8 for the 2-link leg)
/// (paper eq. 34, Chen eq. 6.2).
template <class Scalar, int NU, int S>
Eigen::Matrix<Scalar, S, S * NU> controllability_matrix(
    const Eigen::Matrix<Scalar, S, S>& A, const Eigen::Matrix<Scalar, S, NU>& B) noexcept {
  Eigen::Matrix<Scalar, S, S * NU> Co;
  Eigen::Matrix<Scalar, S, NU> block = B;
  for (int k = 0; k < S; ++k) {
    Co.template middleCols<NU>(k * NU) = block;
    block = (A * block).eval();
  }
  return Co;
}

/// Observability matrix O = [C; CA; ...; CA^(S-1)] (S NY x S) (paper eq. 35, Chen eq. 6.21).
template <class Scalar, int NY, int S>
Eigen::Matrix<Scalar, S * NY, S> observability_matrix(
    const Eigen::Matrix<Scalar, S, S>& A, const Eigen::Matrix<Scalar, NY, S>& C) noexcept {
  Eigen::Matrix<Scalar, S * NY, S> O;
  Eigen::Matrix<Scalar, NY, S> block = C;
  for (int k = 0; k < S; ++k) {
    O.template middleRows<NY>(k * NY) = block;
    block = (block * A).eval();
  }
  return O;
}

/// Controllability matrix of input j alone, [b_j, A b_j, ..., A^(S-1) b_j] (S x S): the
/// paper's Co1 (j = 0, knee torque) and Co2 (j = 1, ankle torque) of section 4.
template <class Scalar, int S, int NU>
Eigen::Matrix<Scalar, S, S> input_controllability_matrix(const Eigen::Matrix<Scalar, S, S>& A,
                                                         const Eigen::Matrix<Scalar, S, NU>& B,
                                                         int j) noexcept {
  return controllability_matrix<Scalar, 1>(A, Eigen::Matrix<Scalar, S, 1>(B.col(j)));
}

/// Observability matrix of output i alone, [c_i; c_i A; ...; c_i A^(S-1)] (S x S): the
/// paper's O1 (theta1) and O2 (theta2) of section 4 when C holds the angles.
template <class Scalar, int NY, int S>
Eigen::Matrix<Scalar, S, S> output_observability_matrix(const Eigen::Matrix<Scalar, S, S>& A,
                                                        const Eigen::Matrix<Scalar, NY, S>& C,
                                                        int i) noexcept {
  return observability_matrix<Scalar, 1>(A, Eigen::Matrix<Scalar, 1, S>(C.row(i)));
}

/// Singular values and numerical rank of a fixed-size matrix.
template <class Scalar, int N>
struct RankInfo {
  Eigen::Matrix<Scalar, N, 1> singular_values;  ///< sigma_1 >= ... >= sigma_N >= 0
  Scalar tolerance;                             ///< singular values above it count
  int rank;                                     ///< number of singular values > tolerance
};

/// The default rank tolerance max(rows, cols) * eps * sigma_max: the convention of MATLAB's
/// `rank` and NumPy's `matrix_rank` (Golub & Van Loan sec. 5.4.1); it treats as zero what
/// rounding in the matrix itself cannot tell from zero.
template <class Scalar>
Scalar default_rank_tolerance(int rows, int cols, const Scalar& sigma_max) noexcept {
  return static_cast<Scalar>(std::max(rows, cols)) * std::numeric_limits<Scalar>::epsilon() *
         sigma_max;
}

/// The square size numerical_rank() pads a matrix to: 16 for every matrix of the 2-link leg
/// (the observability matrix of the full-state output and the real embedding of the PBH test
/// are the largest), 36 beyond (the 3-link leg's: its full-state observability matrix is
/// 36 x 6). Two JacobiSVDs per scalar, not one per matrix shape.
inline constexpr int kMaxRankMatrixSize = 36;
constexpr int rank_padding(int rows, int cols) noexcept {
  return rows <= 16 && cols <= 16 ? 16 : kMaxRankMatrixSize;
}

/// Singular values (JacobiSVD) and the numerical rank of M.
///
/// M is padded with zeros into one 16 x 16 matrix (36 x 36 for the larger matrices of the
/// 3-link leg, rank_padding): [M 0; 0 0] has the singular values of M and
/// zeros (Golub & Van Loan sec. 2.4), so the N = min(R, C) largest are those of M. This compiles
/// one JacobiSVD per scalar (square, without a QR preconditioner) instead of one per matrix
/// shape, which was most of the build time of everything that analyses a model; the run time
/// (some microseconds) does not matter off the control loop.
/// \param[in] tolerance threshold on the singular values; negative: default_rank_tolerance
template <class Derived>
RankInfo<typename Eigen::NumTraits<typename Derived::Scalar>::Real,
         (Derived::RowsAtCompileTime < Derived::ColsAtCompileTime ? Derived::RowsAtCompileTime
                                                                  : Derived::ColsAtCompileTime)>
numerical_rank(const Eigen::MatrixBase<Derived>& M,
               typename Eigen::NumTraits<typename Derived::Scalar>::Real tolerance =
                   typename Eigen::NumTraits<typename Derived::Scalar>::Real(-1)) noexcept {
  using Real = typename Eigen::NumTraits<typename Derived::Scalar>::Real;
  constexpr int R = Derived::RowsAtCompileTime;
  constexpr int C = Derived::ColsAtCompileTime;
  constexpr int N = R < C ? R : C;
  static_assert(R > 0 && C > 0, "numerical_rank takes fixed-size matrices");
  static_assert(R <= kMaxRankMatrixSize && C <= kMaxRankMatrixSize,
                "numerical_rank takes matrices up to 36 x 36");
  constexpr int P = rank_padding(R, C);
  using Square = Eigen::Matrix<typename Derived::Scalar, P, P>;
  Square padded = Square::Zero();
  padded.template topLeftCorner<R, C>() = M;
  const Eigen::JacobiSVD<Square, Eigen::NoQRPreconditioner> svd{padded};
  RankInfo<Real, N> info;
  info.singular_values = svd.singularValues().template head<N>();
  info.tolerance =
      tolerance >= Real(0) ? tolerance : default_rank_tolerance(R, C, info.singular_values(0));
  info.rank = 0;
  for (int i = 0; i < N; ++i) {
    if (info.singular_values(i) > info.tolerance) ++info.rank;
  }
  return info;
}

/// The Popov-Belevitch-Hautus test at one eigenvalue lambda of A (Chen Theorem 6.1 (4) and
/// 6.O1 (4)): the mode is controllable iff [lambda I - A, B] has rank S (the number of
/// states), observable iff [lambda I - A; C] has rank S. The smallest singular values say how close to losing it.
template <class Scalar>
struct PbhMode {
  std::complex<Scalar> eigenvalue;
  Scalar controllability_sigma_min;  ///< smallest singular value of [lambda I - A, B]
  Scalar observability_sigma_min;    ///< smallest singular value of [lambda I - A; C]
  bool controllable;
  bool observable;
};

namespace detail {

/// Numerical rank of the complex matrix X + iY (R x C), computed in real arithmetic from its
/// real embedding [X, -Y; Y, X] (2R x 2C), whose singular values are those of X + iY, each
/// twice (Horn & Johnson, Matrix Analysis, sec. 1.3 problem 29 / the "realification" of a
/// complex matrix). Real arithmetic keeps Eigen's SSE complex<float> packet loads, which read
/// an 8-byte double from a 4-byte-aligned std::complex<float> (undefined behaviour that
/// UBSan reports), out of the float build. The tolerance is the one numerical_rank() would use
/// on the R x C complex matrix; of each equal pair the smaller singular value is kept.
template <class Scalar, int R, int C>
RankInfo<Scalar, (R < C ? R : C)> complex_rank(const Eigen::Matrix<Scalar, R, C>& X,
                                               const Eigen::Matrix<Scalar, R, C>& Y) noexcept {
  constexpr int N = R < C ? R : C;
  Eigen::Matrix<Scalar, 2 * R, 2 * C> real;
  real << X, -Y, Y, X;
  const RankInfo<Scalar, 2 * N> twice = numerical_rank(real);
  RankInfo<Scalar, N> info;
  for (int k = 0; k < N; ++k) info.singular_values(k) = twice.singular_values(2 * k + 1);
  info.tolerance = default_rank_tolerance(R, C, twice.singular_values(0));
  info.rank = 0;
  for (int k = 0; k < N; ++k) {
    if (info.singular_values(k) > info.tolerance) ++info.rank;
  }
  return info;
}

}  // namespace detail

/// PBH test for the 2N eigenvalues of A (in the order of modes(A)).
template <class Scalar, int NY, int N>
std::array<PbhMode<Scalar>, static_cast<std::size_t>(2 * N)> pbh_test(
    const StateSpace<Scalar, NY, N>& ss) noexcept {
  constexpr int S = 2 * N;
  using MatrixS = Eigen::Matrix<Scalar, S, S>;
  const Modes<Scalar, S> md = modes(ss.A);
  std::array<PbhMode<Scalar>, static_cast<std::size_t>(S)> out{};
  for (int i = 0; i < S; ++i) {
    const std::complex<Scalar> l = md.eigenvalues(i);
    // lambda I - A = (Re(lambda) I - A) + i Im(lambda) I.
    const MatrixS shifted_re = MatrixS::Identity() * l.real() - ss.A;
    const MatrixS shifted_im = MatrixS::Identity() * l.imag();
    Eigen::Matrix<Scalar, S, S + N> ctrl_re;
    Eigen::Matrix<Scalar, S, S + N> ctrl_im;
    ctrl_re << shifted_re, ss.B;
    ctrl_im << shifted_im, Eigen::Matrix<Scalar, S, N>::Zero();
    Eigen::Matrix<Scalar, S + NY, S> obs_re;
    Eigen::Matrix<Scalar, S + NY, S> obs_im;
    obs_re << shifted_re, ss.C;
    obs_im << shifted_im, Eigen::Matrix<Scalar, NY, S>::Zero();
    const auto rc = detail::complex_rank(ctrl_re, ctrl_im);
    const auto ro = detail::complex_rank(obs_re, obs_im);
    PbhMode<Scalar>& p = out[static_cast<std::size_t>(i)];
    p.eigenvalue = l;
    p.controllability_sigma_min = rc.singular_values(S - 1);
    p.observability_sigma_min = ro.singular_values(S - 1);
    p.controllable = rc.rank == S;
    p.observable = ro.rank == S;
  }
  return out;
}

/// Solves the continuous Lyapunov equation A X + X A' + Q = 0 for X (S x S), which has a unique
/// solution when no two eigenvalues of A sum to zero, and X = int_0^inf e^(At) Q e^(A't) dt
/// when A is stable (Chen sec. 5.4). Written as the S^2 x S^2 Kronecker system
/// (I (x) A + A (x) I) vec(X) = -vec(Q) and solved with a full-pivoting LU (fixed size, no
/// allocation); the result is symmetrized for a symmetric Q.
/// \return X, or the Error {Errc::singular, "lyapunov"} when A has eigenvalues summing to ~0.
template <class Scalar, int S>
Result<Eigen::Matrix<Scalar, S, S>> try_solve_lyapunov(
    const Eigen::Matrix<Scalar, S, S>& A, const Eigen::Matrix<Scalar, S, S>& Q) noexcept {
  using MatrixK = Eigen::Matrix<Scalar, S * S, S * S>;
  using VectorK = Eigen::Matrix<Scalar, S * S, 1>;
  MatrixK K = MatrixK::Zero();
  // vec is column-major: vec(X)(S j + i) = X(i, j). (A X)(i, j) = sum_k A(i, k) X(k, j);
  // (X A')(i, j) = sum_k X(i, k) A(j, k).
  for (int j = 0; j < S; ++j) {
    for (int i = 0; i < S; ++i) {
      for (int k = 0; k < S; ++k) {
        K(S * j + i, S * j + k) += A(i, k);
        K(S * j + i, S * k + i) += A(j, k);
      }
    }
  }
  VectorK q;
  for (int j = 0; j < S; ++j)
    for (int i = 0; i < S; ++i) q(S * j + i) = -Q(i, j);
  const Eigen::FullPivLU<MatrixK> lu(K);
  // Relative pivot threshold of the LU: the Kronecker sum is singular iff lambda_i + lambda_j
  // = 0 for some pair.
  if (!lu.isInvertible()) {
    return detail::computation_error("lyapunov", Errc::singular);
  }
  const VectorK v = lu.solve(q);
  Eigen::Matrix<Scalar, S, S> X;
  for (int j = 0; j < S; ++j)
    for (int i = 0; i < S; ++i) X(i, j) = v(S * j + i);
  if (Q.isApprox(Q.transpose())) X = (Scalar(0.5) * (X + X.transpose())).eval();
  return X;
}

/// Error returned by the Gramians for an A that is not asymptotically stable: the field
/// "max_real_eigenvalue" with its value [1/s], allowed below zero.
template <class Scalar, int S>
Error unstable_error(const Modes<Scalar, S>& md) noexcept {
  return Error{Errc::out_of_range,
               "max_real_eigenvalue",
               static_cast<double>(md.eigenvalues.real().maxCoeff()),
               -std::numeric_limits<double>::infinity(),
               -static_cast<double>(stability_margin(md)),
               "1/s"};
}

/// Controllability Gramian Wc = int_0^inf e^(At) B B' e^(A't) dt, the solution of
/// A Wc + Wc A' + B B' = 0 (Chen eq. 6.6); exists only for a stable A.
template <class Scalar, int NU, int S>
Result<Eigen::Matrix<Scalar, S, S>> try_controllability_gramian(
    const Eigen::Matrix<Scalar, S, S>& A, const Eigen::Matrix<Scalar, S, NU>& B) noexcept {
  const Modes<Scalar, S> md = modes(A);
  if (!is_stable(md)) return unstable_error(md);
  return try_solve_lyapunov<Scalar, S>(A, Eigen::Matrix<Scalar, S, S>(B * B.transpose()));
}

/// Observability Gramian Wo = int_0^inf e^(A't) C' C e^(At) dt, the solution of
/// A' Wo + Wo A + C' C = 0 (Chen eq. 6.27); exists only for a stable A.
template <class Scalar, int NY, int S>
Result<Eigen::Matrix<Scalar, S, S>> try_observability_gramian(
    const Eigen::Matrix<Scalar, S, S>& A, const Eigen::Matrix<Scalar, NY, S>& C) noexcept {
  const Modes<Scalar, S> md = modes(A);
  if (!is_stable(md)) return unstable_error(md);
  return try_solve_lyapunov<Scalar, S>(Eigen::Matrix<Scalar, S, S>(A.transpose()),
                                       Eigen::Matrix<Scalar, S, S>(C.transpose() * C));
}

/// Everything the paper's section 4 asks of a linear model, and more, in one value: for N
/// joints (S = 2N states, N inputs, NY outputs).
template <class Scalar, int NY, int N = 2>
struct LinearAnalysis {
  static constexpr int S = 2 * N;
  Modes<Scalar, S> modes;
  bool stable;                                        ///< is_stable(modes)
  Eigen::Matrix<Scalar, S, S * N> controllability;    ///< [B AB ... A^(S-1)B]
  RankInfo<Scalar, S> controllability_rank;           ///< full rank S: controllable
  Eigen::Matrix<Scalar, S * NY, S> observability;     ///< [C; CA; ...; CA^(S-1)]
  RankInfo<Scalar, S> observability_rank;             ///< full rank S: observable
  std::array<RankInfo<Scalar, S>, static_cast<std::size_t>(N)>
      input_rank;  ///< rank of Co1, Co2 (, Co3): each joint's torque alone
  std::array<RankInfo<Scalar, S>, static_cast<std::size_t>(NY)>
      output_rank;                                             ///< rank of O1, O2 (, ...)
  std::array<PbhMode<Scalar>, static_cast<std::size_t>(S)> pbh;  ///< PBH test per eigenvalue
  bool has_gramians;                                         ///< true when A is stable
  Eigen::Matrix<Scalar, S, S> controllability_gramian;       ///< valid if has_gramians
  Eigen::Matrix<Scalar, S, S> observability_gramian;         ///< valid if has_gramians
};

/// Analysis of a state-space model (see the members of LinearAnalysis).
template <class Scalar, int NY, int N>
LinearAnalysis<Scalar, NY, N> analyze(const StateSpace<Scalar, NY, N>& ss) noexcept {
  using MatrixS = Eigen::Matrix<Scalar, 2 * N, 2 * N>;
  LinearAnalysis<Scalar, NY, N> r;
  r.modes = modes(ss.A);
  r.stable = is_stable(r.modes);
  r.controllability = controllability_matrix<Scalar, N>(ss.A, ss.B);
  r.controllability_rank = numerical_rank(r.controllability);
  r.observability = observability_matrix<Scalar, NY>(ss.A, ss.C);
  r.observability_rank = numerical_rank(r.observability);
  for (int j = 0; j < N; ++j) {
    r.input_rank[static_cast<std::size_t>(j)] =
        numerical_rank(input_controllability_matrix(ss.A, ss.B, j));
  }
  for (int i = 0; i < NY; ++i) {
    r.output_rank[static_cast<std::size_t>(i)] =
        numerical_rank(output_observability_matrix<Scalar, NY>(ss.A, ss.C, i));
  }
  r.pbh = pbh_test(ss);
  r.has_gramians = false;
  r.controllability_gramian.setZero();
  r.observability_gramian.setZero();
  if (r.stable) {
    const Result<MatrixS> wc = try_controllability_gramian<Scalar, N>(ss.A, ss.B);
    const Result<MatrixS> wo = try_observability_gramian<Scalar, NY>(ss.A, ss.C);
    if (wc.ok() && wo.ok()) {
      r.has_gramians = true;
      r.controllability_gramian = wc.value();
      r.observability_gramian = wo.value();
    }
  }
  return r;
}

}  // namespace exoleg
