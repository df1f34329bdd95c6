#include "commands/control_summary.hpp"

#include <cstdio>
#include <iomanip>
#include <sstream>

namespace exoleg::cli {

using control::Fault;

/// What the supervisor outputs after a fault (control/safety.hpp, SafetySupervisor::
/// safe_torque): zero, or the damping torque -D qd saturated at the torque limit.
std::string safe_output_text(const control::SafetyLimits<double>& safety) {
  if (safety.safe_damping.isZero()) return "zero torque from then on";
  std::ostringstream o;
  o << std::setprecision(4)
    << "from then on the damping torque -D qd with D = " << safety.safe_damping(0) << ", "
    << safety.safe_damping(1) << " N m s/rad, saturated at the torque limit";
  return o.str();
}

std::string summary_text(const control::SessionSummary& s, const std::string& what, double rate,
                         double t_end, const std::string& plant) {
  const control::SafetyLimits<double>& safety = s.safety;
  const Eigen::Vector2d rms = s.rms_tracking_error();
  std::ostringstream sum;
  sum << std::setprecision(4);
  sum << "exoleg control: " << what << ", " << rate << " Hz for " << t_end << " s (plant: " << plant
      << ", zero-order hold)\n";
  sum << "  RMS tracking error: knee " << rad_to_deg(rms(0)) << " deg, ankle " << rad_to_deg(rms(1))
      << " deg" << (s.fault != Fault::none ? " (before the fault)" : "") << "\n";
  sum << "  peak torque: knee " << s.peak_torque(0) << " N m, ankle " << s.peak_torque(1)
      << " N m (limit " << safety.torque_limit(0) << ", " << safety.torque_limit(1)
      << "); saturated ticks " << s.saturated_ticks << "; clipped reference ticks "
      << s.clipped_ticks << "\n";
  if (s.fault == Fault::none) {
    sum << "  faults: none\n";
  } else {
    sum << "  fault: " << static_cast<int>(s.fault) << " " << control::fault_name(s.fault)
        << " latched at t = " << s.fault_time << " s (" << safe_output_text(safety) << ")\n";
  }
  return sum.str();
}

}  // namespace exoleg::cli
