#include "io/csv.hpp"

#include <cstdio>
#include <sstream>

namespace exoleg::io {

void write_trajectory_csv(std::ostream& out, const Trajectory<double>& tr) {
  char buf[512];
  for (std::size_t i = 0; i < tr.size(); ++i) {
    const State<double>& x = tr.state[i];
    const int n = std::snprintf(
        buf, sizeof buf, "%.10g,%.15g,%.15g,%.15g,%.15g,%.10g,%.10g,%.15g\n", tr.time[i], x(0),
        x(1), x(2), x(3), tr.torque[i](0), tr.torque[i](1), tr.energy[i]);
    out.write(buf, n);
  }
}

std::string trajectory_csv(const Trajectory<double>& tr) {
  std::ostringstream csv;
  csv << kTrajectoryHeader << "\n";
  write_trajectory_csv(csv, tr);
  return csv.str();
}

std::string excitation_csv(const ident::ExcitationSamples& s) {
  std::string csv = "t,theta1,theta2\n";
  csv.reserve(csv.size() + 40 * s.t.size());
  char buf[128];
  for (std::size_t i = 0; i < s.t.size(); ++i) {
    const int n =
        std::snprintf(buf, sizeof buf, "%.6g,%.10g,%.10g\n", s.t[i], s.q[i](0), s.q[i](1));
    csv.append(buf, static_cast<std::size_t>(n));
  }
  return csv;
}

}  // namespace exoleg::io
