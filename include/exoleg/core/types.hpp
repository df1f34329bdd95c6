// exoleg: the fixed-size types every layer shares (Sophus' aliases pattern), the state layout
// and the one finiteness test.
//
// The state is x = [theta1, omega1, theta2, omega2] [rad, rad/s, rad, rad/s] (paper eq. 21):
// theta1 the shank's absolute angle from +x, theta2 the foot's angle relative to the shank
// (docs/model.md, "Conventions").
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstddef>

namespace exoleg {

// The fixed sizes of a 2-DOF leg: 2 joints, 4 states (rows x columns).
template <class Scalar> using Vector2 = Eigen::Matrix<Scalar, 2, 1>;
template <class Scalar> using Matrix2 = Eigen::Matrix<Scalar, 2, 2>;
template <class Scalar> using Vector4 = Eigen::Matrix<Scalar, 4, 1>;
template <class Scalar> using Matrix4 = Eigen::Matrix<Scalar, 4, 4>;
template <class Scalar> using Matrix42 = Eigen::Matrix<Scalar, 4, 2>;
template <class Scalar> using Matrix24 = Eigen::Matrix<Scalar, 2, 4>;

/// The state x = [theta1, omega1, theta2, omega2] [rad, rad/s, rad, rad/s] (paper eq. 21).
template <class Scalar>
using State = Vector4<Scalar>;

using Vector2d = Vector2<double>;
using Vector2f = Vector2<float>;
using Stated = State<double>;
using Statef = State<float>;

// The fixed sizes of an N-link leg (N = 2: knee and ankle; N = 3: hip, knee and ankle): N
// joints, 2N states. For N = 2 they are the aliases above.
template <class Scalar, int N>
using JointVector = Eigen::Matrix<Scalar, N, 1>;
template <class Scalar, int N>
using JointMatrix = Eigen::Matrix<Scalar, N, N>;
/// One T per joint or link of an N-link leg (std::array of N).
template <class T, int N>
using JointArray = std::array<T, static_cast<std::size_t>(N)>;
/// The state of an N-link leg, [theta1, omega1, ..., thetaN, omegaN] [rad, rad/s] (the
/// paper's eq. 21 order, joint by joint); State<Scalar> for N = 2.
template <class Scalar, int N>
using JointState = Eigen::Matrix<Scalar, 2 * N, 1>;

/// Joint angles [theta1, ..., thetaN] [rad] of a state of 2N entries.
template <class Scalar, int S>
JointVector<Scalar, S / 2> angles(const Eigen::Matrix<Scalar, S, 1>& x) noexcept {
  static_assert(S % 2 == 0, "a state has an angle and a velocity per joint");
  JointVector<Scalar, S / 2> q;
  for (int i = 0; i < S / 2; ++i) q(i) = x(2 * i);
  return q;
}
/// Joint velocities [omega1, ..., omegaN] [rad/s] of a state of 2N entries.
template <class Scalar, int S>
JointVector<Scalar, S / 2> velocities(const Eigen::Matrix<Scalar, S, 1>& x) noexcept {
  static_assert(S % 2 == 0, "a state has an angle and a velocity per joint");
  JointVector<Scalar, S / 2> qd;
  for (int i = 0; i < S / 2; ++i) qd(i) = x(2 * i + 1);
  return qd;
}
namespace detail {
/// T itself, in a context where a template argument is not deduced (std::type_identity, C++20):
/// e.g. the size of a state is deduced from make_state's first argument and the second
/// converts to it (Vector2<double>::Zero(), an Eigen expression).
template <class T>
struct identity {
  using type = T;
};
template <class T>
using identity_t = typename identity<T>::type;
}  // namespace detail

/// The state of given angles [rad] and velocities [rad/s], in the paper's order.
template <class Scalar, int N>
JointState<Scalar, N> make_state(const JointVector<Scalar, N>& q,
                                 const detail::identity_t<JointVector<Scalar, N>>& qd) noexcept {
  JointState<Scalar, N> x;
  for (int i = 0; i < N; ++i) {
    x(2 * i) = q(i);
    x(2 * i + 1) = qd(i);
  }
  return x;
}
/// The state derivative [w1, qdd1, ..., wN, qddN] of a state x and joint accelerations qdd
/// [rad/s^2] (paper eq. 21/27).
template <class Scalar, int S>
Eigen::Matrix<Scalar, S, 1> state_rate(
    const Eigen::Matrix<Scalar, S, 1>& x,
    const detail::identity_t<JointVector<Scalar, S / 2>>& qdd) noexcept {
  Eigen::Matrix<Scalar, S, 1> xd;
  for (int i = 0; i < S / 2; ++i) {
    xd(2 * i) = x(2 * i + 1);
    xd(2 * i + 1) = qdd(i);
  }
  return xd;
}

/// Whether a scalar is finite (neither NaN nor infinite). Written with comparisons only, so it
/// works for every scalar with ordering (float, double, AutoDiff) and without <cmath>: NaN
/// fails both comparisons, and x - x is NaN for an infinity.
template <class Scalar>
constexpr bool is_finite(const Scalar& x) noexcept {
  const Scalar d = x - x;
  return d == d;
}

/// Whether every entry of an Eigen object (or a scalar) is finite: MuJoCo's one `mju_isBad`.
template <class Derived>
bool all_finite(const Eigen::DenseBase<Derived>& v) noexcept {
  for (Eigen::Index j = 0; j < v.cols(); ++j) {
    for (Eigen::Index i = 0; i < v.rows(); ++i) {
      if (!is_finite(v(i, j))) return false;
    }
  }
  return true;
}

}  // namespace exoleg
