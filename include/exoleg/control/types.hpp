// exoleg control: the types every controller, reference and the supervisor share, and the
// torque saturation.
//
// Every type is templated on the number of joints N, 2 by default (knee and ankle, the paper's
// leg; 3: hip, knee and ankle, model/chain.hpp). Fixed size, allocation-free, noexcept and free
// of double arithmetic: the firmware runs this in float on the motor controller every tick.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <type_traits>

#include "exoleg/dynamics/chain.hpp"
#include "exoleg/dynamics/dynamics.hpp"

namespace exoleg::control {

/// A default per joint: `two` for the 2-link leg (knee, ankle), `three` for the 3-link leg
/// (hip, knee, ankle), as a vector of N joints (the gains' and the patient's defaults).
template <class Scalar, int N>
JointVector<Scalar, N> joint_defaults(const std::array<double, 2>& two,
                                      const std::array<double, 3>& three) noexcept {
  static_assert(N == 2 || N == 3, "two or three joints");
  JointVector<Scalar, N> v;
  for (int i = 0; i < N; ++i) {
    const auto k = static_cast<std::size_t>(i);
    v(i) = static_cast<Scalar>(N == 2 ? two[k] : three[k]);
  }
  return v;
}

/// A joint-space reference at one instant, in model angles (docs/model.md).
template <class Scalar, int N = 2>
struct Reference {
  JointVector<Scalar, N> q = JointVector<Scalar, N>::Zero();    ///< angles [theta1, ...] [rad]
  JointVector<Scalar, N> qd = JointVector<Scalar, N>::Zero();   ///< velocities [rad/s]
  JointVector<Scalar, N> qdd = JointVector<Scalar, N>::Zero();  ///< accelerations [rad/s^2]

  /// The reference as a state [theta1, omega1, theta2, omega2, ...].
  [[nodiscard]] JointState<Scalar, N> state() const noexcept { return make_state(q, qd); }

  template <class Other>
  [[nodiscard]] Reference<Other, N> cast() const noexcept {
    return Reference<Other, N>{q.template cast<Other>(), qd.template cast<Other>(),
                               qdd.template cast<Other>()};
  }
};

/// A reference held still at q (zero velocity and acceleration): a set point of as many
/// joints as q has entries, in q's scalar, or in `Scalar` when it is given
/// (set_point<float>(q_double.cast<float>()), an Eigen expression, works too).
template <class Scalar = void, class Derived>
Reference<std::conditional_t<std::is_void_v<Scalar>, typename Derived::Scalar, Scalar>,
          Derived::RowsAtCompileTime>
set_point(const Eigen::MatrixBase<Derived>& q) noexcept {
  using S = std::conditional_t<std::is_void_v<Scalar>, typename Derived::Scalar, Scalar>;
  static_assert(Derived::ColsAtCompileTime == 1, "a set point is a vector of joint angles");
  Reference<S, Derived::RowsAtCompileTime> r;
  r.q = q.template cast<S>();
  return r;
}

/// Bits of Command::saturated: bit i is joint i (for the 2-link leg these two; the 3-link
/// leg's are 1 hip, 2 knee, 4 ankle).
enum SaturationBit : std::uint8_t {
  kKneeSaturated = 1U,   ///< the knee torque was clipped to its limit
  kAnkleSaturated = 2U,  ///< the ankle torque was clipped to its limit
};

/// The Command::saturated bit of joint i: 1 << i.
constexpr std::uint8_t saturation_bit(int joint) noexcept {
  return static_cast<std::uint8_t>(1U << static_cast<unsigned>(joint));
}

/// What a controller asks the motors for, after saturation.
/// Invariant: |torque(i)| <= limit(i) for the limit it was saturated with; torque is finite
/// whenever `requested` is (a non-finite request gives zero torque and every saturation bit).
template <class Scalar, int N = 2>
struct Command {
  JointVector<Scalar, N> torque = JointVector<Scalar, N>::Zero();  ///< saturated [N m]
  JointVector<Scalar, N> requested = JointVector<Scalar, N>::Zero();  ///< before saturation
  std::uint8_t saturated = 0;  ///< SaturationBit flags (saturation_bit(i) of joint i)

  [[nodiscard]] bool is_saturated() const noexcept { return saturated != 0; }
};

/// Clips each joint torque to [-limit, limit] [N m]. A NaN request becomes 0 and is flagged
/// as saturated, so nothing non-finite ever reaches a motor.
template <class Scalar, int N>
Command<Scalar, N> saturate(const Eigen::Matrix<Scalar, N, 1>& requested,
                            const detail::identity_t<Eigen::Matrix<Scalar, N, 1>>& limit) noexcept {
  Command<Scalar, N> c;
  c.requested = requested;
  for_each_joint<N>([&](auto i) {
    const Scalar t = requested(i);
    const std::uint8_t bit = saturation_bit(i);
    if (!is_finite(t)) {  // NaN or infinite: no torque (the supervisor faults on it)
      c.torque(i) = Scalar(0);
      c.saturated = static_cast<std::uint8_t>(c.saturated | bit);
    } else if (t > limit(i)) {
      c.torque(i) = limit(i);
      c.saturated = static_cast<std::uint8_t>(c.saturated | bit);
    } else if (t < -limit(i)) {
      c.torque(i) = -limit(i);
      c.saturated = static_cast<std::uint8_t>(c.saturated | bit);
    } else {
      c.torque(i) = t;
    }
  });
  return c;
}

/// Diagonal joint-space gains, one value per joint.
template <class Scalar, int N = 2>
struct JointGains {
  JointVector<Scalar, N> kp;  ///< stiffness [N m/rad] (PD) or [1/s^2] (computed torque)
  JointVector<Scalar, N> kd;  ///< damping [N m s/rad] (PD) or [1/s] (computed torque)
};

}  // namespace exoleg::control
