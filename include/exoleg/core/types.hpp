// exoleg: the fixed-size types every layer shares (Sophus' aliases pattern), the state layout
// and the one finiteness test.
//
// The state is x = [theta1, omega1, theta2, omega2] [rad, rad/s, rad, rad/s] (paper eq. 21):
// theta1 the shank's absolute angle from +x, theta2 the foot's angle relative to the shank
// (docs/model.md, "Conventions").
#pragma once

#include <Eigen/Core>
#include <array>
#include <type_traits>
#include <utility>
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

namespace detail {
// The element copies below are fold expressions over the joints, not loops: straight-line code
// at every optimization level (GCC -O2 keeps a counted loop of two trips as a loop, which cost
// the firmware's RK4 step 10 % of its instructions).
template <class Scalar, int S, std::size_t... I>
JointVector<Scalar, S / 2> angles_of(const Eigen::Matrix<Scalar, S, 1>& x,
                                     std::index_sequence<I...>) noexcept {
  JointVector<Scalar, S / 2> q;
  ((q(static_cast<Eigen::Index>(I)) = x(static_cast<Eigen::Index>(2 * I))), ...);
  return q;
}
template <class Scalar, int S, std::size_t... I>
JointVector<Scalar, S / 2> velocities_of(const Eigen::Matrix<Scalar, S, 1>& x,
                                         std::index_sequence<I...>) noexcept {
  JointVector<Scalar, S / 2> qd;
  ((qd(static_cast<Eigen::Index>(I)) = x(static_cast<Eigen::Index>(2 * I + 1))), ...);
  return qd;
}
}  // namespace detail

/// Joint angles [theta1, ..., thetaN] [rad] of a state of 2N entries.
template <class Scalar, int S>
JointVector<Scalar, S / 2> angles(const Eigen::Matrix<Scalar, S, 1>& x) noexcept {
  static_assert(S % 2 == 0, "a state has an angle and a velocity per joint");
  return detail::angles_of(x, std::make_index_sequence<static_cast<std::size_t>(S / 2)>{});
}
/// Joint velocities [omega1, ..., omegaN] [rad/s] of a state of 2N entries.
template <class Scalar, int S>
JointVector<Scalar, S / 2> velocities(const Eigen::Matrix<Scalar, S, 1>& x) noexcept {
  static_assert(S % 2 == 0, "a state has an angle and a velocity per joint");
  return detail::velocities_of(x, std::make_index_sequence<static_cast<std::size_t>(S / 2)>{});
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

namespace detail {
template <class Scalar, int N, std::size_t... I>
JointState<Scalar, N> make_state_of(const JointVector<Scalar, N>& q,
                                    const JointVector<Scalar, N>& qd,
                                    std::index_sequence<I...>) noexcept {
  JointState<Scalar, N> x;
  ((x(static_cast<Eigen::Index>(2 * I)) = q(static_cast<Eigen::Index>(I)),
    x(static_cast<Eigen::Index>(2 * I + 1)) = qd(static_cast<Eigen::Index>(I))),
   ...);
  return x;
}
template <class Scalar, int S, std::size_t... I>
Eigen::Matrix<Scalar, S, 1> state_rate_of(const Eigen::Matrix<Scalar, S, 1>& x,
                                          const JointVector<Scalar, S / 2>& qdd,
                                          std::index_sequence<I...>) noexcept {
  Eigen::Matrix<Scalar, S, 1> xd;
  ((xd(static_cast<Eigen::Index>(2 * I)) = x(static_cast<Eigen::Index>(2 * I + 1)),
    xd(static_cast<Eigen::Index>(2 * I + 1)) = qdd(static_cast<Eigen::Index>(I))),
   ...);
  return xd;
}
}  // namespace detail

/// The state of given angles [rad] and velocities [rad/s], in the paper's order.
template <class Scalar, int N>
JointState<Scalar, N> make_state(const JointVector<Scalar, N>& q,
                                 const detail::identity_t<JointVector<Scalar, N>>& qd) noexcept {
  return detail::make_state_of<Scalar, N>(q, qd,
                                          std::make_index_sequence<static_cast<std::size_t>(N)>{});
}
/// The state derivative [w1, qdd1, ..., wN, qddN] of a state x and joint accelerations qdd
/// [rad/s^2] (paper eq. 21/27).
template <class Scalar, int S>
Eigen::Matrix<Scalar, S, 1> state_rate(
    const Eigen::Matrix<Scalar, S, 1>& x,
    const detail::identity_t<JointVector<Scalar, S / 2>>& qdd) noexcept {
  return detail::state_rate_of<Scalar, S>(
      x, qdd, std::make_index_sequence<static_cast<std::size_t>(S / 2)>{});
}

namespace detail {
template <class F, std::size_t... I>
constexpr void for_each_joint_of(F& f, std::index_sequence<I...>) {
  (f(static_cast<int>(I)), ...);
}
template <class P, std::size_t... I>
constexpr int first_joint_of(P& p, std::index_sequence<I...>) {
  int found = -1;
  static_cast<void>(
      ((p(static_cast<int>(I)) ? (found = static_cast<int>(I), true) : false) || ...));
  return found;
}
}  // namespace detail

/// Calls f(joint) for joint = 0 .. N-1 in order (an int, a constant in each call), as
/// straight-line code: a fold expression, not a loop, at every optimization level (the
/// firmware's tick at -O2 counts its instructions; docs/firmware.md).
template <int N, class F>
constexpr void for_each_joint(F&& f) {
  detail::for_each_joint_of(f, std::make_index_sequence<static_cast<std::size_t>(N)>{});
}
/// The first joint in 0 .. N-1 for which p(joint) holds, or -1 (straight-line code, as
/// for_each_joint; p is not called after the first that holds).
template <int N, class P>
constexpr int first_joint(P&& p) {
  return detail::first_joint_of(p, std::make_index_sequence<static_cast<std::size_t>(N)>{});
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
