// exoleg: a physical leg (LegModel) whose coefficients are given base parameters.
//
// The simulation, linearization, control and export paths take a LegModel; an identification
// gives only theta = (k1, k4, k5, g1, g2, b1, b2) (ident/, docs/identification.md). Inverting
// coefficients() (coefficients.hpp; paper eq. 18-20, 25 with docs/model.md errata 1-3):
//   k4 = m2 L1 lc2,  g2 = m2 lc2 g            =>  L1 = g k4 / g2,  lc2 = g2 / (m2 g),
//   k5 = I2 + m2 lc2^2                         =>  I2 = k5 - m2 lc2^2,
//   g1 = (m1 lc1 + m2 L1) g                    =>  lc1 = (g1 / g - m2 L1) / m1,
//   k1 = I1 + I2 + m1 lc1^2 + m2 (L1^2 + lc2^2) => I1 = k1 - k5 - m1 lc1^2 - m2 L1^2.
// The shank length L1 is thus determined by the data (when g2 > 0); the masses m1, m2 and the
// foot length L2 are not (theta is invariant under other combinations of them), so they, g and
// the torque limits come from a prior model (e.g. the anthropometric one of the subject).
//
// Not every theta has a leg on the prior's masses (a leg heavier than the prior's subject has a
// k1 that the prior's masses make I1 < 0). With L1, L2 and g fixed, the masses for which every
// solved quantity is physical form an interval in m2 and a half-line in m1 (a = g2 / g):
//   lc2 <= L2 and I2 >= 0              <=>  m2 >= max(a / L2, a^2 / k5),
//   lc1 >= 0 and k1 - k5 - m2 L1^2 >= 0 <=>  m2 <= min(g1 / (g L1), (k1 - k5) / L1^2),
//   lc1 <= L1 and I1 >= 0              <=>  m1 >= max(s1 / L1, s1^2 / (k1 - k5 - m2 L1^2)),
// with s1 = m1 lc1 = g1 / g - m2 L1. try_realize keeps the prior's masses where they serve and
// otherwise takes the nearest ones a tenth of the way inside these bounds (so that no inertia
// or centre of mass sits exactly on its limit); try_realize_on_masses keeps them or fails.
#pragma once

#include <algorithm>
#include <string_view>

#include "exoleg/core/config.hpp"
#include "exoleg/core/error.hpp"
#include "exoleg/dynamics/coefficients.hpp"
#include "exoleg/model/leg_model.hpp"

namespace exoleg {

/// The formula and the reason behind an Error of try_realize_on_masses or try_realize whose
/// theta and prior are valid (validate() passes: then the Error's field names g, g2 or a
/// quantity solved for the realized leg), e.g. for "foot.com": "foot.com lc2 = g2 / (m2 g)
/// (beyond the prior's foot length L2 with its foot mass m2)"; nullptr for any other field.
/// For a face's message: the Error keeps only the quantity's name (its LegModel member).
constexpr const char* realization_formula(std::string_view field) noexcept {
  if (field == "gravity") return "gravity (the prior's g; L1 = g k4 / g2 needs g > 0)";
  if (field == "g2") {
    return "g2 (m2 lc2 g; at g2 = 0 the shank length L1 = g k4 / g2 is undetermined)";
  }
  if (field == "foot.com") {
    return "foot.com lc2 = g2 / (m2 g) (beyond the prior's foot length L2 with its foot mass m2)";
  }
  if (field == "shank.length") return "shank.length L1 = g k4 / g2";
  if (field == "foot.inertia") {
    return "foot.inertia I2 = k5 - m2 lc2^2 (k5 below m2 lc2^2 with the prior's foot mass m2)";
  }
  if (field == "shank.com") {
    return "shank.com lc1 = (g1 / g - m2 L1) / m1 (outside the shank [0, L1] with the prior's "
           "masses m1, m2)";
  }
  if (field == "shank.inertia") {
    return "shank.inertia I1 = k1 - k5 - m1 lc1^2 - m2 L1^2 (k1 too small for the prior's masses)";
  }
  if (field == "foot.mass") {
    return "foot.mass m2 (its lower bound max(g2 / (g L2), (g2 / g)^2 / k5), from lc2 <= L2 and "
           "I2 >= 0 with the prior's foot length L2, is above its upper bound min(g1 / (g L1), "
           "(k1 - k5) / L1^2), from lc1 >= 0 and I1 >= 0)";
  }
  return nullptr;
}

/// The LegModel with exactly the masses m1, m2 [kg], the foot length L2 [m], the gravity g
/// [m/s^2] and the torque limits [N m] of `prior`, the friction (b1, b2) [N m s/rad] of
/// `theta`, and the shank length L1 [m], centres of mass lc1, lc2 [m] and inertias I1, I2
/// [kg m^2] solved from theta (the file comment's equations), so that coefficients(result)
/// equals theta to rounding. The first failure is an Error: theta not physical
/// (validate(theta)), the prior invalid (validate(prior)) or with g = 0, g2 = 0 (L1
/// undetermined: fields "gravity", "g2"), or a solved quantity outside the LegModel invariant,
/// its field naming the quantity ("foot.com", "shank.length", "foot.inertia", "shank.com",
/// "shank.inertia"; realization_formula() gives the formula that solved it).
template <class Scalar>
Result<LegModel<Scalar>> try_realize_on_masses(const BaseParameters<Scalar>& theta,
                                               const LegModel<Scalar>& prior) noexcept {
  if (Error e = validate(theta)) return e;
  if (Error e = validate(prior)) return e;
  const Scalar g = prior.gravity;
  if (!(g > Scalar(0))) {
    return Error{Errc::out_of_range, "gravity", static_cast<double>(g), 1e-9, kMaxGravity,
                 "m/s^2"};
  }
  if (!(theta.g2 > Scalar(0))) {
    return Error{Errc::out_of_range, "g2",           static_cast<double>(theta.g2),
                 1e-12,              kMaxGravityCoefficient, "N m"};
  }
  const Scalar m1 = prior.shank.mass;
  const Scalar m2 = prior.foot.mass;
  const Scalar lc2 = theta.g2 / (m2 * g);
  const Scalar L1 = g * theta.k4 / theta.g2;
  const Scalar I2 = theta.k5 - m2 * lc2 * lc2;
  const Scalar lc1 = (theta.g1 / g - m2 * L1) / m1;
  const Scalar I1 = theta.k1 - theta.k5 - m1 * lc1 * lc1 - m2 * L1 * L1;
  // The ranges of validate(LegModel), each with the formula that gave the value.
  if (Error e = detail::check_range("foot.com", lc2, 0.0, static_cast<double>(prior.foot.length),
                                    "m"))
    return e;
  if (Error e = detail::check_range("shank.length", L1, 1e-6, 10.0, "m")) return e;
  if (Error e = detail::check_range("foot.inertia", I2, 0.0, 1000.0, "kg m^2")) return e;
  if (Error e = detail::check_range("shank.com", lc1, 0.0, static_cast<double>(L1), "m")) return e;
  if (Error e = detail::check_range("shank.inertia", I1, 0.0, 1000.0, "kg m^2")) return e;
  LegModel<Scalar> m = prior;
  m.shank = Link<Scalar>{L1, m1, lc1, I1};
  m.foot = Link<Scalar>{prior.foot.length, m2, lc2, I2};
  m.friction << theta.b1, theta.b2;
  if (Error e = validate(m)) return e;
  return m;
}

/// The LegModel whose coefficients are theta, on the prior's foot length L2 [m], gravity g
/// [m/s^2] and torque limits [N m], and on the prior's masses m1, m2 [kg] when they have such a
/// leg (then it is try_realize_on_masses(theta, prior)); otherwise on the masses nearest to the
/// prior's that do (the file comment's bounds: m2 clamped into its interval, m1 raised to its
/// bound, each a tenth of the interval's width, or of the bound, inside it). The dynamics
/// (M, c, G, B) are theta's whichever masses are chosen; only geometry (export, animate, params)
/// depends on them. Errors: those of try_realize_on_masses before any mass matters (theta,
/// prior, g, g2, L1), and "foot.mass" (value: its lower bound, max: its upper bound [kg]) when
/// the interval is empty (no foot mass gives both a foot and a shank with the prior's foot
/// length L2).
template <class Scalar>
Result<LegModel<Scalar>> try_realize(const BaseParameters<Scalar>& theta,
                                     const LegModel<Scalar>& prior) noexcept {
  const Result<LegModel<Scalar>> kept = try_realize_on_masses(theta, prior);
  if (kept.ok()) return kept;
  const char* field = kept.error().field;
  const std::string_view f = field == nullptr ? std::string_view() : std::string_view(field);
  if (f != "shank.com" && f != "shank.inertia" && f != "foot.com" && f != "foot.inertia") {
    return kept;  // not a matter of the masses
  }
  const Scalar g = prior.gravity;
  const Scalar a = theta.g2 / g;                // m2 lc2 [kg m]
  const Scalar L1 = g * theta.k4 / theta.g2;    // [m]
  const Scalar L2 = prior.foot.length;          // [m]
  const Scalar room = theta.k1 - theta.k5;      // I1 + m1 lc1^2 + m2 L1^2 [kg m^2]
  using std::max;
  using std::min;
  const Scalar lo2 = max(a / L2, a * a / theta.k5);
  const Scalar hi2 = min(theta.g1 / (g * L1), room / (L1 * L1));
  if (!(lo2 < hi2)) {
    return Error{Errc::out_of_range, "foot.mass", static_cast<double>(lo2), 0.0,
                 static_cast<double>(max(hi2, Scalar(0))), "kg"};
  }
  const Scalar inset = (hi2 - lo2) / Scalar(10);
  const Scalar m2 = min(max(prior.foot.mass, lo2 + inset), hi2 - inset);
  const Scalar s1 = theta.g1 / g - m2 * L1;  // m1 lc1 [kg m]
  const Scalar lo1 = max(s1 / L1, s1 * s1 / (room - m2 * L1 * L1));
  const Scalar m1 = max(prior.shank.mass, lo1 * Scalar(1.1));
  LegModel<Scalar> on = prior;
  on.shank.mass = m1;
  on.foot.mass = m2;
  return try_realize_on_masses(theta, on);
}

#if EXOLEG_HAS_EXCEPTIONS
/// The same; throws InvalidInput with the Error of try_realize.
template <class Scalar>
LegModel<Scalar> realize(const BaseParameters<Scalar>& theta, const LegModel<Scalar>& prior) {
  return value_or_throw(try_realize(theta, prior));
}
#endif

}  // namespace exoleg
