// Build support for exoleg's own programs (tests, the CLI), not part of the library: explicit
// instantiation declarations of the heaviest templates for float and double. A program that
// sees them (cmake/instances.cmake force-includes this header) does not instantiate these
// functions itself but links the one copy compiled once in exoleg_instances.cpp; the library's
// users see none of this. Only names are listed whose signatures are the library's: when a
// signature changes, change it here too (the build fails on a mismatch).
//
// The instantiated functions and why: linear/analysis.hpp's modes (EigenSolver), the Lyapunov
// solve (16 x 16 full-pivoting LU) and analyze (JacobiSVD ranks, complex PBH ranks) for the
// 2- and 4-output models; control/care.hpp's sign-function CARE solve (8 x 8 Hamiltonian).
#pragma once

// Eigen's run-time allocation check, on in every program that links the instances (it checks
// only while a test turns allocation off, Eigen::internal::set_is_malloc_allowed(false)): the
// no-allocation proofs (tests/noalloc) define it before Eigen, and all translation units of a
// program must see Eigen compiled the same way, the instantiations here included.
#ifndef EIGEN_RUNTIME_NO_MALLOC
#define EIGEN_RUNTIME_NO_MALLOC
#endif

#include "exoleg/control/care.hpp"
#include "exoleg/control/lqr.hpp"
#include "exoleg/linear/analysis.hpp"

// X(prefix, S) expands to the explicit instantiations for scalar S; prefix is `extern` for the
// declarations (this header) and empty for the definitions (exoleg_instances.cpp).
#define EXOLEG_ANALYSIS_INSTANCES(prefix, S)                                                     \
  prefix template Modes<S, 4> modes<S, 4>(const Matrix4<S>&) noexcept;                           \
  prefix template Result<Matrix4<S>> try_solve_lyapunov<S, 4>(const Matrix4<S>&,                 \
                                                              const Matrix4<S>&) noexcept;       \
  prefix template LinearAnalysis<S, 2> analyze<S, 2, 2>(const StateSpace<S, 2>&) noexcept;       \
  prefix template LinearAnalysis<S, 4> analyze<S, 4, 2>(const StateSpace<S, 4>&) noexcept;

#define EXOLEG_CONTROL_INSTANCES(prefix, S)                                                      \
  prefix template Result<CareSolution<S, 4>> solve_care<S, 4, 2>(                                \
      const Matrix4<S>&, const Matrix42<S>&, const Matrix4<S>&, const Matrix2<S>&, int) noexcept; \
  prefix template Result<LqrDesign<S>> design_lqr<S>(                                            \
      const DynamicsCoefficients<S>&, const Vector2<S>&, const LqrWeights<S>&) noexcept;

// The Eigen decompositions behind them, as whole classes (Eigen's own templates, instantiated at
// global scope): the one JacobiSVD of numerical_rank (16 x 16, no QR preconditioner), the
// EigenSolver of the modes, and the 16 x 16 LU of the Lyapunov solves.
#define EXOLEG_EIGEN_INSTANCES(prefix, S)                                                        \
  prefix template class Eigen::JacobiSVD<Eigen::Matrix<S, 16, 16>, Eigen::NoQRPreconditioner>;   \
  prefix template class Eigen::EigenSolver<Eigen::Matrix<S, 4, 4>>;                              \
  prefix template class Eigen::FullPivLU<Eigen::Matrix<S, 16, 16>>;                              \
  prefix template class Eigen::PartialPivLU<Eigen::Matrix<S, 16, 16>>;

#ifndef EXOLEG_INSTANCES_DEFINITION
EXOLEG_EIGEN_INSTANCES(extern, float)
EXOLEG_EIGEN_INSTANCES(extern, double)
namespace exoleg {
EXOLEG_ANALYSIS_INSTANCES(extern, float)
EXOLEG_ANALYSIS_INSTANCES(extern, double)
}  // namespace exoleg
namespace exoleg::control {
EXOLEG_CONTROL_INSTANCES(extern, float)
EXOLEG_CONTROL_INSTANCES(extern, double)
}  // namespace exoleg::control
#endif
