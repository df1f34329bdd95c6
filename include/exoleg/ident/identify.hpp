// exoleg: a leg's base parameters from a logged session, with or without the anthropometric
// prior of a subject and Coulomb friction — the one entry point of `exoleg identify` and
// Python's `exoleg.identify` (docs/identification.md).
//
// identify_log<P> (log_identification.hpp) does the work: zero-phase filtering, the cut-off by
// cross-validation, least squares on the regressor of the base parameters (regressor.hpp)
// with the prior of least_squares.hpp (relative_prior). This header chooses P (7 base
// parameters, 9 with fc1, fc2), builds the prior from the subject's model and returns the
// estimate in a size-erased form.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "exoleg/core/error.hpp"
#include "exoleg/dynamics/coefficients.hpp"
#include "exoleg/ident/log_identification.hpp"
#include "exoleg/model/leg_model.hpp"

namespace exoleg::ident {

/// What identify() is asked.
struct IdentifyOptions {
  bool has_prior = false;     ///< use the anthropometric prior of `prior_subject`
  Subject<double> prior_subject{1.75, 70};  ///< [m], [kg]: its model's base parameters (default
                                            ///< ModelOptions) are the prior's mean
  double prior_weight = 10;   ///< W, allowed [0, 1e12]: relative SD 1/sqrt(W); 0: no prior
  bool coulomb = false;       ///< also identify Coulomb friction fc1, fc2 [N m] (P = 9)
  double cutoff_hz = 0;       ///< low-pass cut-off [Hz]; 0: chosen by cross-validation
};

/// Checks the options: prior_weight in [0, 1e12], the prior's subject (validate(Subject)).
inline Error validate(const IdentifyOptions& o) noexcept {
  if (Error e = exoleg::detail::check_range("prior_weight", o.prior_weight, 0.0, 1e12, "")) {
    return e;
  }
  if (o.has_prior) return validate(o.prior_subject);
  return Error{};
}

/// The estimate: P = 7 (k1, k4, k5 [kg m^2], g1, g2 [N m], b1, b2 [N m s/rad]) or 9 (fc1, fc2
/// [N m] too), in kParameterNames' order.
struct Identification {
  Eigen::VectorXd theta;       ///< the estimate
  Eigen::VectorXd std_errors;  ///< sqrt(diag(covariance)), same units
  Eigen::VectorXd prior_mean;  ///< the prior's mean (empty without a prior)
  double condition_number = 0;  ///< of the column-scaled data regressor
  long samples = 0;             ///< samples in the equations
  Vector2<double> rms_residual = Vector2<double>::Zero();  ///< knee, ankle [N m]
  FilteredLog filtered;         ///< the samples used (for predictions and figures)
  /// Number of parameters (7 or 9).
  [[nodiscard]] int parameters() const noexcept { return static_cast<int>(theta.size()); }
  /// The torques [N m] the regressor predicts at filtered sample i with parameters p.
  [[nodiscard]] Vector2<double> predicted(std::size_t i, const Eigen::VectorXd& p) const {
    if (parameters() == kCoulombParameters) {
      const auto Y = regressor<double, 9>(filtered.q[i], filtered.qd[i], filtered.qdd[i]);
      return Y * ParameterVector<double, 9>(p);
    }
    const auto Y = regressor<double, 7>(filtered.q[i], filtered.qd[i], filtered.qdd[i]);
    return Y * ParameterVector<double, 7>(p);
  }
};

namespace detail {
template <int P>
Result<Identification> identify_with(const SessionLog& log, const IdentifyOptions& o) {
  const bool with_prior = o.has_prior && o.prior_weight > 0;
  BaseParameters<double> model{};
  if (with_prior) {
    const Result<LegModel<double>> m = try_make_leg_model(o.prior_subject, ModelOptions<double>{});
    if (!m.ok()) return m.error();
    model = base_parameters(coefficients(m.value()));
  }
  const Prior<double, P> prior = relative_prior<double, P>(model, o.prior_weight);
  LogIdentificationOptions<P> lo;
  lo.cutoff_hz = o.cutoff_hz;
  lo.prior = with_prior ? &prior : nullptr;
  Result<LogIdentification<P>> r = identify_log<P>(log, lo);
  if (!r.ok()) return r.error();
  Identification out;
  const Estimate<double, P>& e = r.value().estimate;
  out.theta = e.theta;
  out.std_errors = e.std_errors;
  if (with_prior) out.prior_mean = prior.mean;
  out.condition_number = e.condition_number;
  out.samples = e.samples;
  out.rms_residual = e.rms_residual;
  out.filtered = std::move(r.value().filtered);
  return out;
}
}  // namespace detail

/// Identifies the leg's base parameters from `log` (identify_log: its errors, e.g. a log too
/// short, not uniformly sampled, without motion; "cutoff" out of range) after validate(o).
inline Result<Identification> identify(const SessionLog& log, const IdentifyOptions& o) {
  if (Error e = validate(o)) return e;
  return o.coulomb ? detail::identify_with<kCoulombParameters>(log, o)
                   : detail::identify_with<kBaseParameters>(log, o);
}

}  // namespace exoleg::ident
