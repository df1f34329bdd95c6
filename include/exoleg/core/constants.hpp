// exoleg: the mathematical constants, in one place (manif's `Constants<Scalar>` pattern).
//
// Typed as double and converted at the point of use (`Scalar(kPi / 2)`), so float code never
// promotes to double: the conversion of a constant expression is folded at compile time.
#pragma once

namespace exoleg {

inline constexpr double kPi = 3.14159265358979323846;      ///< pi
inline constexpr double kHalfPi = kPi / 2.0;               ///< pi / 2 [rad] (90 deg)
inline constexpr double kTwoPi = 2.0 * kPi;                ///< 2 pi [rad] (one turn)
inline constexpr double kRadPerDeg = kPi / 180.0;          ///< [rad/deg]
inline constexpr double kDegPerRad = 180.0 / kPi;          ///< [deg/rad]

}  // namespace exoleg
