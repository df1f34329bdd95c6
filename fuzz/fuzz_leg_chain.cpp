// Harness: the 3-link leg (exoleg/model/chain.hpp: try_make_leg_chain3, for double and float)
// with arbitrary doubles for the subject and every ThreeLinkOptions field (three exoskeleton
// masses, three frictions, gravity, three torque limits), and an arbitrary 6-entry state and
// 3-entry torque: the lists that gained a length with --links 3. Contract: rejected -> an
// Error of code not_finite or out_of_range whose field the CLI names as an option (the per-joint
// lists by their entry: cli::describe, "--friction (b3)", "--torque-limit (hip)"), with the
// rejected value outside its allowed range; accepted -> a chain that validate() accepts, a
// positive definite mass matrix, and finite forward and inverse dynamics (dynamics/chain.hpp)
// that undo each other.
#include <cmath>
#include <string>

#include "common/cli.hpp"
#include "exoleg/exoleg.hpp"
#include "harness.hpp"

namespace {

template <class Scalar>
void check_leg_chain(const double (&v)[12], const double (&state)[9]) {
  using namespace exoleg;
  const Subject<Scalar> s{static_cast<Scalar>(v[0]), static_cast<Scalar>(v[1])};
  ThreeLinkOptions<Scalar> o;
  o.exo_mass_thigh = static_cast<Scalar>(v[2]);
  o.exo_mass_shank = static_cast<Scalar>(v[3]);
  o.exo_mass_foot = static_cast<Scalar>(v[4]);
  for (int i = 0; i < 3; ++i) {
    o.friction(i) = static_cast<Scalar>(v[5 + i]);
    o.torque_limit(i) = static_cast<Scalar>(v[9 + i]);
  }
  o.gravity = static_cast<Scalar>(v[8]);
  const Result<LegChain<Scalar, 3>> r = try_make_leg_chain3(s, o);
  const std::string what = "h=" + std::to_string(v[0]) + " m=" + std::to_string(v[1]);
  if (!r.ok()) {
    const Error& e = r.error();
    EXOLEG_FUZZ_CHECK(e.field != nullptr, what);
    const std::string field = e.field;
    const std::string message = cli::describe(e);
    EXOLEG_FUZZ_CHECK(message.rfind("--", 0) == 0, field + ": " + message);
    if (field == "friction" || field == "torque_limit") {
      EXOLEG_FUZZ_CHECK(e.index_kind == IndexKind::element && e.index >= 0 && e.index < 3,
                        field);
      EXOLEG_FUZZ_CHECK(message.find(" (") != std::string::npos, message);
    }
    EXOLEG_FUZZ_CHECK(e.code == Errc::not_finite || e.code == Errc::out_of_range, field);
    if (e.code == Errc::out_of_range) {
      EXOLEG_FUZZ_CHECK(e.value < e.min || e.value > e.max, field);
    } else {
      EXOLEG_FUZZ_CHECK(!std::isfinite(e.value), field);
    }
    return;
  }
  const LegChain<Scalar, 3>& c = r.value();
  EXOLEG_FUZZ_CHECK(!validate(c), what + ": " + to_string(validate(c)));
  auto fold = [](double x, double bound) {
    return std::isfinite(x) ? std::remainder(x, 2 * bound) : 0.0;
  };
  JointVector<Scalar, 3> q, qd, tau;
  for (int i = 0; i < 3; ++i) {
    q(i) = static_cast<Scalar>(fold(state[2 * i], kPi));
    qd(i) = static_cast<Scalar>(fold(state[2 * i + 1], 20));
    tau(i) = static_cast<Scalar>(fold(state[6 + i], 1) * v[9 + i]);
  }
  const JointMatrix<Scalar, 3> M = mass_matrix(c, q);
  EXOLEG_FUZZ_CHECK(M.allFinite() && M(0, 0) > 0 && M.determinant() > 0, what);
  const JointVector<Scalar, 3> qdd = forward_dynamics(c, q, qd, tau);
  EXOLEG_FUZZ_CHECK(qdd.allFinite(), what);
  const JointVector<Scalar, 3> back = inverse_dynamics(c, q, qd, qdd);
  // tau back to M's rounding: |M| |qdd| plus the bias's size, times the precision. The
  // velocity terms' size is |M| |qd|^2, not |c|: c cancels (to 0 at theta2 = theta3 = 0 with the
  // hip alone moving) while its terms, summed in another order by each algorithm, do not.
  const double scale = 1 + static_cast<double>(tau.cwiseAbs().maxCoeff()) +
                       static_cast<double>(M.norm() * (qdd.norm() + qd.squaredNorm())) +
                       static_cast<double>(gravity(c, q).norm() + coriolis(c, q, qd).norm());
  const double tol = (sizeof(Scalar) == 4 ? 1e-3 : 1e-9) * scale;
  EXOLEG_FUZZ_CHECK(static_cast<double>((back - tau).cwiseAbs().maxCoeff()) <= tol, what);
  EXOLEG_FUZZ_CHECK(std::isfinite(static_cast<double>(total_energy(c, q, qd))), what);
}

}  // namespace

EXOLEG_FUZZ_TARGET(leg_chain) {
  exoleg::fuzz::Input in(data, size);
  // The subject and options, each near its allowed range or any double (Input::value).
  const double ranges[12][2] = {{0.5, 2.5}, {5, 300}, {0, 20},  {0, 20},  {0, 20},  {0, 100},
                                {0, 100},   {0, 100}, {0, 30},  {0, 500}, {0, 500}, {0, 500}};
  double v[12];
  double state[9];
  for (int i = 0; i < 12; ++i) v[i] = in.value(ranges[i][0], ranges[i][1]);
  for (double& x : state) x = in.raw_double();
  check_leg_chain<double>(v, state);
  check_leg_chain<float>(v, state);
  return 0;
}
