// The N-link chain's dynamics (dynamics/chain.hpp) against independent computations: for two
// links the closed form of dynamics.hpp; for three links a sympy derivation of Lagrange's
// equations (scripts/gen_three_link_oracle.py), AutoDiff derivatives of M and of the energy
// (Mdot - 2C skew, G = dV/dq, the power balance), inverse of forward, and the 2-link leg as
// the 3-link leg with the hip held.
#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <catch2/catch.hpp>
#include <cmath>

#include "exoleg/dynamics/chain.hpp"
#include "exoleg/exoleg.hpp"
#include "exoleg/sim/rk4.hpp"
#include "support/test_support.hpp"
#include "unsupported/Eigen/AutoDiff"

#include "dynamics/data/three_link_lagrange.inc"

using namespace exoleg;

namespace {

/// |a - b| <= tolerance * scale, entry by entry, for a scale of the quantity (its largest
/// entry, at least 1): an oracle's tolerance relative to the size of what is compared.
template <class A, class B>
bool near_scaled(const A& a, const B& b, double tolerance) {
  const double scale = std::max(1.0, std::max(a.template cast<double>().cwiseAbs().maxCoeff(),
                                               b.template cast<double>().cwiseAbs().maxCoeff()));
  return (a.template cast<double>() - b.template cast<double>()).cwiseAbs().maxCoeff() <=
         tolerance * scale;
}

template <class S>
constexpr double oracle_tol() {
  return std::is_same_v<S, float> ? 2e-5 : 1e-12;
}

/// The oracle's leg (kOracleLinks ...), in scalar S.
template <class S>
LegChain<S, 3> oracle_chain() {
  LegChain<double, 3> c{};
  for (std::size_t i = 0; i < 3; ++i) {
    c.links[i] = Link<double>{kOracleLinks[i][0], kOracleLinks[i][2], kOracleLinks[i][1],
                              kOracleLinks[i][3]};
    c.friction(static_cast<Eigen::Index>(i)) = kOracleFriction[i];
  }
  c.gravity = kOracleGravity;
  c.torque_limit.setConstant(15.0);
  return c.template cast<S>();
}

/// A random 3-link leg (test::Sampler::chain3).
template <class S>
LegChain<S, 3> random_chain3(test::Sampler<S>& rnd) {
  return rnd.chain3();
}

template <class S>
JointVector<S, 3> random3(test::Sampler<S>& rnd, double lo, double hi) {
  return rnd.vector3(lo, hi);
}

}  // namespace

TEMPLATE_TEST_CASE("The 2-link chain has the closed form's dynamics", "[dynamics][chain]", float,
                   double) {
  using S = TestType;
  const double tol = oracle_tol<S>();
  test::for_random_models<S>(300, [&](const LegModel<S>& m, test::Sampler<S>& rnd) {
    const LegChain<S, 2> c = chain_of(m);
    const Vector2<S> q = rnd.angles();
    const Vector2<S> qd = rnd.speeds();
    const Vector2<S> tau = rnd.torques();
    CHECK(near_scaled(mass_matrix(c, q), mass_matrix(m, q), tol));
    CHECK(near_scaled(coriolis_matrix(c, q, qd), coriolis_matrix(m, q, qd), tol));
    CHECK(near_scaled(coriolis(c, q, qd), coriolis(m, q, qd), tol));
    CHECK(near_scaled(gravity(c, q), gravity(m, q), tol));
    CHECK(near_scaled(friction(c, qd), friction(m, qd), tol));
    CHECK(near_scaled(inverse_dynamics(c, q, qd, tau), inverse_dynamics(m, q, qd, tau), tol));
    // The accelerations carry M's condition number (the foot's inertia is small beside the
    // shank's): compare them at the scale of M^-1 tau's residual, as tau - M qdd.
    const Vector2<S> qdd = forward_dynamics(c, q, qd, tau);
    CHECK(near_scaled(inverse_dynamics(m, q, qd, qdd), tau, 10 * tol));
    const State<S> x = make_state(q, qd);
    CHECK(near_scaled(Vector2<S>(velocities(state_derivative(c, x, tau))),
                      Vector2<S>(velocities(state_derivative(m, x, tau))),
                      10 * tol * (1.0 + static_cast<double>(qdd.cwiseAbs().maxCoeff()))));
    const S e_chain = total_energy(c, q, qd);
    const S e_closed = total_energy(m, q, qd);
    CHECK(std::abs(static_cast<double>(e_chain - e_closed)) <=
          tol * std::max(1.0, std::abs(static_cast<double>(e_closed)) +
                                  static_cast<double>(kinetic_energy(m, q, qd))));
  });
}

TEMPLATE_TEST_CASE("The 3-link chain equals Lagrange's equations derived in sympy",
                   "[dynamics][chain]", float, double) {
  using S = TestType;
  const double tol = oracle_tol<S>();
  const LegChain<S, 3> c = oracle_chain<S>();
  for (const auto& row : kOracleStates) {
    const JointVector<S, 3> q = Eigen::Vector3d(row[0], row[1], row[2]).cast<S>();
    const JointVector<S, 3> qd = Eigen::Vector3d(row[3], row[4], row[5]).cast<S>();
    const JointVector<S, 3> tau = Eigen::Vector3d(row[6], row[7], row[8]).cast<S>();
    const Eigen::Matrix<double, 3, 3, Eigen::RowMajor> M_ref(&row[9]);
    const Eigen::Vector3d c_ref(row[18], row[19], row[20]);
    const Eigen::Vector3d G_ref(row[21], row[22], row[23]);
    const Eigen::Vector3d qdd_ref(row[24], row[25], row[26]);
    CHECK(near_scaled(mass_matrix(c, q), M_ref, tol));
    CHECK(near_scaled(coriolis(c, q, qd), c_ref, tol));
    CHECK(near_scaled(JointVector<S, 3>(coriolis_matrix(c, q, qd) * qd), c_ref, tol));
    CHECK(near_scaled(gravity(c, q), G_ref, tol));
    // qdd carries M's condition number (about 10^3 here): compared in double only; in float
    // through the torque it gives back.
    if constexpr (std::is_same_v<S, double>) {
      CHECK(near_scaled(forward_dynamics(c, q, qd, tau), qdd_ref, tol));
    }
    CHECK(near_scaled(inverse_dynamics(c, q, qd, JointVector<S, 3>(qdd_ref.cast<S>())), tau,
                      tol * (1.0 + qdd_ref.cwiseAbs().maxCoeff())));
  }
}

TEMPLATE_TEST_CASE("3 links: M is SPD, inverse of forward, c = C qd", "[dynamics][chain]", float,
                   double) {
  using S = TestType;
  test::Sampler<S> rnd;
  for (int n = 0; n < 300; ++n) {
    const LegChain<S, 3> c = random_chain3(rnd);
    const JointVector<S, 3> q = random3(rnd, -kPi, kPi);
    const JointVector<S, 3> qd = random3(rnd, -10, 10);
    const JointVector<S, 3> tau = random3(rnd, -15, 15);
    const JointMatrix<S, 3> M = mass_matrix(c, q);
    CHECK(M == M.transpose());
    CHECK(Eigen::SelfAdjointEigenSolver<JointMatrix<double, 3>>(M.template cast<double>())
              .eigenvalues()
              .minCoeff() > 0.0);
    const JointVector<S, 3> qdd = forward_dynamics(c, q, qd, tau);
    // tau back from qdd, to M's rounding: |M| |qdd| eps.
    const double scale = static_cast<double>(M.norm() * qdd.norm()) + 1.0;
    CHECK((inverse_dynamics(c, q, qd, qdd) - tau).template cast<double>().norm() <=
          scale * (std::is_same_v<S, float> ? 1e-5 : 1e-13));
    CHECK(near_scaled(JointVector<S, 3>(coriolis_matrix(c, q, qd) * qd), coriolis(c, q, qd),
                      std::is_same_v<S, float> ? 1e-4 : 1e-12));
  }
}

TEST_CASE("3 links: Mdot - 2C is skew, G = dV/dq, and the power balance (AutoDiff)",
          "[dynamics][chain]") {
  using AD = Eigen::AutoDiffScalar<Eigen::Vector3d>;
  test::Sampler<double> rnd;
  for (int n = 0; n < 200; ++n) {
    const LegChain<double, 3> c = random_chain3(rnd);
    const LegChain<AD, 3> cad = c.cast<AD>();
    const Eigen::Vector3d q = random3(rnd, -kPi, kPi);
    const Eigen::Vector3d qd = random3(rnd, -10, 10);
    const Eigen::Vector3d tau = random3(rnd, -15, 15);
    JointVector<AD, 3> qa;
    for (int i = 0; i < 3; ++i) qa(i) = AD(q(i), 3, i);
    // Mdot = sum_m dM/dq_m qd_m.
    const JointMatrix<AD, 3> Ma = mass_matrix(cad, qa);
    Eigen::Matrix3d Mdot;
    for (int a = 0; a < 3; ++a) {
      for (int b = 0; b < 3; ++b) Mdot(a, b) = Ma(a, b).derivatives().dot(qd);
    }
    const Eigen::Matrix3d Nm = Mdot - 2.0 * coriolis_matrix(c, q, qd);
    CHECK((Nm + Nm.transpose()).norm() <= 1e-12 * (1.0 + Mdot.norm()));
    // G = dV/dq.
    const Eigen::Vector3d dV = potential_energy(cad, qa).derivatives();
    CHECK(near_scaled(gravity(c, q), dV, 1e-12));
    // dE/dt = qd' (tau - B qd): E's gradient in q (AutoDiff) and in qd (M qd) along the motion.
    JointVector<AD, 3> qda;
    for (int i = 0; i < 3; ++i) qda(i) = AD(qd(i), 3, i);
    const Eigen::Vector3d qdd = forward_dynamics(c, q, qd, tau);
    const JointVector<AD, 3> q_const = q.cast<AD>();
    const JointVector<AD, 3> qd_const = qd.cast<AD>();
    const double dEdt = total_energy(cad, qa, qd_const).derivatives().dot(qd) +
                        kinetic_energy(cad, q_const, qda).derivatives().dot(qdd);
    const double power = qd.dot(tau - friction(c, qd));
    CHECK(std::abs(dEdt - power) <=
          1e-10 * (1.0 + std::abs(power) + qd.cwiseAbs().dot(tau.cwiseAbs())));
    // The same balance for the closed form's energy (dynamics/chain.hpp: g_i sin phi_i), its
    // gradients by AutoDiff, along the closed form's own accelerations.
    const ThreeLinkCoefficients<double> k = coefficients(c);
    const ThreeLinkCoefficients<AD> kad = coefficients(cad);
    const Eigen::Vector3d qdd_k = forward_dynamics(k, q, qd, tau);
    const double dEdt_k = total_energy(kad, qa, qd_const).derivatives().dot(qd) +
                          total_energy(kad, q_const, qda).derivatives().dot(qdd_k);
    CHECK(std::abs(dEdt_k - qd.dot(tau - friction(k, qd))) <=
          1e-10 * (1.0 + std::abs(power) + qd.cwiseAbs().dot(tau.cwiseAbs())));
  }
}

TEST_CASE("The 2-link leg is the 3-link leg with the hip held", "[dynamics][chain]") {
  // The shank and foot of the 3-link leg are those of the 2-link leg of the same subject; with
  // the hip held (theta1 fixed: the hip torque that makes qdd1 = 0), the knee is a fixed point
  // and the shank's absolute angle theta1 + theta2 is the 2-link leg's theta1.
  const Subject<double> s{1.75, 70.0};
  const LegModel<double> m2 = make_leg_model(s);
  const Result<LegChain<double, 3>> r3 = try_make_leg_chain3(s);
  REQUIRE(r3.ok());
  const LegChain<double, 3> c3 = r3.value();
  CHECK(c3.links[1].mass == m2.shank.mass);
  CHECK(c3.links[2].inertia == m2.foot.inertia);
  const double hip = -1.2;  // the thigh held 21 degrees forward of hanging
  // The torque law of the held hip: knee and ankle torques given, the hip's solves row 1 of
  // M qdd + bias = tau with qdd1 = 0 (qdd2, qdd3 from rows 2-3).
  const Eigen::Vector2d knee_ankle(2.0, -0.5);
  auto held = [&](double, const JointState<double, 3>& x, const Eigen::Vector2d& u) noexcept {
    const Eigen::Vector3d q = angles(x);
    const Eigen::Vector3d qd = velocities(x);
    const Eigen::Matrix3d M = mass_matrix(c3, q);
    const Eigen::Vector3d bias = inverse_dynamics(c3, q, qd, Eigen::Vector3d::Zero().eval());
    const Eigen::Vector2d lower =
        M.bottomRightCorner<2, 2>().ldlt().solve(u - bias.tail<2>());
    const Eigen::Vector3d tau(M.row(0).tail<2>().dot(lower) + bias(0), u(0), u(1));
    return state_derivative(c3, x, tau);
  };
  auto free2 = [&](double, const State<double>& x, const Eigen::Vector2d& u) noexcept {
    return state_derivative(m2, x, u);
  };
  JointState<double, 3> x3;
  x3 << hip, 0.0, 0.4, -1.0, 0.3, 2.0;
  State<double> x2;
  x2 << hip + 0.4, -1.0, 0.3, 2.0;
  double worst = 0.0;
  for (int i = 0; i < 2000; ++i) {  // 2 s at 1 ms
    x3 = rk4_step(held, 0.0, x3, knee_ankle, 1e-3);
    x2 = rk4_step(free2, 0.0, x2, knee_ankle, 1e-3);
    worst = std::max({worst, std::abs(x3(0) - hip), std::abs(x3(2) + x3(0) - x2(0)),
                      std::abs(x3(3) - x2(1)), std::abs(x3(4) - x2(2)), std::abs(x3(5) - x2(3))});
  }
  CHECK(worst <= 1e-9);
  // And the leg moved: the check compares a motion, not two legs at rest.
  CHECK(std::abs(x2(0) - (hip + 0.4)) > 0.1);
}

TEMPLATE_TEST_CASE("The 3-link closed form equals the generic chain and the sympy oracle",
                   "[dynamics][chain]", float, double) {
  using S = TestType;
  const double tol = oracle_tol<S>();
  test::Sampler<S> rnd;
  for (int n = 0; n < 300; ++n) {
    const LegChain<S, 3> c = random_chain3(rnd);
    const ThreeLinkCoefficients<S> k = coefficients(c);
    const JointVector<S, 3> q = random3(rnd, -kPi, kPi);
    const JointVector<S, 3> qd = random3(rnd, -10, 10);
    const JointVector<S, 3> tau = random3(rnd, -15, 15);
    const JointMatrix<S, 3> M = mass_matrix(c, q);
    CHECK(near_scaled(mass_matrix(k, q), M, tol));
    const JointVector<S, 3> qdd = forward_dynamics(k, q, qd, tau);
    // Both accelerations give back tau through the generic inverse dynamics (Newton-Euler).
    const double scale = static_cast<double>(M.norm() * qdd.norm()) + 1.0;
    CHECK((inverse_dynamics(c, q, qd, qdd) - tau).template cast<double>().norm() <=
          scale * (std::is_same_v<S, float> ? 1e-5 : 1e-13));
    CHECK(near_scaled(inverse_dynamics(k, q, qd, qdd), inverse_dynamics(c, q, qd, qdd),
                      tol * (1.0 + static_cast<double>(qdd.cwiseAbs().maxCoeff()))));
    // The closed form's T + V (g_i sin phi_i) is the chain's (its centres of mass' heights):
    // within the rounding of the terms, T and |V|'s amplitudes g1 + g2 + g3.
    const S e_scale = S(0.5) * qd.cwiseAbs().dot(M.cwiseAbs() * qd.cwiseAbs()) + k.g1 + k.g2 + k.g3;
    CHECK(std::abs(static_cast<double>(total_energy(k, q, qd) - total_energy(c, q, qd))) <=
          tol * static_cast<double>(e_scale));
  }
  const ThreeLinkCoefficients<S> k = coefficients(oracle_chain<S>());
  for (const auto& row : kOracleStates) {
    const JointVector<S, 3> q = Eigen::Vector3d(row[0], row[1], row[2]).cast<S>();
    const JointVector<S, 3> qd = Eigen::Vector3d(row[3], row[4], row[5]).cast<S>();
    const JointVector<S, 3> tau = Eigen::Vector3d(row[6], row[7], row[8]).cast<S>();
    const Eigen::Matrix<double, 3, 3, Eigen::RowMajor> M_ref(&row[9]);
    const Eigen::Vector3d qdd_ref(row[24], row[25], row[26]);
    CHECK(near_scaled(mass_matrix(k, q), M_ref, tol));
    if constexpr (std::is_same_v<S, double>) {
      CHECK(near_scaled(forward_dynamics(k, q, qd, tau), qdd_ref, tol));
    }
  }
}
