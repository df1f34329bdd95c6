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
//     hence M_kl = sum_{i >= max(k, l)} I_i + m_i (p_i - o_k) . (p_i - o_l).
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
/// [m/s^2] given (0: none), without friction.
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
  return tau;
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
