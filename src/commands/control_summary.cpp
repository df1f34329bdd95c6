#include "commands/control_summary.hpp"

#include <cstdio>
#include <iomanip>
#include <sstream>

namespace exoleg::cli {

using control::Fault;

/// What the supervisor outputs after a fault (control/safety.hpp, SafetySupervisor::
/// safe_torque): zero, or the damping torque -D qd saturated at the torque limit.
template <int N>
std::string safe_output_text(const control::SafetyLimits<double, N>& safety) {
  if (safety.safe_damping.isZero()) return "zero torque from then on";
  std::ostringstream o;
  o << std::setprecision(4) << "from then on the damping torque -D qd with D = ";
  for (int i = 0; i < N; ++i) o << (i == 0 ? "" : ", ") << safety.safe_damping(i);
  o << " N m s/rad, saturated at the torque limit";
  return o.str();
}

namespace {
/// "knee 1.2 deg, ankle 3.4 deg": each joint's name, value and unit.
template <int N>
std::string per_joint(const Eigen::Matrix<double, N, 1>& v, const char* unit) {
  static const char* const names2[] = {"knee", "ankle"};
  static const char* const names3[] = {"hip", "knee", "ankle"};
  std::ostringstream o;
  o << std::setprecision(4);
  for (int i = 0; i < N; ++i) {
    o << (i == 0 ? "" : ", ") << (N == 2 ? names2[i] : names3[i]) << " " << v(i) << " " << unit;
  }
  return o.str();
}
}  // namespace

template <int N>
std::string summary_text(const control::SessionSummaryOf<N>& s, const std::string& what,
                         double rate, double t_end, const std::string& plant) {
  const control::SafetyLimits<double, N>& safety = s.safety;
  const Eigen::Matrix<double, N, 1> rms_deg = s.rms_tracking_error() * (180.0 / kPi);
  std::ostringstream sum;
  sum << std::setprecision(4);
  sum << "exoleg control: " << what << ", " << rate << " Hz for " << t_end << " s (plant: " << plant
      << ", zero-order hold)\n";
  sum << "  RMS tracking error: " << per_joint<N>(rms_deg, "deg")
      << (s.fault != Fault::none ? " (before the fault)" : "") << "\n";
  if (N == 3 && s.settled_rows > 0) {
    const Eigen::Matrix<double, N, 1> settled = s.rms_tracking_error_settled() * (180.0 / kPi);
    sum << "  RMS tracking error after the first period (" << s.period
        << " s): " << per_joint<N>(settled, "deg") << "\n";
  }
  std::ostringstream limits;
  limits << std::setprecision(4);
  for (int i = 0; i < N; ++i) limits << (i == 0 ? "" : ", ") << safety.torque_limit(i);
  sum << "  peak torque: " << per_joint<N>(s.peak_torque, "N m") << " (limit " << limits.str()
      << "); saturated ticks " << s.saturated_ticks << "; clipped reference ticks "
      << s.clipped_ticks << "\n";
  if (N == 3) sum << "  RMS torque: " << per_joint<N>(s.rms_torque(), "N m") << "\n";
  if (s.fault == Fault::none) {
    sum << "  faults: none\n";
  } else {
    sum << "  fault: " << static_cast<int>(s.fault) << " " << control::fault_name(s.fault)
        << " latched at t = " << s.fault_time << " s (" << safe_output_text(safety) << ")\n";
  }
  return sum.str();
}

template std::string summary_text<2>(const control::SessionSummaryOf<2>&, const std::string&,
                                     double, double, const std::string&);
template std::string summary_text<3>(const control::SessionSummaryOf<3>&, const std::string&,
                                     double, double, const std::string&);

}  // namespace exoleg::cli
