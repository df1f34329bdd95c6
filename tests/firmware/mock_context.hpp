// The mock hardware context of the firmware's host tests (moteus' pattern: the loop core is a
// template over its context): the loop reads the joint angles the test put in `next`, and the
// context records every torque command.
#pragma once

#include <cstdint>

#include "exoleg/core/types.hpp"

namespace exoleg::test {

template <class Scalar>
struct MockContext {
  Vector2<Scalar> next = Vector2<Scalar>::Zero();    ///< the angles the loop reads next [rad]
  Vector2<Scalar> torque = Vector2<Scalar>::Zero();  ///< the last command [N m]
  std::uint64_t commands = 0;                        ///< how many commands so far
  Vector2<Scalar> read_joint_angles() noexcept { return next; }
  void command_torque(const Vector2<Scalar>& t) noexcept {
    torque = t;
    ++commands;
  }
};

}  // namespace exoleg::test
