// exoleg: optimal excitation trajectories for identification (Swevers, Ganseman, Tukel,
// De Schutter, Van Brussel, "Optimal robot excitation and identification", IEEE Trans. Robot.
// Autom. 13(5), 1997): per joint a finite Fourier series of base frequency f,
//
//   q_i(t) = q0_i + sum_{l=1..H} [ a_il / (w l) sin(w l t) - b_il / (w l) cos(w l t) ],  w = 2 pi f
//
// (periodic, so the log can be averaged over periods, and with analytic qd and qdd), whose
// coefficients minimise the condition number of the column-scaled regressor stacked over one
// period (least_squares.hpp's definition), subject to the range of motion, a speed limit and a
// torque limit for the predicted model (inverse_dynamics). The constraints enter as a penalty
// (1e3 per unit of relative violation); the optimiser is a seeded random search followed by
// Nelder-Mead (Nelder and Mead, Comput. J. 7(4), 1965; Lagarias et al., SIAM J. Optim. 9(1),
// 1998, the standard coefficients 1, 2, 1/2, 1/2). For N = 2 joints (knee, ankle: the 7 base
// parameters) or 3 (hip, knee, ankle: the 12 of regressor3). Desktop code (std::vector,
// double).
#pragma once

#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "exoleg/core/constants.hpp"
#include "exoleg/core/error.hpp"
#include "exoleg/dynamics/chain.hpp"
#include "exoleg/dynamics/dynamics.hpp"
#include "exoleg/ident/regressor.hpp"
#include "exoleg/model/clinical.hpp"

namespace exoleg::ident {

/// A Fourier-series trajectory of every joint (N = 2 or 3).
template <int N>
struct JointFourierTrajectory {
  using Vector = JointVector<double, N>;
  double base_frequency = 0.2;          ///< f [Hz]
  Vector offset = Vector::Zero();       ///< q0 [rad]
  std::vector<Vector> a, b;             ///< per harmonic l = 1..H [rad/s]

  [[nodiscard]] int harmonics() const noexcept { return static_cast<int>(a.size()); }

  /// q [rad], qd [rad/s], qdd [rad/s^2] at time t [s].
  void evaluate(double t, Vector& q, Vector& qd, Vector& qdd) const noexcept {
    const double w = 2 * kPi * base_frequency;
    q = offset;
    qd.setZero();
    qdd.setZero();
    for (std::size_t l = 0; l < a.size(); ++l) {
      const double wl = w * static_cast<double>(l + 1);
      const double s = std::sin(wl * t);
      const double c = std::cos(wl * t);
      q += (a[l] * s - b[l] * c) / wl;
      qd += a[l] * c + b[l] * s;
      qdd += wl * (b[l] * c - a[l] * s);
    }
  }
};

/// The 2-link trajectory (knee, ankle).
using FourierTrajectory = JointFourierTrajectory<2>;

/// The constraints and options of the design of N joints.
template <int N>
struct JointExcitationOptions {
  using Vector = JointVector<double, N>;
  int harmonics = 5;
  double base_frequency = 0.2;  ///< [Hz] (period 5 s)
  /// [rad]: the default range of motion (clinical.hpp: seated knee and ankle; with the hip)
  JointLimits<double, N> range = default_joint_limits<double, N>();
  double range_margin = deg_to_rad(5.0);  ///< inside the range [rad]
  /// Speed limit [rad/s] (90 deg/s: control/reference.hpp's default reference limit).
  Vector max_velocity = Vector::Constant(deg_to_rad(90.0));
  Vector max_torque = Vector::Constant(15);  ///< [N m]
  double torque_margin = 0.8;    ///< the predicted torque stays below this fraction of the limit
  int samples_per_period = 100;  ///< points of the stacked regressor
  int random_starts = 200;
  int iterations = 4000;  ///< Nelder-Mead evaluations
  unsigned seed = 1;
};

/// The 2-link options.
using ExcitationOptions = JointExcitationOptions<2>;

/// The result: the trajectory, its condition number and its largest constraint violation
/// (0 when feasible).
template <int N>
struct JointExcitationDesign {
  JointFourierTrajectory<N> trajectory;
  double condition_number = 0;
  double violation = 0;
};
/// The 2-link design.
using ExcitationDesign = JointExcitationDesign<2>;

namespace detail {

/// The design's vector x: the offsets q0 (N), then per harmonic l the a_l (N) and b_l (N).
template <int N>
JointFourierTrajectory<N> unpack(const Eigen::VectorXd& x, const JointExcitationOptions<N>& o) {
  JointFourierTrajectory<N> tr;
  tr.base_frequency = o.base_frequency;
  tr.offset = x.head<N>();
  for (int l = 0; l < o.harmonics; ++l) {
    tr.a.push_back(x.segment<N>(N + 2 * N * l));
    tr.b.push_back(x.segment<N>(2 * N + 2 * N * l));
  }
  return tr;
}

/// Condition number of the column-scaled stacked regressor and the relative violation, for
/// the leg's closed-form constants k (DynamicsCoefficients, ThreeLinkCoefficients).
template <int N>
void excitation_cost(const JointFourierTrajectory<N>& tr, const LegCoefficientsOf<double, N>& k,
                     const JointExcitationOptions<N>& o, double& cond, double& violation) {
  constexpr int P = kBaseParametersOf<N>;
  using Vector = JointVector<double, N>;
  Eigen::Matrix<double, P, P> A;
  A.setZero();
  violation = 0;
  const Vector lo = o.range.lower.array() + o.range_margin;
  const Vector hi = o.range.upper.array() - o.range_margin;
  const double period = 1 / o.base_frequency;
  Vector q, qd, qdd;
  for (int i = 0; i < o.samples_per_period; ++i) {
    tr.evaluate(period * i / o.samples_per_period, q, qd, qdd);
    const Regressor<double, P> Y = joint_regressor<double, P>(q, qd, qdd, kCoulombVelocityScale);
    A.noalias() += Y.transpose() * Y;
    const Vector tau = inverse_dynamics(k, q, qd, qdd);
    for (int j = 0; j < N; ++j) {
      const double span = hi(j) - lo(j);
      violation = std::max(violation, (lo(j) - q(j)) / span);
      violation = std::max(violation, (q(j) - hi(j)) / span);
      violation = std::max(violation, std::abs(qd(j)) / o.max_velocity(j) - 1);
      violation = std::max(violation, std::abs(tau(j)) / (o.torque_margin * o.max_torque(j)) - 1);
    }
  }
  Eigen::Matrix<double, P, 1> s;
  for (int j = 0; j < P; ++j) s(j) = A(j, j) > 0 ? 1 / std::sqrt(A(j, j)) : 1.0;
  const Eigen::Matrix<double, P, P> As = s.asDiagonal() * A * s.asDiagonal();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, P, P>> eig(As, Eigen::EigenvaluesOnly);
  const double lmin = eig.eigenvalues()(0);
  cond = lmin > 0 ? std::sqrt(eig.eigenvalues()(P - 1) / lmin)
                  : std::numeric_limits<double>::infinity();
}

template <int N>
double penalised(const Eigen::VectorXd& x, const LegCoefficientsOf<double, N>& k,
                 const JointExcitationOptions<N>& o) {
  double cond = 0, violation = 0;
  excitation_cost(unpack(x, o), k, o, cond, violation);
  if (!std::isfinite(cond)) cond = 1e12;
  return std::log(cond) + 1e3 * violation;
}

}  // namespace detail

/// The condition number and violation of a trajectory (as the design measures them).
template <int N>
JointExcitationDesign<N> evaluate_excitation(
    const JointFourierTrajectory<N>& tr,
    const exoleg::detail::identity_t<LegCoefficientsOf<double, N>>& k,
    const JointExcitationOptions<N>& o) {
  JointExcitationDesign<N> d;
  d.trajectory = tr;
  detail::excitation_cost(tr, k, o, d.condition_number, d.violation);
  return d;
}

/// Designs an excitation trajectory for the model with closed-form constants k
/// (DynamicsCoefficients for 2 joints, ThreeLinkCoefficients for 3; deterministic for a seed).
/// The cost is log(condition number) + 1e3 x the largest relative violation.
template <int N>
JointExcitationDesign<N> design_excitation(
    const exoleg::detail::identity_t<LegCoefficientsOf<double, N>>& k,
    const JointExcitationOptions<N>& o) {
  using Vector = JointVector<double, N>;
  const int n = N + 2 * N * o.harmonics;
  std::mt19937 rng(o.seed);
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  const Vector centre = (o.range.lower + o.range.upper) / 2;
  const Vector half = (o.range.upper - o.range.lower) / 2 - Vector::Constant(o.range_margin);
  // Random search: random coefficients, each joint scaled into its range and speed limit.
  Eigen::VectorXd best(n);
  double best_cost = std::numeric_limits<double>::infinity();
  for (int r = 0; r < o.random_starts; ++r) {
    Eigen::VectorXd x(n);
    for (int j = 0; j < N; ++j) x(j) = centre(j) + 0.3 * half(j) * uni(rng);
    for (int i = N; i < n; ++i) x(i) = uni(rng);
    for (int j = 0; j < N; ++j) {
      double amp = 0, speed = 0;
      for (int l = 0; l < o.harmonics; ++l) {
        const double wl = 2 * kPi * o.base_frequency * (l + 1);
        const double a = std::abs(x(N + 2 * N * l + j)), b = std::abs(x(2 * N + 2 * N * l + j));
        amp += (a + b) / wl;
        speed += a + b;
      }
      const double room = half(j) - std::abs(x(j) - centre(j));
      const double f = std::min(room / amp, o.max_velocity(j) / speed);
      for (int l = 0; l < o.harmonics; ++l) {
        x(N + 2 * N * l + j) *= f;
        x(2 * N + 2 * N * l + j) *= f;
      }
    }
    const double c = detail::penalised<N>(x, k, o);
    if (c < best_cost) {
      best_cost = c;
      best = x;
    }
  }
  // Nelder-Mead from the best start (initial simplex: 10 % of each coordinate's scale).
  std::vector<Eigen::VectorXd> simplex(static_cast<std::size_t>(n + 1), best);
  std::vector<double> cost(static_cast<std::size_t>(n + 1), best_cost);
  for (int i = 0; i < n; ++i) {
    Eigen::VectorXd& v = simplex[static_cast<std::size_t>(i + 1)];
    v(i) += i < N ? 0.1 * half(i) : 0.1 * (std::abs(v(i)) + 0.05);
    cost[static_cast<std::size_t>(i + 1)] = detail::penalised<N>(v, k, o);
  }
  int evaluations = n + 1;
  std::vector<std::size_t> order(simplex.size());
  while (evaluations < o.iterations) {
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::sort(order.begin(), order.end(),
              [&](std::size_t p, std::size_t q) { return cost[p] < cost[q]; });
    const std::size_t worst = order.back();
    const std::size_t second = order[order.size() - 2];
    const std::size_t lowest = order.front();
    Eigen::VectorXd centroid = Eigen::VectorXd::Zero(n);
    for (std::size_t i = 0; i + 1 < order.size(); ++i) centroid += simplex[order[i]];
    centroid /= n;
    const Eigen::VectorXd xr = centroid + (centroid - simplex[worst]);
    const double fr = detail::penalised<N>(xr, k, o);
    ++evaluations;
    if (fr < cost[lowest]) {
      const Eigen::VectorXd xe = centroid + 2 * (centroid - simplex[worst]);
      const double fe = detail::penalised<N>(xe, k, o);
      ++evaluations;
      if (fe < fr) {
        simplex[worst] = xe;
        cost[worst] = fe;
      } else {
        simplex[worst] = xr;
        cost[worst] = fr;
      }
    } else if (fr < cost[second]) {
      simplex[worst] = xr;
      cost[worst] = fr;
    } else {
      const bool outside = fr < cost[worst];
      const Eigen::VectorXd xc =
          outside ? Eigen::VectorXd(centroid + 0.5 * (xr - centroid))
                  : Eigen::VectorXd(centroid + 0.5 * (simplex[worst] - centroid));
      const double fc = detail::penalised<N>(xc, k, o);
      ++evaluations;
      if (fc < (outside ? fr : cost[worst])) {
        simplex[worst] = xc;
        cost[worst] = fc;
      } else {
        for (std::size_t i = 0; i < simplex.size(); ++i) {
          if (i == lowest) continue;
          simplex[i] = simplex[lowest] + 0.5 * (simplex[i] - simplex[lowest]);
          cost[i] = detail::penalised<N>(simplex[i], k, o);
          ++evaluations;
        }
      }
    }
  }
  const std::size_t arg =
      static_cast<std::size_t>(std::min_element(cost.begin(), cost.end()) - cost.begin());
  return evaluate_excitation<N>(detail::unpack(simplex[arg], o), k, o);
}

/// The options a user chooses, checked: harmonics in [1, 20], base_frequency [Hz] in
/// [0.01, 2] (periods of 0.5 to 100 s). The limits (range, speed, torque) are the caller's.
template <int N>
Error validate(const JointExcitationOptions<N>& o) noexcept {
  if (Error e = exoleg::detail::check_range("harmonics", o.harmonics, 1.0, 20.0, "")) return e;
  return exoleg::detail::check_range("base_frequency", o.base_frequency, 0.01, 2.0, "Hz");
}

/// Rows per second of a sampled excitation (the `mirror:` reference file of `exoleg excite`).
inline constexpr double kExcitationRate = 200;  ///< [Hz]

/// An excitation trajectory's angles at t_i = i / rate, i = 0 ... round(duration rate).
template <int N>
struct JointExcitationSamples {
  std::vector<double> t;                     ///< [s]
  std::vector<JointVector<double, N>> q;     ///< theta1 ... thetaN [rad]
};
/// The 2-link samples.
using ExcitationSamples = JointExcitationSamples<2>;

/// Samples `tr` for `duration` [s], allowed [1, 3600], at kExcitationRate.
template <int N>
Result<JointExcitationSamples<N>> try_sample_excitation(const JointFourierTrajectory<N>& tr,
                                                        double duration) {
  if (Error e = exoleg::detail::check_range("duration", duration, 1.0, 3600.0, "s")) return e;
  JointExcitationSamples<N> s;
  const long n = std::lround(duration * kExcitationRate);
  s.t.reserve(static_cast<std::size_t>(n + 1));
  s.q.reserve(static_cast<std::size_t>(n + 1));
  JointVector<double, N> q, qd, qdd;
  for (long i = 0; i <= n; ++i) {
    const double t = static_cast<double>(i) / kExcitationRate;
    tr.evaluate(t, q, qd, qdd);
    s.t.push_back(t);
    s.q.push_back(q);
  }
  return s;
}

}  // namespace exoleg::ident
