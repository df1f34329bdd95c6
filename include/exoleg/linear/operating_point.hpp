// exoleg: where a linearization is taken — at a given state and torque, at the stable static
// equilibrium of a torque, or the paper's approximation at the hanging rest — checked, in one
// place for the CLI's `linearize` and Python's `exoleg.linearize` (docs/control.md).
#pragma once

#include <cmath>

#include "exoleg/core/error.hpp"
#include "exoleg/linear/equilibria.hpp"
#include "exoleg/linear/linearize.hpp"

namespace exoleg {

/// Which operating point: the state and torque given; the stable static equilibrium for a
/// constant torque (linear/equilibria.hpp); or the PAPER-STYLE approximation of eq. 24/31 at
/// the hanging rest (for reproducing the paper only, docs/model.md erratum 5).
enum class OperatingPointKind { state, equilibrium, paper_style };

/// A requested operating point of a leg of N joints (2, or 3: hip, knee, ankle). Plain data;
/// `validate` is part of try_linearize.
template <class Scalar, int N = 2>
struct OperatingPoint {
  OperatingPointKind kind = OperatingPointKind::state;
  /// kind state: the operating state [rad, rad/s, ...] (default: the hanging rest).
  JointState<Scalar, N> state = chain_hanging_rest<Scalar, N>();
  /// kind state: the operating torque; kind equilibrium: the constant torque whose stable
  /// equilibrium is the point [N m].
  JointVector<Scalar, N> torque = JointVector<Scalar, N>::Zero();
  /// kind paper_style: M11 at theta2 = 0 [kg m^2], allowed [1e-6, 1000]; NaN: the model's own
  /// (paper_style_inertia). The paper prints 1.0839 for its test 1.
  Scalar paper_m11 = Scalar(NAN);
};

/// Checks the request's numbers: the state and torque finite (fields "state", "torque"), the
/// paper's M11(0) in range ("paper_m11"). Whether an equilibrium exists is try_linearize's.
template <class Scalar, int N>
Error validate(const OperatingPoint<Scalar, N>& p) noexcept {
  for (int i = 0; i < 2 * N; ++i) {
    if (Error e = detail::check_range("state", p.state(i), -1e300, 1e300, "")) return e;
  }
  for (int i = 0; i < N; ++i) {
    if (Error e = detail::check_range("torque", p.torque(i), -1e300, 1e300, "N m")) return e;
  }
  using std::isnan;
  if (p.kind == OperatingPointKind::paper_style && !isnan(p.paper_m11)) {
    return detail::check_range("paper_m11", p.paper_m11, 1e-6, 1000.0, "kg m^2");
  }
  return Error{};
}

/// The state-space model at the requested point: linearize (exact, analytic Jacobian of the
/// full model), at try_stable_equilibrium's angles at rest, or paper_style_state_space. Errors:
/// validate's; for kind equilibrium, check_equilibrium_torque's ("knee_torque"/"ankle_torque":
/// beyond the limit torques no static equilibrium exists).
template <int NY = 2, class Scalar>
Result<StateSpace<Scalar, NY>> try_linearize(const LegModel<Scalar>& m,
                                             const OperatingPoint<Scalar>& p) noexcept {
  if (Error e = validate(p)) return e;
  using std::isnan;
  switch (p.kind) {
    case OperatingPointKind::paper_style: {
      PaperStyleInertia<Scalar> inertia = paper_style_inertia(m);
      if (!isnan(p.paper_m11)) inertia.m11_at_zero = p.paper_m11;
      return paper_style_state_space<NY>(coefficients(m), inertia);
    }
    case OperatingPointKind::equilibrium: {
      const Result<Vector2<Scalar>> q = try_stable_equilibrium(m, p.torque);
      if (!q.ok()) return q.error();
      return linearize<NY>(m, make_state<Scalar>(q.value(), Vector2<Scalar>::Zero()), p.torque);
    }
    case OperatingPointKind::state:
      break;
  }
  return linearize<NY>(m, p.state, p.torque);
}

/// The state-space model of the 3-link leg at the requested point: linearize (exact, the
/// AutoDiff Jacobians of chain_jacobians.hpp) at the state, or at try_stable_equilibrium's
/// angles at rest. Errors: validate's; for kind equilibrium, check_equilibrium_torque's
/// ("hip_torque", "knee_torque", "ankle_torque"); Errc::unsupported, field "paper_style", for
/// the paper's approximation (of the 2-link leg only).
template <int NY = 3, class Scalar>
Result<StateSpace<Scalar, NY, 3>> try_linearize(const LegChain<Scalar, 3>& c,
                                                const OperatingPoint<Scalar, 3>& p) noexcept {
  if (Error e = validate(p)) return e;
  switch (p.kind) {
    case OperatingPointKind::paper_style:
      return Error{Errc::unsupported, "paper_style", 0.0, 0.0, 0.0, ""};
    case OperatingPointKind::equilibrium: {
      const Result<JointVector<Scalar, 3>> q = try_stable_equilibrium(c, p.torque);
      if (!q.ok()) return q.error();
      return linearize<NY>(c, make_state(q.value(), JointVector<Scalar, 3>::Zero()), p.torque);
    }
    case OperatingPointKind::state:
      break;
  }
  return linearize<NY>(c, p.state, p.torque);
}

}  // namespace exoleg
