// exoleg control: what a session reports — one CSV row per tick, and the summary on stderr
// (tracking error, peak torque, saturation, the latched fault and what the supervisor outputs
// after it).
#pragma once

#include <string>

#include "exoleg/control/session.hpp"

namespace exoleg::cli {

/// The sums of a session, tick by tick.
struct Summary {
  Eigen::Vector2d sum_sq = Eigen::Vector2d::Zero();
  long samples = 0;
  Eigen::Vector2d peak_torque = Eigen::Vector2d::Zero();
  long clipped_ticks = 0;
  long saturated_ticks = 0;
  control::Fault fault = control::Fault::none;
  double fault_time = 0;
};

/// Appends the CSV row of one tick (t,theta1,omega1,theta2,omega2,ref_theta1,ref_theta2,
/// tau1,tau2,clipped,fault) to `csv` and adds the tick to `s`.
void record(double t, const State<double>& x, const control::TickResult<double>& r, Summary& s,
            std::string& csv);

/// What the supervisor outputs after a fault, as the summary says it.
std::string safe_output_text(const control::SafetyLimits<double>& safety);

/// The summary: `what` (controller and reference), the rate [Hz], length [s], the plant, and
/// the session's sums; torque limits and the safe output from `safety`.
std::string summary_text(const Summary& s, const std::string& what, double rate, double t_end,
                         const std::string& plant, const control::SafetyLimits<double>& safety);

}  // namespace exoleg::cli
