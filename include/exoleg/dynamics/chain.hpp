// exoleg: rigid-body dynamics of the N-link sagittal-plane leg (model/chain.hpp), for any
// number of links: the 3-link hip-knee-ankle leg, and the 2-link leg as a second derivation
// beside the closed form of dynamics.hpp (equal to it at rounding, tests/dynamics).
//
//   M(q) qdd + c(q, qd) + G(q) + B qd = tau
//
// Written from the centre-of-mass positions of the planar chain, link i's absolute angle
// phi_i = theta_1 + ... + theta_i, its proximal joint o_i (o_1 = 0, o_{i+1} = o_i + L_i u_i)
// and its centre of mass p_i = o_i + d_i u_i, u_i = (cos phi_i, sin phi_i):
//   - M(q) = sum_i m_i Jv_i' Jv_i + I_i Jw_i' Jw_i (Spong, Hutchinson, Vidyasagar, "Robot
//     Modeling and Control", 2nd ed., eq. 6.52), with column k of Jv_i = z x (p_i - o_k) for
//     k <= i (a revolute joint about z moves the distal points about o_k), Jw_i = [1 .. 1 0 ..];
//     hence M_kl = sum_{i >= max(k, l)} I_i + m_i (p_i - o_k) . (p_i - o_l), plus the joint's
//     armature Ja_k on the diagonal (the rotor inertia through the gear, docs/model.md).
//   - G(q) = dV/dq, V = g sum_i m_i y(p_i): G_k = g sum_{i >= k} m_i x(p_i - o_k).
//   - the inverse dynamics by the recursive Newton-Euler algorithm in the plane (Featherstone,
//     "Rigid Body Dynamics Algorithms", 2008, sec. 5.3; Craig, "Introduction to Robotics",
//     3rd ed., sec. 6.5): link accelerations outwards with gravity as an upward acceleration of
//     the base, forces and moments inwards; c(q, qd) is its velocity part.
//   - C(q, qd) from the Christoffel symbols of M (Spong et al. eq. 6.62), so that c = C qd and
//     Mdot - 2C is skew-symmetric, with dM/dq_m from d(p_i - o_k)/dq_m = z x (p_i - o_max(k,m))
//     for m <= i (0 for m > i).
//   - the forward dynamics solve M qdd = tau - c - G - B qd by Cholesky (Golub and Van Loan,
//     "Matrix Computations", 4th ed., alg. 4.2.1): M is symmetric positive definite.
//
// Fixed size, allocation-free and noexcept, templated on the scalar (float, double, Eigen's
// AutoDiffScalar); O(N^3) for M, O(N) for the Newton-Euler passes, for the N <= 3 of a leg.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstddef>

#include "exoleg/core/types.hpp"
#include "exoleg/dynamics/dynamics.hpp"
#include "exoleg/model/chain.hpp"

namespace exoleg {

/// The planar kinematics of a chain at joint angles q: per link its absolute angle's cosine and
/// sine [1], its proximal joint o_i [m] and its centre of mass p_i [m] in the device frame (x
/// forward, y up, the fixed joint at the origin); `tip` is the distal end of link N [m].
template <class Scalar, int N>
struct ChainKinematics {
  JointArray<Scalar, N> cos_phi;
  JointArray<Scalar, N> sin_phi;
  JointArray<Vector2<Scalar>, N> joint;
  JointArray<Vector2<Scalar>, N> com;
  Vector2<Scalar> tip;
};

/// The kinematics of joint angles q [rad] (one sincos per absolute angle, core/sincos.hpp for
/// float and double, std::sin/std::cos for generic scalars).
template <class Scalar, int N>
ChainKinematics<Scalar, N> chain_kinematics(const LegChain<Scalar, N>& c,
                                            const JointVector<Scalar, N>& q) noexcept {
  ChainKinematics<Scalar, N> k{};
  Scalar phi = Scalar(0);
  Vector2<Scalar> o = Vector2<Scalar>::Zero();
  for (std::size_t i = 0; i < static_cast<std::size_t>(N); ++i) {
    phi += q(static_cast<Eigen::Index>(i));
    k.cos_phi[i] = detail::cos_of(phi);
    k.sin_phi[i] = detail::sin_of(phi);
    const Vector2<Scalar> u(k.cos_phi[i], k.sin_phi[i]);
    k.joint[i] = o;
    k.com[i] = o + c.links[i].com * u;
    o += c.links[i].length * u;
  }
  k.tip = o;
  return k;
}

namespace detail {
/// z x v for a planar vector v: (-v_y, v_x).
template <class Scalar>
Vector2<Scalar> perp(const Vector2<Scalar>& v) noexcept {
  return Vector2<Scalar>(-v(1), v(0));
}
/// The z component of a x b for planar vectors [same units as a_x b_y].
template <class Scalar>
Scalar cross(const Vector2<Scalar>& a, const Vector2<Scalar>& b) noexcept {
  return a(0) * b(1) - a(1) * b(0);
}

/// The recursive Newton-Euler algorithm in the plane (header comment): the joint torques
/// [N m] that give accelerations qdd [rad/s^2] at velocities qd [rad/s], with the gravity g
/// [m/s^2] given (0: none), without friction; with each joint's armature Ja_i qdd_i.
template <class Scalar, int N>
JointVector<Scalar, N> newton_euler(const LegChain<Scalar, N>& c,
                                    const ChainKinematics<Scalar, N>& k,
                                    const JointVector<Scalar, N>& qd,
                                    const JointVector<Scalar, N>& qdd, const Scalar& g) noexcept {
  constexpr auto n = static_cast<std::size_t>(N);
  JointArray<Vector2<Scalar>, N> a_com{};  // centre-of-mass accelerations [m/s^2]
  JointArray<Scalar, N> alpha{};           // absolute angular accelerations [rad/s^2]
  Vector2<Scalar> a_joint(Scalar(0), g);   // gravity as the base accelerating upwards
  Scalar omega = Scalar(0);
  Scalar acc = Scalar(0);
  for (std::size_t i = 0; i < n; ++i) {
    omega += qd(static_cast<Eigen::Index>(i));
    acc += qdd(static_cast<Eigen::Index>(i));
    alpha[i] = acc;
    const Vector2<Scalar> u(k.cos_phi[i], k.sin_phi[i]);
    // a(o + r) = a(o) + alpha z x r - omega^2 r for a point r from o on the link.
    const Vector2<Scalar> rc = c.links[i].com * u;
    const Vector2<Scalar> rl = c.links[i].length * u;
    a_com[i] = a_joint + acc * perp(rc) - omega * omega * rc;
    a_joint = a_joint + acc * perp(rl) - omega * omega * rl;
  }
  JointVector<Scalar, N> tau;
  Vector2<Scalar> f = Vector2<Scalar>::Zero();  // force of link i on link i+1 [N]
  Scalar n_moment = Scalar(0);                  // moment at joint i+1 on link i+1 [N m]
  for (std::size_t j = n; j-- > 0;) {
    const Link<Scalar>& l = c.links[j];
    const Vector2<Scalar> u(k.cos_phi[j], k.sin_phi[j]);
    const Vector2<Scalar> fi = l.mass * a_com[j];  // m a of link j
    // Moments about o_j: the link's own I alpha + r_c x m a, and what link j+1 takes from it.
    n_moment = l.inertia * alpha[j] + cross(Vector2<Scalar>(l.com * u), fi) +
               cross(Vector2<Scalar>(l.length * u), f) + n_moment;
    f = fi + f;
    tau(static_cast<Eigen::Index>(j)) = n_moment;
  }
  // The rotor spins with its joint's relative rate through the gear: J_rotor ratio^2 qdd_i at
  // joint i only (MuJoCo's armature; its gyroscopic coupling neglected, docs/model.md).
  return JointVector<Scalar, N>(tau + c.armature.cwiseProduct(qdd));
}

/// Solves M a = r for a symmetric positive definite M by Cholesky (Golub and Van Loan alg.
/// 4.2.1) in fixed size: M = L L', then two triangular solves.
template <class Scalar, int N>
JointVector<Scalar, N> solve_spd(const JointMatrix<Scalar, N>& M,
                                 const JointVector<Scalar, N>& r) noexcept {
  using std::sqrt;
  JointMatrix<Scalar, N> L = JointMatrix<Scalar, N>::Zero();
  for (int j = 0; j < N; ++j) {
    Scalar d = M(j, j);
    for (int p = 0; p < j; ++p) d -= L(j, p) * L(j, p);
    L(j, j) = sqrt(d);
    const Scalar inv = Scalar(1) / L(j, j);
    for (int i = j + 1; i < N; ++i) {
      Scalar s = M(i, j);
      for (int p = 0; p < j; ++p) s -= L(i, p) * L(j, p);
      L(i, j) = s * inv;
    }
  }
  JointVector<Scalar, N> y;
  for (int i = 0; i < N; ++i) {
    Scalar s = r(i);
    for (int p = 0; p < i; ++p) s -= L(i, p) * y(p);
    y(i) = s / L(i, i);
  }
  JointVector<Scalar, N> x;
  for (int i = N; i-- > 0;) {
    Scalar s = y(i);
    for (int p = i + 1; p < N; ++p) s -= L(p, i) * x(p);
    x(i) = s / L(i, i);
  }
  return x;
}
}  // namespace detail

namespace detail {
/// The kinematics a function of the chain works from: given (a caller that has it already, as
/// forward_dynamics), or of joint angles q [rad].
template <class Scalar, int N>
const ChainKinematics<Scalar, N>& kinematics(const LegChain<Scalar, N>& /*c*/,
                                             const ChainKinematics<Scalar, N>& k) noexcept {
  return k;
}
template <class Scalar, int N>
ChainKinematics<Scalar, N> kinematics(const LegChain<Scalar, N>& c,
                                      const identity_t<JointVector<Scalar, N>>& q) noexcept {
  return chain_kinematics(c, q);
}
}  // namespace detail

/// Joint-space inertia matrix M(q) [kg m^2] of a chain (header comment), at joint angles q
/// [rad] or at their kinematics (chain_kinematics).
template <class Scalar, int N, class At>
JointMatrix<Scalar, N> mass_matrix(const LegChain<Scalar, N>& c, const At& at) noexcept {
  const auto& k = detail::kinematics(c, at);
  JointMatrix<Scalar, N> M = JointMatrix<Scalar, N>::Zero();
  for (int i = 0; i < N; ++i) {
    const Link<Scalar>& l = c.links[static_cast<std::size_t>(i)];
    const Vector2<Scalar>& p = k.com[static_cast<std::size_t>(i)];
    for (int a = 0; a <= i; ++a) {
      const Vector2<Scalar> ra = p - k.joint[static_cast<std::size_t>(a)];
      for (int b = 0; b <= a; ++b) {
        const Vector2<Scalar> rb = p - k.joint[static_cast<std::size_t>(b)];
        M(a, b) += l.inertia + l.mass * ra.dot(rb);
      }
    }
  }
  for (int a = 0; a < N; ++a) {
    for (int b = a + 1; b < N; ++b) M(a, b) = M(b, a);
    M(a, a) += c.armature(a);
  }
  return M;
}

/// Gravity torque G(q) = dV/dq [N m] (header comment), at joint angles q [rad] or at their
/// kinematics.
template <class Scalar, int N, class At>
JointVector<Scalar, N> gravity(const LegChain<Scalar, N>& c, const At& at) noexcept {
  const auto& k = detail::kinematics(c, at);
  JointVector<Scalar, N> G = JointVector<Scalar, N>::Zero();
  for (std::size_t i = 0; i < static_cast<std::size_t>(N); ++i) {
    const Scalar mg = c.links[i].mass * c.gravity;
    for (std::size_t a = 0; a <= i; ++a) {
      G(static_cast<Eigen::Index>(a)) += mg * (k.com[i](0) - k.joint[a](0));
    }
  }
  return G;
}

/// Viscous friction torque B qd [N m]; qd [rad/s].
template <class Scalar, int N>
JointVector<Scalar, N> friction(const LegChain<Scalar, N>& c,
                                const JointVector<Scalar, N>& qd) noexcept {
  return JointVector<Scalar, N>(c.friction.cwiseProduct(qd));
}

/// Coriolis/centrifugal torque c(q, qd) [N m]: the Newton-Euler torques of qd at zero
/// acceleration without gravity; q [rad], qd [rad/s].
template <class Scalar, int N>
JointVector<Scalar, N> coriolis(const LegChain<Scalar, N>& c, const JointVector<Scalar, N>& q,
                                const JointVector<Scalar, N>& qd) noexcept {
  return detail::newton_euler(c, chain_kinematics(c, q), qd, JointVector<Scalar, N>::Zero().eval(),
                              Scalar(0));
}

/// Coriolis/centrifugal matrix C(q, qd) [kg m^2/s] from the Christoffel symbols of M:
/// C_kl = sum_m 1/2 (dM_kl/dq_m + dM_km/dq_l - dM_lm/dq_k) qd_m (header comment).
template <class Scalar, int N>
JointMatrix<Scalar, N> coriolis_matrix(const LegChain<Scalar, N>& c,
                                       const JointVector<Scalar, N>& q,
                                       const JointVector<Scalar, N>& qd) noexcept {
  const ChainKinematics<Scalar, N> k = chain_kinematics(c, q);
  // dM[m](a, b) = dM_ab / dq_m: sum over links i >= max(a, b, m) (a link proximal of joint m
  // does not move with it) of m_i (d(p_i - o_a) . (p_i - o_b) + (p_i - o_a) . d(p_i - o_b)),
  // with d(p_i - o_a)/dq_m = z x (p_i - o_max(a, m)).
  JointArray<JointMatrix<Scalar, N>, N> dM{};
  for (int m = 0; m < N; ++m) {
    JointMatrix<Scalar, N>& D = dM[static_cast<std::size_t>(m)];
    D.setZero();
    for (int i = m; i < N; ++i) {
      const Scalar mass = c.links[static_cast<std::size_t>(i)].mass;
      const Vector2<Scalar>& p = k.com[static_cast<std::size_t>(i)];
      for (int a = 0; a <= i; ++a) {
        const Vector2<Scalar> ra = p - k.joint[static_cast<std::size_t>(a)];
        const Vector2<Scalar> da =
            detail::perp(Vector2<Scalar>(p - k.joint[static_cast<std::size_t>(a > m ? a : m)]));
        for (int b = 0; b <= i; ++b) {
          const Vector2<Scalar> rb = p - k.joint[static_cast<std::size_t>(b)];
          const Vector2<Scalar> db =
              detail::perp(Vector2<Scalar>(p - k.joint[static_cast<std::size_t>(b > m ? b : m)]));
          D(a, b) += mass * (da.dot(rb) + ra.dot(db));
        }
      }
    }
  }
  JointMatrix<Scalar, N> C = JointMatrix<Scalar, N>::Zero();
  for (int a = 0; a < N; ++a) {
    for (int b = 0; b < N; ++b) {
      for (int m = 0; m < N; ++m) {
        const auto um = static_cast<std::size_t>(m);
        const auto ub = static_cast<std::size_t>(b);
        const auto ua = static_cast<std::size_t>(a);
        C(a, b) += Scalar(0.5) * (dM[um](a, b) + dM[ub](a, m) - dM[ua](b, m)) * qd(m);
      }
    }
  }
  return C;
}

/// Inverse dynamics tau = M qdd + c + G + B qd [N m] by Newton-Euler; q [rad], qd [rad/s],
/// qdd [rad/s^2].
template <class Scalar, int N>
JointVector<Scalar, N> inverse_dynamics(const LegChain<Scalar, N>& c,
                                        const JointVector<Scalar, N>& q,
                                        const JointVector<Scalar, N>& qd,
                                        const JointVector<Scalar, N>& qdd) noexcept {
  return JointVector<Scalar, N>(
      detail::newton_euler(c, chain_kinematics(c, q), qd, qdd, c.gravity) + friction(c, qd));
}

/// Forward dynamics qdd = M^-1 (tau - c - G - B qd) [rad/s^2]: the bias by Newton-Euler at
/// zero acceleration, M from the kinematics of the same angles, a Cholesky solve; q [rad],
/// qd [rad/s], tau [N m].
template <class Scalar, int N>
JointVector<Scalar, N> forward_dynamics(const LegChain<Scalar, N>& c,
                                        const JointVector<Scalar, N>& q,
                                        const JointVector<Scalar, N>& qd,
                                        const JointVector<Scalar, N>& tau) noexcept {
  const ChainKinematics<Scalar, N> k = chain_kinematics(c, q);
  const JointVector<Scalar, N> bias =
      detail::newton_euler(c, k, qd, JointVector<Scalar, N>::Zero().eval(), c.gravity) +
      friction(c, qd);
  return detail::solve_spd(mass_matrix(c, k), JointVector<Scalar, N>(tau - bias));
}

// ---- The 3-link leg's closed form (the N = 3 specialisation behind the same interface) ----
//
// With J_i = I_i + m_i d_i^2 (each link's inertia about its proximal joint), the mass matrix
// of the 3-link chain depends on the relative angles theta2, theta3 only (derivation:
// docs/model.md, "Three links"; the same expansion of M_kl as above):
//   M11 = K1 + 2 h2 c2 + 2 h3 c3 + 2 h23 c23    M12 = K2 + h2 c2 + 2 h3 c3 + h23 c23
//   M13 = K3 + h3 c3 + h23 c23                  M22 = K2 + 2 h3 c3
//   M23 = K3 + h3 c3                            M33 = K3
//   K3 = J3, K2 = J2 + m3 L2^2 + K3, K1 = J1 + (m2 + m3) L1^2 + K2,
//   h2 = (m2 d2 + m3 L2) L1, h3 = m3 L2 d3, h23 = m3 L1 d3,
// (c2 = cos theta2, c3 = cos theta3, c23 = cos(theta2 + theta3)), the gravity torque
//   G = [g1 cos phi1 + g2 cos phi2 + g3 cos phi3, g2 cos phi2 + g3 cos phi3, g3 cos phi3],
//   g1 = (m1 d1 + (m2 + m3) L1) g, g2 = (m2 d2 + m3 L2) g, g3 = m3 d3 g,
// and c = Mdot qd - 1/2 [qd' dM/dq_k qd]_k (Lagrange's equations: Spong et al. eq. 6.59),
// with dM/dq2 and dM/dq3 from the sines. The generic functions above are its second
// derivation (tests/dynamics/test_chain.cpp compares them at rounding).

/// The constants of the 3-link closed form [kg m^2, N m, N m s/rad], computed once per leg.
template <class Scalar>
struct ThreeLinkCoefficients {
  Scalar K1, K2, K3;  ///< constant parts of M11 (and M12 = M22's), M22, M33 [kg m^2]
  Scalar h2, h3, h23;  ///< of cos theta2, cos theta3, cos(theta2 + theta3) [kg m^2]
  Scalar g1, g2, g3;   ///< of cos phi1, cos phi2, cos phi3 in G [N m]
  JointVector<Scalar, 3> b;  ///< viscous friction [N m s/rad]
  /// The constant diagonal of the mass matrix in the links' absolute angles (the forward
  /// dynamics' form, below): A1 = J1 + (m2 + m3) L1^2, A2 = J2 + m3 L2^2, A3 = J3 [kg m^2], and
  /// inv_A1 = 1 / A1 [1/(kg m^2)].
  Scalar A1, A2, A3, inv_A1;
};

/// The closed form's constants of a 3-link chain (the formulas above).
template <class Scalar>
ThreeLinkCoefficients<Scalar> coefficients(const LegChain<Scalar, 3>& c) noexcept {
  const Link<Scalar>& l1 = c.links[0];
  const Link<Scalar>& l2 = c.links[1];
  const Link<Scalar>& l3 = c.links[2];
  auto J = [](const Link<Scalar>& l) { return l.inertia + l.mass * l.com * l.com; };
  ThreeLinkCoefficients<Scalar> k{};
  k.K3 = J(l3);
  k.K2 = J(l2) + l3.mass * l2.length * l2.length + k.K3;
  k.K1 = J(l1) + (l2.mass + l3.mass) * l1.length * l1.length + k.K2;
  k.h2 = (l2.mass * l2.com + l3.mass * l2.length) * l1.length;
  k.h3 = l3.mass * l2.length * l3.com;
  k.h23 = l3.mass * l1.length * l3.com;
  k.g1 = (l1.mass * l1.com + (l2.mass + l3.mass) * l1.length) * c.gravity;
  k.g2 = (l2.mass * l2.com + l3.mass * l2.length) * c.gravity;
  k.g3 = l3.mass * l3.com * c.gravity;
  k.b = c.friction;
  k.A1 = J(l1) + (l2.mass + l3.mass) * l1.length * l1.length;
  k.A2 = J(l2) + l3.mass * l2.length * l2.length;
  k.A3 = J(l3);
  k.inv_A1 = Scalar(1) / k.A1;
  return k;
}

namespace detail {
/// The trigonometry of the closed form: of theta2, theta3, theta2 + theta3 and of the absolute
/// angles phi1..phi3 (one sincos per joint angle, the sums by the angle-sum identities).
template <class Scalar>
struct ThreeLinkTrig {
  Scalar c2, s2, c3, s3, c23, s23;
  Scalar cphi1, cphi2, cphi3;
};

/// The closed form's trigonometry from the sines and cosines of the three joint angles (from
/// any trigonometry policy: exoleg::sincos here, the firmware's FastTrig in ThreeLinkKernel).
template <class Scalar>
ThreeLinkTrig<Scalar> three_link_trig_from(const Scalar& s1, const Scalar& c1, const Scalar& s2,
                                           const Scalar& c2, const Scalar& s3,
                                           const Scalar& c3) noexcept {
  ThreeLinkTrig<Scalar> t{};
  t.s2 = s2;
  t.c2 = c2;
  t.s3 = s3;
  t.c3 = c3;
  t.c23 = t.c2 * t.c3 - t.s2 * t.s3;
  t.s23 = t.s2 * t.c3 + t.c2 * t.s3;
  t.cphi1 = c1;
  t.cphi2 = c1 * t.c2 - s1 * t.s2;
  const Scalar sphi2 = s1 * t.c2 + c1 * t.s2;
  t.cphi3 = t.cphi2 * t.c3 - sphi2 * t.s3;
  return t;
}

/// The closed form's trigonometry of angles q [rad]: for float and double one exoleg::sincos
/// per angle (the first two in one sincos2: one SIMD evaluation in double), the sums by the
/// angle-sum identities; generic scalars (AutoDiff) through std::sin/std::cos.
template <class Scalar>
ThreeLinkTrig<Scalar> three_link_trig(const JointVector<Scalar, 3>& q) noexcept {
  if constexpr (std::is_floating_point_v<Scalar>) {
    Scalar s1, c1, s2, c2, s3, c3;
    sincos2(q(0), q(1), s1, c1, s2, c2);
    sincos(q(2), s3, c3);
    return three_link_trig_from(s1, c1, s2, c2, s3, c3);
  } else {
    return three_link_trig_from(sin_of(q(0)), cos_of(q(0)), sin_of(q(1)), cos_of(q(1)),
                                sin_of(q(2)), cos_of(q(2)));
  }
}

template <class Scalar>
JointMatrix<Scalar, 3> three_link_mass_matrix(const ThreeLinkCoefficients<Scalar>& k,
                                              const ThreeLinkTrig<Scalar>& t) noexcept {
  const Scalar a = k.h2 * t.c2, b = k.h3 * t.c3, d = k.h23 * t.c23;
  JointMatrix<Scalar, 3> M;
  M(0, 0) = k.K1 + Scalar(2) * (a + b + d);
  M(0, 1) = k.K2 + a + Scalar(2) * b + d;
  M(0, 2) = k.K3 + b + d;
  M(1, 1) = k.K2 + Scalar(2) * b;
  M(1, 2) = k.K3 + b;
  M(2, 2) = k.K3;
  M(1, 0) = M(0, 1);
  M(2, 0) = M(0, 2);
  M(2, 1) = M(1, 2);
  return M;
}

/// c + G + B qd [N m] of the closed form.
template <class Scalar>
JointVector<Scalar, 3> three_link_bias(const ThreeLinkCoefficients<Scalar>& k,
                                       const ThreeLinkTrig<Scalar>& t,
                                       const JointVector<Scalar, 3>& qd) noexcept {
  // dM/dq2 = -[[2A, A, C], [A, 0, 0], [C, 0, 0]], dM/dq3 = -[[2(B + C), 2B + C, B + C],
  // [2B + C, 2B, B], [B + C, B, 0]] with A = h2 s2 + h23 s23, B = h3 s3, C = h23 s23. With
  // them, c = Mdot qd - 1/2 [0, qd' dM/dq2 qd, qd' dM/dq3 qd] expands and collects to
  //   c1 = -A w2 (2 w1 + w2) - (B + C) S,  c2 = A w1^2 - B S,  c3 = C w1^2 + B (w1 + w2)^2,
  //   S = w3 (2 w1 + 2 w2 + w3)
  // (the products of the velocities grouped; 15 operations instead of 40: the firmware's
  // three-joint RK4 step evaluates it four times per tick).
  const Scalar C = k.h23 * t.s23;
  const Scalar A = k.h2 * t.s2 + C;
  const Scalar B = k.h3 * t.s3;
  const Scalar w1 = qd(0), w2 = qd(1), w3 = qd(2);
  const Scalar w12 = w1 + w2;
  const Scalar S = w3 * (w12 + w12 + w3);
  const Scalar w1w1 = w1 * w1;
  const Scalar cor1 = -(A * w2 * (w1 + w12) + (B + C) * S);
  const Scalar cor2 = A * w1w1 - B * S;
  const Scalar cor3 = C * w1w1 + B * w12 * w12;
  const Scalar G3 = k.g3 * t.cphi3;
  const Scalar G2 = k.g2 * t.cphi2 + G3;
  const Scalar G1 = k.g1 * t.cphi1 + G2;
  return JointVector<Scalar, 3>(cor1 + G1 + k.b(0) * w1, cor2 + G2 + k.b(1) * w2,
                                cor3 + G3 + k.b(2) * w3);
}

/// Forward dynamics qdd [rad/s^2] of the 3-link leg given the closed form's trigonometry t,
/// qd [rad/s] and tau [N m], solved in the links' absolute angles phi1 = theta1, phi2 = theta1 +
/// theta2, phi3 = phi2 + theta3 (theta = T phi, T lower bidiagonal with 1, -1), where the mass
/// matrix has a constant diagonal (docs/model.md, "Three links"). Lagrange's equations with the
/// absolute angles as coordinates (Spong et al. sec. 6.4; the same kinetic and potential energy
/// as the relative-angle form above, M = T' M_phi T):
///   M_phi = [[A1, h2 c2, h23 c23], [h2 c2, A2, h3 c3], [h23 c23, h3 c3, A3]],
///   c_i = sum_j mu_ij sin(phi_i - phi_j) w_j^2 (mu_ij the coefficient of M_phi,ij, w = phid):
///   c = [-h2 s2 w2^2 - h23 s23 w3^2, h2 s2 w1^2 - h3 s3 w3^2, h23 s23 w1^2 + h3 s3 w2^2],
///   G = [g1 cos phi1, g2 cos phi2, g3 cos phi3],
/// the joint torques acting as T' (tau - B qd) = [n1 - n2, n2 - n3, n3]; then qdd = T phidd.
/// M_phi phidd = r by LDL' (Golub and Van Loan alg. 4.1.2) with the constant first pivot A1:
/// two divisions. About 55 operations where the relative-angle M, bias and LDL' took 80 (the
/// three-joint firmware's RK4 step evaluates it four times a tick: docs/firmware.md).
template <class Scalar>
JointVector<Scalar, 3> three_link_forward_dynamics(const ThreeLinkCoefficients<Scalar>& k,
                                                   const ThreeLinkTrig<Scalar>& t,
                                                   const JointVector<Scalar, 3>& qd,
                                                   const JointVector<Scalar, 3>& tau) noexcept {
  // Absolute angular velocities and the net joint torques.
  const Scalar w1 = qd(0);
  const Scalar w2 = w1 + qd(1);
  const Scalar w3 = w2 + qd(2);
  const Scalar n1 = tau(0) - k.b(0) * qd(0);
  const Scalar n2 = tau(1) - k.b(1) * qd(1);
  const Scalar n3 = tau(2) - k.b(2) * qd(2);
  // The right-hand side T' n - c - G in absolute angles.
  const Scalar hs2 = k.h2 * t.s2, hs3 = k.h3 * t.s3, hs23 = k.h23 * t.s23;
  const Scalar p1 = w1 * w1, p2 = w2 * w2, p3 = w3 * w3;
  const Scalar r1 = (n1 - n2) + hs2 * p2 + hs23 * p3 - k.g1 * t.cphi1;
  const Scalar r2 = (n2 - n3) - hs2 * p1 + hs3 * p3 - k.g2 * t.cphi2;
  const Scalar r3 = n3 - hs23 * p1 - hs3 * p2 - k.g3 * t.cphi3;
  // M_phi x = r by LDL' with the constant pivot A1: l21 = m12 / A1, l31 = m13 / A1, the second
  // pivot d2 = A2 - l21 m12, u = m23 - l31 m12 (= l32 d2). The third pivot and the forward
  // substitution carry a factor d2, so that x3 and 1/d2 are two independent divisions:
  //   x3 = (d2 (r3 - l31 r1) - u y2) / (d2 (A3 - l31 m13) - u^2),  x2 = (y2 - u x3) / d2.
  const Scalar m12 = k.h2 * t.c2, m13 = k.h23 * t.c23, m23 = k.h3 * t.c3;
  const Scalar l21 = m12 * k.inv_A1, l31 = m13 * k.inv_A1;
  const Scalar d2 = k.A2 - l21 * m12;
  const Scalar u = m23 - l31 * m12;
  const Scalar y2 = r2 - l21 * r1;
  const Scalar x3 = (d2 * (r3 - l31 * r1) - u * y2) / (d2 * (k.A3 - l31 * m13) - u * u);
  const Scalar inv_d2 = Scalar(1) / d2;
  const Scalar x2 = (y2 - u * x3) * inv_d2;
  const Scalar x1 = r1 * k.inv_A1 - l21 * x2 - l31 * x3;
  // Back to the joints: qdd = T phidd.
  return JointVector<Scalar, 3>(x1, x2 - x1, x3 - x2);
}
}  // namespace detail

/// M(q) [kg m^2] of the 3-link leg by its closed form; q [rad].
template <class Scalar>
JointMatrix<Scalar, 3> mass_matrix(const ThreeLinkCoefficients<Scalar>& k,
                                   const detail::identity_t<JointVector<Scalar, 3>>& q) noexcept {
  return detail::three_link_mass_matrix(k, detail::three_link_trig(q));
}

/// Forward dynamics qdd [rad/s^2] of the 3-link leg by its closed form (the constants computed
/// once: coefficients(chain)); q [rad], qd [rad/s], tau [N m].
template <class Scalar>
JointVector<Scalar, 3> forward_dynamics(
    const ThreeLinkCoefficients<Scalar>& k, const detail::identity_t<JointVector<Scalar, 3>>& q,
    const detail::identity_t<JointVector<Scalar, 3>>& qd,
    const detail::identity_t<JointVector<Scalar, 3>>& tau) noexcept {
  return detail::three_link_forward_dynamics(k, detail::three_link_trig(q), qd, tau);
}

/// Inverse dynamics tau = M qdd + c + G + B qd [N m] of the 3-link leg by its closed form,
/// given the trigonometry t of the angles; qd [rad/s], qdd [rad/s^2].
template <class Scalar>
JointVector<Scalar, 3> inverse_dynamics(
    const ThreeLinkCoefficients<Scalar>& k, const detail::ThreeLinkTrig<Scalar>& t,
    const detail::identity_t<JointVector<Scalar, 3>>& qd,
    const detail::identity_t<JointVector<Scalar, 3>>& qdd) noexcept {
  return JointVector<Scalar, 3>(detail::three_link_mass_matrix(k, t) * qdd +
                                detail::three_link_bias(k, t, qd));
}

/// Inverse dynamics tau = M qdd + c + G + B qd [N m] of the 3-link leg by its closed form.
template <class Scalar>
JointVector<Scalar, 3> inverse_dynamics(
    const ThreeLinkCoefficients<Scalar>& k, const detail::identity_t<JointVector<Scalar, 3>>& q,
    const detail::identity_t<JointVector<Scalar, 3>>& qd,
    const detail::identity_t<JointVector<Scalar, 3>>& qdd) noexcept {
  return inverse_dynamics(k, detail::three_link_trig(q), qd, qdd);
}

/// Gravity torques G [N m] of the 3-link leg by its closed form, given the trigonometry t of
/// the angles (three_link_trig, or ThreeLinkKernel::joint_trig_of through another policy).
template <class Scalar>
JointVector<Scalar, 3> gravity(const ThreeLinkCoefficients<Scalar>& k,
                               const detail::ThreeLinkTrig<Scalar>& t) noexcept {
  const Scalar G3 = k.g3 * t.cphi3;
  const Scalar G2 = k.g2 * t.cphi2 + G3;
  return JointVector<Scalar, 3>(k.g1 * t.cphi1 + G2, G2, G3);
}

/// Gravity torques G(q) [N m] of the 3-link leg by its closed form; q [rad].
template <class Scalar>
JointVector<Scalar, 3> gravity(const ThreeLinkCoefficients<Scalar>& k,
                               const detail::identity_t<JointVector<Scalar, 3>>& q) noexcept {
  return gravity(k, detail::three_link_trig(q));
}

namespace detail {
/// T + V [J] of the closed form from the joint angles' sines and cosines (any trigonometry
/// policy: exoleg::sincos here, LanesTrig in dynamics/batch.hpp) and qd [rad/s]: T = 1/2 qd' M
/// qd with the closed form's M, and V = g1 sin phi1 + g2 sin phi2 + g3 sin phi3 (the absolute
/// angles by the angle-sum identities, as three_link_trig_from), whose derivatives dV/dq_i
/// are the gravity torques above. With the g_i of coefficients(chain), V is the chain's
/// g sum_i m_i y_i (y of each centre of mass, up from the hip; zero with the links
/// horizontal), term by term: m1 lc1 sin phi1 + m2 (L1 sin phi1 + lc2 sin phi2) + m3 (L1 sin
/// phi1 + L2 sin phi2 + lc3 sin phi3), collected by sin phi_i (docs/model.md, "Three links").
template <class Scalar>
Scalar three_link_energy_from(const ThreeLinkCoefficients<Scalar>& k, const Scalar& s1,
                              const Scalar& c1, const Scalar& s2, const Scalar& c2,
                              const Scalar& s3, const Scalar& c3,
                              const JointVector<Scalar, 3>& qd) noexcept {
  const ThreeLinkTrig<Scalar> t = three_link_trig_from(s1, c1, s2, c2, s3, c3);
  const Scalar sphi2 = s1 * c2 + c1 * s2;
  const Scalar sphi3 = sphi2 * c3 + t.cphi2 * s3;
  const Scalar T = Scalar(0.5) * qd.dot(three_link_mass_matrix(k, t) * qd);
  return T + (k.g1 * s1 + k.g2 * sphi2 + k.g3 * sphi3);
}
}  // namespace detail

/// Total mechanical energy T + V [J] of the 3-link leg by its closed form
/// (detail::three_link_energy_from: equal to the chain's total_energy to rounding); q [rad],
/// qd [rad/s].
template <class Scalar>
Scalar total_energy(const ThreeLinkCoefficients<Scalar>& k,
                    const detail::identity_t<JointVector<Scalar, 3>>& q,
                    const detail::identity_t<JointVector<Scalar, 3>>& qd) noexcept {
  using detail::cos_of;
  using detail::sin_of;
  if constexpr (std::is_floating_point_v<Scalar>) {
    Scalar s1, c1, s2, c2, s3, c3;
    sincos2(q(0), q(1), s1, c1, s2, c2);
    sincos(q(2), s3, c3);
    return detail::three_link_energy_from(k, s1, c1, s2, c2, s3, c3, qd);
  } else {
    return detail::three_link_energy_from(k, sin_of(q(0)), cos_of(q(0)), sin_of(q(1)), cos_of(q(1)),
                                          sin_of(q(2)), cos_of(q(2)), qd);
  }
}

/// Viscous friction torques B qd [N m] of the closed form's constants; qd [rad/s].
template <class Scalar>
JointVector<Scalar, 3> friction(const ThreeLinkCoefficients<Scalar>& k,
                                const detail::identity_t<JointVector<Scalar, 3>>& qd) noexcept {
  return k.b.cwiseProduct(qd);
}

/// State derivative of the 3-link leg by its closed form (the constants computed once).
template <class Scalar>
JointState<Scalar, 3> state_derivative(
    const ThreeLinkCoefficients<Scalar>& k, const detail::identity_t<JointState<Scalar, 3>>& x,
    const detail::identity_t<JointVector<Scalar, 3>>& u) noexcept {
  return state_rate(x, forward_dynamics(k, angles(x), velocities(x), u));
}

/// The leg model of N joints and the constants of its fast evaluation, for code templated on
/// the joints (the controllers, the plant): N = 2 is the paper's LegModel with its
/// DynamicsCoefficients, N = 3 the LegChain with its ThreeLinkCoefficients.
template <class Scalar, int N>
struct LegTypes;
template <class Scalar>
struct LegTypes<Scalar, 2> {
  using Model = LegModel<Scalar>;
  using Coefficients = DynamicsCoefficients<Scalar>;
  using Trig = JointTrig<Scalar>;
};
template <class Scalar>
struct LegTypes<Scalar, 3> {
  using Model = LegChain<Scalar, 3>;
  using Coefficients = ThreeLinkCoefficients<Scalar>;
  using Trig = detail::ThreeLinkTrig<Scalar>;
};
/// The leg model of N joints (LegModel for 2, LegChain for 3).
template <class Scalar, int N>
using LegOf = typename LegTypes<Scalar, N>::Model;
/// Its coefficients(model) type.
template <class Scalar, int N>
using LegCoefficientsOf = typename LegTypes<Scalar, N>::Coefficients;
/// The trigonometry its closed form evaluates once per state (JointTrig for 2, ThreeLinkTrig
/// for 3): what the controllers' trigonometry overloads take.
template <class Scalar, int N>
using JointTrigOf = typename LegTypes<Scalar, N>::Trig;

/// The trigonometry of angles q [rad] that the closed form of N joints evaluates once per
/// state (joint_trig for 2, three_link_trig for 3), for code templated on the joints.
template <class Scalar, int N>
JointTrigOf<Scalar, N> joint_trig_of(const JointVector<Scalar, N>& q) noexcept {
  if constexpr (N == 2) {
    return joint_trig(q);
  } else {
    return detail::three_link_trig(q);
  }
}

/// Kinetic energy T = 1/2 qd' M(q) qd [J]; q [rad], qd [rad/s].
template <class Scalar, int N>
Scalar kinetic_energy(const LegChain<Scalar, N>& c, const JointVector<Scalar, N>& q,
                      const JointVector<Scalar, N>& qd) noexcept {
  return Scalar(0.5) * qd.dot(mass_matrix(c, q) * qd);
}

/// Potential energy V = g sum_i m_i y(p_i) [J], zero with every centre of mass at the height
/// of the fixed joint; q [rad].
template <class Scalar, int N>
Scalar potential_energy(const LegChain<Scalar, N>& c, const JointVector<Scalar, N>& q) noexcept {
  const ChainKinematics<Scalar, N> k = chain_kinematics(c, q);
  Scalar v = Scalar(0);
  for (std::size_t i = 0; i < static_cast<std::size_t>(N); ++i) {
    v += c.links[i].mass * k.com[i](1);
  }
  return c.gravity * v;
}

/// Total mechanical energy T + V [J]; q [rad], qd [rad/s].
template <class Scalar, int N>
Scalar total_energy(const LegChain<Scalar, N>& c, const JointVector<Scalar, N>& q,
                    const JointVector<Scalar, N>& qd) noexcept {
  return kinetic_energy(c, q, qd) + potential_energy(c, q);
}

/// State derivative xdot = [w1, qdd1, ..., wN, qddN] of a state [theta1, omega1, ...] [rad,
/// rad/s] under joint torques u [N m].
template <class Scalar, int N>
JointState<Scalar, N> state_derivative(const LegChain<Scalar, N>& c,
                                       const JointState<Scalar, N>& x,
                                       const JointVector<Scalar, N>& u) noexcept {
  return state_rate(x, forward_dynamics(c, angles(x), velocities(x), u));
}

}  // namespace exoleg
