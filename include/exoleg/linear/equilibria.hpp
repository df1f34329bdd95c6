// exoleg: static equilibria of the leg under constant joint torques, and their stability.
//
// At rest (qd = qdd = 0) the equations of motion reduce to G(q) = tau (paper eq. 18-20), i.e.
//   g2 cos(t1 + t2) = tau2,     g1 cos t1 + g2 cos(t1 + t2) = tau1,
// with g1 = (m1 lc1 + m2 L1) g and g2 = m2 lc2 g (dynamics.hpp). So cos(t1 + t2) = tau2 / g2 and
// cos t1 = (tau1 - tau2) / g1: two branches for the foot's absolute angle and two for the
// shank, at most four equilibria in one turn of each joint. None exists when |tau2| > g2 (the
// foot turns over: the paper's "unstable after 1.2 N m" is, with the correct model, m2 lc2 g =
// 2.84 N m for test 1, docs/model.md, erratum 7) or |tau1 - tau2| > g1.
//
// Stability from the eigenvalues of the exact linearization A at (q, 0, tau); with positive
// friction it agrees with the gravity stiffness dG/dq being positive definite, which holds only
// on the branch with both links below their joints (sin t1 < 0, sin(t1 + t2) < 0).
#pragma once

#include <array>

#include "exoleg/linear/analysis.hpp"
#include "exoleg/linear/chain_jacobians.hpp"
#include "exoleg/linear/linearize.hpp"

namespace exoleg {

/// One static equilibrium q* with G(q*) = tau, and the modes of the linearization there (N
/// joints: 2, or 3 for the hip-knee-ankle leg).
template <class Scalar, int N = 2>
struct Equilibrium {
  JointVector<Scalar, N> angles;              ///< [theta1, theta2, ...] in (-pi, pi] [rad]
  ComplexVector<Scalar, 2 * N> eigenvalues;  ///< of A at (q*, 0, tau), as modes() sorts [1/s]
  bool stable;                                ///< asymptotically stable (is_stable)
};

/// All equilibria for one torque (at most 2^N; `count` of them are valid).
template <class Scalar, int N = 2>
struct Equilibria {
  JointVector<Scalar, N> torque;  ///< [tau1, tau2, ...] [N m]
  std::array<Equilibrium<Scalar, N>, (1U << static_cast<unsigned>(N))> branch{};  ///< [0, count)
  int count = 0;
};

/// The interval of ankle torques [N m] for which a static equilibrium exists at a given knee
/// torque: tau2 in [max(-g2, tau1 - g1), min(g2, tau1 + g1)]; empty (`exists` false) when
/// |tau1| > g1 + g2.
template <class Scalar>
struct AnkleTorqueRange {
  Scalar min;
  Scalar max;  ///< the ankle torque beyond which no static equilibrium exists
  bool exists;
};

/// The ankle torques that admit a static equilibrium for knee torque tau1 [N m].
template <class Scalar>
AnkleTorqueRange<Scalar> ankle_torque_range(const LegModel<Scalar>& m,
                                            const Scalar& knee_torque) noexcept {
  using std::max;
  using std::min;
  const DynamicsCoefficients<Scalar> k = coefficients(m);
  AnkleTorqueRange<Scalar> r;
  r.min = max(-k.g2, knee_torque - k.g1);
  r.max = min(k.g2, knee_torque + k.g1);
  r.exists = r.min <= r.max;
  return r;
}

/// The largest ankle torque [N m] with a static equilibrium at knee torque tau1: m2 lc2 g
/// whenever |tau1| <= g1 - g2 (2.84 N m for test 1 at tau1 = 0, docs/model.md, erratum 7).
template <class Scalar>
Scalar max_ankle_torque(const LegModel<Scalar>& m, const Scalar& knee_torque) noexcept {
  return ankle_torque_range(m, knee_torque).max;
}

namespace detail {

/// Wraps an angle into (-pi, pi] [rad].
template <class Scalar>
Scalar wrap_angle(Scalar a) noexcept {
  using std::atan2;
  using std::cos;
  using std::sin;
  const Scalar pi = Scalar(kPi);
  if (a > -pi && a <= pi) return a;
  a = atan2(sin(a), cos(a));
  return a == -pi ? pi : a;
}

/// Rejects torques for which G(q) = tau has no solution.
template <class Scalar>
Error check_equilibrium_torque(const LegModel<Scalar>& m, const Vector2<Scalar>& tau) noexcept {
  if (Error e = detail::check_range("knee_torque", tau(0), -1e300, 1e300, "N m")) return e;
  if (Error e = detail::check_range("ankle_torque", tau(1), -1e300, 1e300, "N m")) return e;
  const DynamicsCoefficients<Scalar> k = coefficients(m);
  const double g1 = static_cast<double>(k.g1);
  const double g2 = static_cast<double>(k.g2);
  if (Error e = detail::check_range("ankle_torque", tau(1), -g2, g2, "N m")) return e;
  const double t2 = static_cast<double>(tau(1));
  return detail::check_range("knee_torque", tau(0), t2 - g1, t2 + g1, "N m");
}

/// The equilibrium of one branch: shank_abs = acos((tau1 - tau2)/g1) and foot_abs =
/// acos(tau2/g2) [rad], the cosines clamped against rounding at the limits (|tau2| = g2
/// exactly, say), with the signs of theta1 (s1) and of theta1 + theta2 (sf), +-1.
template <class Scalar>
Vector2<Scalar> equilibrium_branch(const LegModel<Scalar>& m, const Vector2<Scalar>& tau,
                                   const Scalar& s1, const Scalar& sf) noexcept {
  using std::acos;
  using std::max;
  using std::min;
  const DynamicsCoefficients<Scalar> k = coefficients(m);
  const Scalar c_foot = max(Scalar(-1), min(Scalar(1), tau(1) / k.g2));
  const Scalar c_shank = max(Scalar(-1), min(Scalar(1), (tau(0) - tau(1)) / k.g1));
  const Scalar t1 = wrap_angle(s1 * acos(c_shank));
  return Vector2<Scalar>(t1, wrap_angle(sf * acos(c_foot) - t1));
}

}  // namespace detail

/// Every static equilibrium G(q) = tau with both angles in (-pi, pi], with its stability.
/// \param[in] tau constant torques [knee, ankle] [N m]
/// \return the equilibria, or an error naming the torque that admits none and its allowed
///         interval ("ankle_torque" in [-g2, g2], then "knee_torque" in [tau2 - g1, tau2 + g1])
template <class Scalar>
Result<Equilibria<Scalar>> try_equilibria(const LegModel<Scalar>& m,
                                          const Vector2<Scalar>& tau) noexcept {
  if (Error e = detail::check_equilibrium_torque(m, tau)) return e;
  Equilibria<Scalar> out;
  out.torque = tau;
  // Order: the stable branch (both below, negative signs) first.
  const Scalar signs[2] = {Scalar(-1), Scalar(1)};
  for (const Scalar s1 : signs) {
    for (const Scalar sf : signs) {
      const Vector2<Scalar> q = detail::equilibrium_branch(m, tau, s1, sf);
      const Scalar t1 = q(0);
      const Scalar t2 = q(1);
      bool duplicate = false;
      for (int i = 0; i < out.count; ++i) {
        const Vector2<Scalar>& a = out.branch[static_cast<std::size_t>(i)].angles;
        duplicate = duplicate || (a(0) == t1 && a(1) == t2);
      }
      if (duplicate) continue;
      Equilibrium<Scalar>& e = out.branch[static_cast<std::size_t>(out.count++)];
      e.angles = Vector2<Scalar>(t1, t2);
      const State<Scalar> x = make_state(e.angles, Vector2<Scalar>::Zero().eval());
      const Modes<Scalar> md = modes(state_jacobians(m, x, tau).A);
      e.eigenvalues = md.eigenvalues;
      e.stable = is_stable(md);
    }
  }
  return out;
}

/// The equilibrium that continues the hanging rest (both links below their joints:
/// theta1 = -acos((tau1 - tau2)/g1), theta1 + theta2 = -acos(tau2/g2)); asymptotically stable
/// whenever friction is positive and the torque is strictly inside the limits.
template <class Scalar>
Result<Vector2<Scalar>> try_stable_equilibrium(const LegModel<Scalar>& m,
                                               const Vector2<Scalar>& tau) noexcept {
  if (Error e = detail::check_equilibrium_torque(m, tau)) return e;
  return detail::equilibrium_branch(m, tau, Scalar(-1), Scalar(-1));
}

// ---- The 3-link leg (hip, knee, ankle; model/chain.hpp) ----
//
// At rest G(q) = tau reads, with the closed form's G (dynamics/chain.hpp, ThreeLinkCoefficients)
// and the absolute angles phi1 = t1, phi2 = t1 + t2, phi3 = t1 + t2 + t3:
//   g3 cos phi3 = tau3,   g2 cos phi2 = tau2 - tau3,   g1 cos phi1 = tau1 - tau2,
// two branches per link, at most eight equilibria; none when |tau3| > g3 (the foot turns over),
// |tau2 - tau3| > g2 (the shank) or |tau1 - tau2| > g1 (the thigh).

namespace detail {
/// Rejects torques of the 3-link leg for which G(q) = tau has no solution: fields
/// "ankle_torque" (tau3 in [-g3, g3]), "knee_torque" (tau2 in tau3 + [-g2, g2]), "hip_torque"
/// (tau1 in tau2 + [-g1, g1]).
template <class Scalar>
Error check_equilibrium_torque(const LegChain<Scalar, 3>& c,
                               const JointVector<Scalar, 3>& tau) noexcept {
  const char* const names[3] = {"hip_torque", "knee_torque", "ankle_torque"};
  for (int i = 0; i < 3; ++i) {
    if (Error e = detail::check_range(names[i], tau(i), -1e300, 1e300, "N m")) return e;
  }
  const ThreeLinkCoefficients<Scalar> k = coefficients(c);
  const double g[3] = {static_cast<double>(k.g1), static_cast<double>(k.g2),
                       static_cast<double>(k.g3)};
  const double t2 = static_cast<double>(tau(1));
  const double t3 = static_cast<double>(tau(2));
  if (Error e = detail::check_range("ankle_torque", tau(2), -g[2], g[2], "N m")) return e;
  if (Error e = detail::check_range("knee_torque", tau(1), t3 - g[1], t3 + g[1], "N m")) return e;
  return detail::check_range("hip_torque", tau(0), t2 - g[0], t2 + g[0], "N m");
}

/// Branch b of G(q) = tau for the 3-link leg, angles in (-pi, pi]: bit i of b set puts link i
/// above its joint (the + branch of its acos), b = 0 every link below (the hanging rest's
/// continuation). Precondition: check_equilibrium_torque passed.
template <class Scalar>
JointVector<Scalar, 3> three_link_branch(const ThreeLinkCoefficients<Scalar>& k,
                                         const JointVector<Scalar, 3>& tau, unsigned b) noexcept {
  using std::acos;
  using std::max;
  using std::min;
  auto clamped = [](const Scalar& v) { return max(Scalar(-1), min(Scalar(1), v)); };
  const Scalar a1 = acos(clamped((tau(0) - tau(1)) / k.g1));
  const Scalar a2 = acos(clamped((tau(1) - tau(2)) / k.g2));
  const Scalar a3 = acos(clamped(tau(2) / k.g3));
  const Scalar p1 = (b & 1U) != 0 ? a1 : -a1;
  const Scalar p2 = (b & 2U) != 0 ? a2 : -a2;
  const Scalar p3 = (b & 4U) != 0 ? a3 : -a3;
  return JointVector<Scalar, 3>(wrap_angle(p1), wrap_angle(p2 - p1), wrap_angle(p3 - p2));
}
}  // namespace detail

/// The equilibrium of the 3-link leg that continues the hanging rest (every link below its
/// joint: branch 0 of try_equilibria, without its modes); stable whenever friction is
/// positive and the torque strictly inside the limits. Errors: check_equilibrium_torque's.
template <class Scalar>
Result<JointVector<Scalar, 3>> try_stable_equilibrium(const LegChain<Scalar, 3>& c,
                                                      const JointVector<Scalar, 3>& tau) noexcept {
  if (Error e = detail::check_equilibrium_torque(c, tau)) return e;
  return detail::three_link_branch(coefficients(c), tau, 0U);
}

/// Every static equilibrium G(q) = tau of the 3-link leg with its angles in (-pi, pi], with its
/// stability (the modes of the AutoDiff linearization, linear/chain_jacobians.hpp). The first
/// is the stable branch (every link below its joint).
/// \param[in] tau constant torques [hip, knee, ankle] [N m]
/// \return the equilibria, or the error naming the torque that admits none
///         (detail::check_equilibrium_torque)
template <class Scalar>
Result<Equilibria<Scalar, 3>> try_equilibria(const LegChain<Scalar, 3>& c,
                                             const JointVector<Scalar, 3>& tau) noexcept {
  if (Error e = detail::check_equilibrium_torque(c, tau)) return e;
  const ThreeLinkCoefficients<Scalar> k = coefficients(c);
  Equilibria<Scalar, 3> out;
  out.torque = tau;
  for (unsigned b = 0; b < 8; ++b) {
    const JointVector<Scalar, 3> q = detail::three_link_branch(k, tau, b);
    bool duplicate = false;
    for (int i = 0; i < out.count; ++i) {
      duplicate = duplicate || out.branch[static_cast<std::size_t>(i)].angles == q;
    }
    if (duplicate) continue;
    Equilibrium<Scalar, 3>& e = out.branch[static_cast<std::size_t>(out.count++)];
    e.angles = q;
    const Modes<Scalar, 6> md =
        modes(chain_state_jacobians(c, make_state(q, JointVector<Scalar, 3>::Zero().eval()), tau).A);
    e.eigenvalues = md.eigenvalues;
    e.stable = is_stable(md);
  }
  return out;
}

#if EXOLEG_HAS_EXCEPTIONS
/// All equilibria for tau; throws InvalidInput when none exists.
template <class Scalar>
Equilibria<Scalar> equilibria(const LegModel<Scalar>& m, const Vector2<Scalar>& tau) {
  return value_or_throw(try_equilibria(m, tau));
}
#endif

}  // namespace exoleg
