// exoleg: the "real leg" of a sampled closed loop — a plant that advances the leg over one
// controller period with the torque held (zero-order hold, as on the motor board).
//
// A plant is any type with
//   State<Scalar> advance(const State<Scalar>& x, const Vector2<Scalar>& tau,
//                         const Scalar& t, const Scalar& dt) const
// returning the state at t + dt (a non-finite state when it cannot: run_closed_loop,
// control/closed_loop.hpp, stops there). Two plants ship: Rk4Plant (this file: fixed RK4
// sub-steps, allocation-free and noexcept, float or double, the firmware's) and CvodePlant
// (sim/cvode.hpp: adaptive BDF, double, desktop only).
#pragma once

#include "exoleg/dynamics/chain.hpp"
#include "exoleg/dynamics/dynamics.hpp"
#include "exoleg/sim/rk4.hpp"

namespace exoleg {

/// The real leg integrated by fixed-step RK4 (Hairer, Norsett, Wanner, sec. II.1) with
/// `substeps` steps per controller period and the torque held (zero-order hold).
/// N joints: the 2-link LegModel, or the 3-link LegChain (its closed form, dynamics/chain.hpp).
template <class Scalar, int N = 2>
struct Rk4Plant {
  LegOf<Scalar, N> model;  ///< the *real* leg (may differ from the controller's model)
  int substeps = 10;       ///< RK4 steps per controller sample (>= 1)

  /// \param[in] x state at t [rad, rad/s]; tau torque held over the period [N m];
  /// \param[in] t start of the period [s]; dt its length [s]. \return the state at t + dt
  JointState<Scalar, N> advance(const JointState<Scalar, N>& x, const JointVector<Scalar, N>& tau,
                                const Scalar& t, const Scalar& dt) const noexcept {
    using StateN = JointState<Scalar, N>;
    using VectorN = JointVector<Scalar, N>;
    const int n = substeps < 1 ? 1 : substeps;
    if constexpr (N == 2) {
      const LegModel<Scalar>& m = model;
      auto f = [&m](const Scalar&, const StateN& s, const VectorN& u) noexcept {
        return state_derivative(m, s, u);
      };
      return rk4_integrate(f, t, x, tau, Scalar(dt / Scalar(n)), n);
    } else {
      const LegCoefficientsOf<Scalar, N> k = coefficients(model);
      auto f = [&k](const Scalar&, const StateN& s, const VectorN& u) noexcept {
        return state_derivative(k, s, u);
      };
      return rk4_integrate(f, t, x, tau, Scalar(dt / Scalar(n)), n);
    }
  }
};

}  // namespace exoleg
