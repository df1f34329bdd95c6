#include "commands/control_summary.hpp"

#include <algorithm>
#include <cstdio>
#include <iomanip>
#include <sstream>

namespace exoleg::cli {

using control::Fault;

void record(double t, const State<double>& x, const control::TickResult<double>& r, Summary& s,
            std::string& csv) {
  char line[512];
  const int n =
      std::snprintf(line, sizeof line, "%.6f,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%d,%d\n", t,
                    x(0), x(1), x(2), x(3), r.ref.q(0), r.ref.q(1), r.torque(0), r.torque(1),
                    r.clipped != 0 ? 1 : 0, static_cast<int>(r.fault));
  csv.append(line, static_cast<std::size_t>(n));
  if (r.fault == Fault::none) {
    s.sum_sq += (r.ref.q - angles(x)).cwiseAbs2();
    ++s.samples;
  } else if (s.fault == Fault::none) {
    s.fault = r.fault;
    s.fault_time = t;
  }
  s.peak_torque = s.peak_torque.cwiseMax(r.torque.cwiseAbs());
  s.clipped_ticks += r.clipped != 0 ? 1 : 0;
  s.saturated_ticks += r.command.is_saturated() ? 1 : 0;
}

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

std::string summary_text(const Summary& s, const std::string& what, double rate, double t_end,
                         const std::string& plant, const control::SafetyLimits<double>& safety) {
  const Eigen::Vector2d rms =
      (s.sum_sq / static_cast<double>(std::max<long>(s.samples, 1))).cwiseSqrt();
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
