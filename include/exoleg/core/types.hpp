// exoleg: the fixed-size types every layer shares (Sophus' aliases pattern), the state layout
// and the one finiteness test.
//
// The state is x = [theta1, omega1, theta2, omega2] [rad, rad/s, rad, rad/s] (paper eq. 21):
// theta1 the shank's absolute angle from +x, theta2 the foot's angle relative to the shank
// (docs/model.md, "Conventions").
#pragma once

#include <Eigen/Core>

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

/// Joint angles [theta1, theta2] [rad] of a state.
template <class Scalar>
Vector2<Scalar> angles(const State<Scalar>& x) noexcept {
  return Vector2<Scalar>(x(0), x(2));
}
/// Joint velocities [omega1, omega2] [rad/s] of a state.
template <class Scalar>
Vector2<Scalar> velocities(const State<Scalar>& x) noexcept {
  return Vector2<Scalar>(x(1), x(3));
}
/// The state of given angles [rad] and velocities [rad/s], in the paper's order.
template <class Scalar>
State<Scalar> make_state(const Vector2<Scalar>& q, const Vector2<Scalar>& qd) noexcept {
  State<Scalar> x;
  x << q(0), qd(0), q(1), qd(1);
  return x;
}
/// The state derivative [w1, qdd1, w2, qdd2] of a state x and joint accelerations qdd
/// [rad/s^2] (paper eq. 21/27).
template <class Scalar>
State<Scalar> state_rate(const State<Scalar>& x, const Vector2<Scalar>& qdd) noexcept {
  State<Scalar> xd;
  xd << x(1), qdd(0), x(3), qdd(1);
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
