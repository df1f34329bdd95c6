// exoleg: clinical joint angles and range of motion (docs/model.md, "Clinical angles").
//
// The model measures theta1 as the absolute angle of the shank from +x and theta2 as the foot
// relative to the shank (paper Figure 3). A therapist reads knee flexion and ankle
// dorsiflexion/plantarflexion. The conversion depends on where the thigh is (the posture):
//
//   knee flexion       = thigh_angle - theta1      (0 = straight knee, positive = flexed)
//   ankle dorsiflexion = theta2 - pi/2             (0 = foot at right angles to the shank,
//                                                   positive = dorsiflexion, negative =
//                                                   plantarflexion)
//
// where thigh_angle is the direction of the hip-to-knee vector from +x. The default posture is
// seated with the thigh horizontal and the hip behind the knee (thigh_angle = 0), so the
// hanging shank (theta1 = -pi/2) is 90 degrees of knee flexion.
//
// Default range of motion: normal adult values of the American Academy of Orthopaedic Surgeons
// (AAOS, "Joint Motion: Method of Measuring and Recording", 1965; reprinted by Greene &
// Heckman, "The Clinical Measurement of Joint Motion", AAOS 1994): knee 0 to 135 degrees of
// flexion, ankle 20 degrees of dorsiflexion to 50 degrees of plantarflexion. In the default
// posture: theta1 in [-135, 0] deg, theta2 in [40, 110] deg.
//
// Fixed size, allocation-free, noexcept, free of double arithmetic (firmware-safe).
#pragma once

#include <Eigen/Core>

#include "exoleg/core/error.hpp"
#include "exoleg/core/constants.hpp"
#include "exoleg/core/types.hpp"

namespace exoleg {

/// Degrees to radians in the scalar type (the factor is rounded once, to Scalar).
template <class Scalar>
constexpr Scalar deg_to_rad(const Scalar& degrees) noexcept {
  return degrees * Scalar(kPi / 180.0);
}
/// Radians to degrees in the scalar type.
template <class Scalar>
constexpr Scalar rad_to_deg(const Scalar& radians) noexcept {
  return radians * Scalar(180.0 / kPi);
}

/// Where the thigh is while the exoskeleton works on the knee and ankle.
template <class Scalar>
struct Posture {
  /// Direction of the hip-to-knee vector, from +x, counter-clockwise [rad]. 0: seated, thigh
  /// horizontal, hip behind the knee (default). -pi/2: standing/lying with the hip above the
  /// knee (thigh vertical), where the hanging shank is a straight knee.
  Scalar thigh_angle = Scalar(0);
};

/// Joint angles as a therapist reads them.
template <class Scalar>
struct ClinicalAngles {
  Scalar knee_flexion;        ///< [rad], 0 = extended, positive = flexed
  Scalar ankle_dorsiflexion;  ///< [rad], 0 = neutral, positive = dorsiflexion
};

/// Model angles [theta1, theta2] [rad] -> clinical angles [rad] for a posture.
template <class Scalar>
ClinicalAngles<Scalar> to_clinical(const Eigen::Matrix<Scalar, 2, 1>& q,
                                   const Posture<Scalar>& posture = Posture<Scalar>{}) noexcept {
  return ClinicalAngles<Scalar>{posture.thigh_angle - q(0), q(1) - Scalar(kPi / 2.0)};
}

/// Clinical angles [rad] -> model angles [theta1, theta2] [rad] (inverse of to_clinical).
template <class Scalar>
Eigen::Matrix<Scalar, 2, 1> from_clinical(
    const ClinicalAngles<Scalar>& c, const Posture<Scalar>& posture = Posture<Scalar>{}) noexcept {
  return Eigen::Matrix<Scalar, 2, 1>(posture.thigh_angle - c.knee_flexion,
                                     c.ankle_dorsiflexion + Scalar(kPi / 2.0));
}

/// Model joint velocities -> clinical rates [knee flexion rate, dorsiflexion rate] [rad/s]
/// (the thigh does not move, so only the sign of the knee changes).
template <class Scalar>
Eigen::Matrix<Scalar, 2, 1> to_clinical_rate(const Eigen::Matrix<Scalar, 2, 1>& qd) noexcept {
  return Eigen::Matrix<Scalar, 2, 1>(-qd(0), qd(1));
}

/// A patient's range of motion in clinical terms [rad]. Defaults: AAOS normal adult values.
/// Invariant: knee_flexion_min < knee_flexion_max; -plantarflexion_max < dorsiflexion_max.
template <class Scalar>
struct RangeOfMotion {
  Scalar knee_flexion_min = Scalar(0);                       ///< [rad] (0 deg)
  Scalar knee_flexion_max = deg_to_rad(Scalar(135));         ///< [rad] (135 deg)
  Scalar ankle_dorsiflexion_max = deg_to_rad(Scalar(20));    ///< [rad] (20 deg)
  Scalar ankle_plantarflexion_max = deg_to_rad(Scalar(50));  ///< [rad] (50 deg)

  template <class Other>
  [[nodiscard]] RangeOfMotion<Other> cast() const noexcept {
    return RangeOfMotion<Other>{
        static_cast<Other>(knee_flexion_min), static_cast<Other>(knee_flexion_max),
        static_cast<Other>(ankle_dorsiflexion_max), static_cast<Other>(ankle_plantarflexion_max)};
  }
};

/// Checks a range of motion: finite, within the anatomically possible (knee -30..180 deg,
/// ankle 90 deg either way), and non-empty.
template <class Scalar>
Error validate(const RangeOfMotion<Scalar>& r) noexcept {
  const double d = kPi / 180.0;
  if (Error e =
          detail::check_range("knee_flexion_min", r.knee_flexion_min, -30 * d, 180 * d, "rad"))
    return e;
  if (Error e = detail::check_range("knee_flexion_max", r.knee_flexion_max,
                                    static_cast<double>(r.knee_flexion_min) + d, 180 * d, "rad"))
    return e;
  if (Error e = detail::check_range("ankle_dorsiflexion_max", r.ankle_dorsiflexion_max, -89 * d,
                                    90 * d, "rad"))
    return e;
  return detail::check_range("ankle_plantarflexion_max", r.ankle_plantarflexion_max,
                             -static_cast<double>(r.ankle_dorsiflexion_max) + d, 90 * d, "rad");
}

/// The hip's range of motion in clinical terms [rad], for the 3-link leg. Defaults: AAOS
/// normal adult values (as RangeOfMotion's), 120 degrees of flexion and 30 of extension.
/// Invariant: -extension_max < flexion_max.
template <class Scalar>
struct HipRangeOfMotion {
  Scalar flexion_max = deg_to_rad(Scalar(120));  ///< [rad] (120 deg)
  Scalar extension_max = deg_to_rad(Scalar(30));  ///< [rad] (30 deg)
};

/// Checks a hip range: finite, flexion max in [-89, 180] deg, extension max in
/// (-flexion max, 90] deg.
template <class Scalar>
Error validate(const HipRangeOfMotion<Scalar>& r) noexcept {
  const double d = kPi / 180.0;
  if (Error e = detail::check_range("hip_flexion_max", r.flexion_max, -89 * d, 180 * d, "rad"))
    return e;
  return detail::check_range("hip_extension_max", r.extension_max,
                             -static_cast<double>(r.flexion_max) + d, 90 * d, "rad");
}

/// Box limits on the model's angles [theta1, ..., thetaN] [rad] (N = 2: knee and ankle; 3:
/// hip, knee and ankle).
template <class Scalar, int N = 2>
struct JointLimits {
  Eigen::Matrix<Scalar, N, 1> lower;  ///< [theta1_min, ...] [rad]
  Eigen::Matrix<Scalar, N, 1> upper;  ///< [theta1_max, ...] [rad]

  /// True if q lies inside [lower - margin, upper + margin] (componentwise; false for NaN).
  [[nodiscard]] bool contains(const Eigen::Matrix<Scalar, N, 1>& q,
                              const Scalar& margin = Scalar(0)) const noexcept {
    for (int i = 0; i < N; ++i) {
      if (!(q(i) >= lower(i) - margin && q(i) <= upper(i) + margin)) return false;
    }
    return true;
  }
  /// q clamped into the box.
  [[nodiscard]] Eigen::Matrix<Scalar, N, 1> clamp(
      const Eigen::Matrix<Scalar, N, 1>& q) const noexcept {
    return q.cwiseMax(lower).cwiseMin(upper);
  }
};

/// The model-angle box of a clinical range of motion in a posture (knee flexion max gives the
/// lowest theta1, dorsiflexion max the highest theta2).
template <class Scalar>
JointLimits<Scalar> joint_limits(const RangeOfMotion<Scalar>& r,
                                 const Posture<Scalar>& posture = Posture<Scalar>{}) noexcept {
  const Scalar half_pi = Scalar(kPi / 2.0);
  JointLimits<Scalar> l{};
  l.lower << posture.thigh_angle - r.knee_flexion_max, half_pi - r.ankle_plantarflexion_max;
  l.upper << posture.thigh_angle - r.knee_flexion_min, half_pi + r.ankle_dorsiflexion_max;
  return l;
}

/// The clinical angles of the 3-link leg (hip at the origin, theta1 the thigh's absolute angle,
/// theta2 and theta3 relative; docs/model.md, "Three links") [rad]:
///   hip flexion        = theta1 + pi/2   (0 = thigh hanging, positive = thigh forward)
///   knee flexion       = -theta2         (0 = straight knee; as in the 2-link leg, whose
///                                         thigh_angle - theta1 is the shank's angle behind
///                                         the thigh)
///   ankle dorsiflexion = theta3 - pi/2
template <class Scalar>
struct ClinicalAngles3 {
  Scalar hip_flexion;         ///< [rad], 0 = neutral (standing), positive = flexed
  Scalar knee_flexion;        ///< [rad], 0 = extended, positive = flexed
  Scalar ankle_dorsiflexion;  ///< [rad], 0 = neutral, positive = dorsiflexion
};

/// Model angles [theta1, theta2, theta3] [rad] of the 3-link leg -> clinical angles [rad].
template <class Scalar>
ClinicalAngles3<Scalar> to_clinical(const Eigen::Matrix<Scalar, 3, 1>& q) noexcept {
  const Scalar half_pi = Scalar(kPi / 2.0);
  return ClinicalAngles3<Scalar>{q(0) + half_pi, -q(1), q(2) - half_pi};
}

/// Clinical angles [rad] -> the 3-link leg's model angles [rad] (inverse of to_clinical).
template <class Scalar>
Eigen::Matrix<Scalar, 3, 1> from_clinical(const ClinicalAngles3<Scalar>& c) noexcept {
  const Scalar half_pi = Scalar(kPi / 2.0);
  return Eigen::Matrix<Scalar, 3, 1>(c.hip_flexion - half_pi, -c.knee_flexion,
                                     c.ankle_dorsiflexion + half_pi);
}

/// The 3-link leg's model-angle box of a clinical range of motion: theta1 in
/// [-pi/2 - hip extension max, -pi/2 + hip flexion max], theta2 in [-knee flexion max,
/// -knee flexion min], theta3 as the 2-link leg's theta2. Defaults (AAOS): theta1 in
/// [-120, 30] deg, theta2 in [-135, 0] deg, theta3 in [40, 110] deg.
template <class Scalar>
JointLimits<Scalar, 3> joint_limits(const HipRangeOfMotion<Scalar>& hip,
                                    const RangeOfMotion<Scalar>& r) noexcept {
  const Scalar half_pi = Scalar(kPi / 2.0);
  JointLimits<Scalar, 3> l{};
  l.lower << -half_pi - hip.extension_max, -r.knee_flexion_max,
      half_pi - r.ankle_plantarflexion_max;
  l.upper << -half_pi + hip.flexion_max, -r.knee_flexion_min, half_pi + r.ankle_dorsiflexion_max;
  return l;
}

/// The default range of motion of a leg of N joints as model angles [rad]: AAOS normal adult
/// values, in the seated posture for the 2-link leg (joint_limits(RangeOfMotion)), with the
/// hip's (joint_limits(HipRangeOfMotion, RangeOfMotion)) for the 3-link leg.
template <class Scalar, int N>
JointLimits<Scalar, N> default_joint_limits() noexcept {
  if constexpr (N == 2) {
    return joint_limits(RangeOfMotion<Scalar>{});
  } else {
    return joint_limits(HipRangeOfMotion<Scalar>{}, RangeOfMotion<Scalar>{});
  }
}

}  // namespace exoleg
