#include "io/csv.hpp"

#include <cstdio>
#include <sstream>
#include <string>

namespace exoleg::io {

std::string trajectory_header(int joints) {
  std::string h = "t";
  for (int i = 1; i <= joints; ++i) {
    h += ",theta" + std::to_string(i) + ",omega" + std::to_string(i);
  }
  for (int i = 1; i <= joints; ++i) h += ",tau" + std::to_string(i);
  return h + ",energy";
}

namespace {
template <int N>
void write_rows(std::ostream& out, const Trajectory<double, N>& tr) {
  char buf[64];
  for (std::size_t i = 0; i < tr.size(); ++i) {
    std::string row;
    row.reserve(32 * (3 * N + 2));
    auto add = [&](const char* format, double v) {
      const int n = std::snprintf(buf, sizeof buf, format, v);
      row.append(buf, static_cast<std::size_t>(n));
    };
    add("%.10g", tr.time[i]);
    for (int k = 0; k < 2 * N; ++k) add(",%.15g", tr.state[i](k));
    for (int k = 0; k < N; ++k) add(",%.10g", tr.torque[i](k));
    add(",%.15g\n", tr.energy[i]);
    out << row;
  }
}

template <int N>
std::string csv_of(const Trajectory<double, N>& tr) {
  std::ostringstream csv;
  csv << trajectory_header(N) << "\n";
  write_rows(csv, tr);
  return csv.str();
}
}  // namespace

void write_trajectory_csv(std::ostream& out, const Trajectory<double>& tr) { write_rows(out, tr); }
void write_trajectory_csv(std::ostream& out, const Trajectory<double, 3>& tr) {
  write_rows(out, tr);
}
std::string trajectory_csv(const Trajectory<double>& tr) { return csv_of(tr); }
std::string trajectory_csv(const Trajectory<double, 3>& tr) { return csv_of(tr); }

namespace {
template <int N>
std::string excitation_csv_of(const ident::JointExcitationSamples<N>& s) {
  std::string csv = N == 2 ? "t,theta1,theta2\n" : "t,theta1,theta2,theta3\n";
  csv.reserve(csv.size() + 20 * (N + 1) * s.t.size());
  char buf[64];
  for (std::size_t i = 0; i < s.t.size(); ++i) {
    int n = std::snprintf(buf, sizeof buf, "%.6g", s.t[i]);
    csv.append(buf, static_cast<std::size_t>(n));
    for (int j = 0; j < N; ++j) {
      n = std::snprintf(buf, sizeof buf, ",%.10g", s.q[i](j));
      csv.append(buf, static_cast<std::size_t>(n));
    }
    csv += '\n';
  }
  return csv;
}
}  // namespace

std::string excitation_csv(const ident::ExcitationSamples& s) { return excitation_csv_of(s); }
std::string excitation_csv(const ident::JointExcitationSamples<3>& s) {
  return excitation_csv_of(s);
}

std::string session_csv_header(bool with_patient) {
  std::string h = "t,theta1,omega1,theta2,omega2,ref_theta1,ref_theta2,tau1,tau2,clipped,fault";
  h += with_patient ? ",tau_patient1,tau_patient2\n" : "\n";
  return h;
}

void append_csv_row(const control::SessionRow& row, bool with_patient, std::string& csv) {
  const State<double>& x = row.x;
  const control::TickResult<double>& r = row.tick;
  char line[512];
  int n = std::snprintf(line, sizeof line, "%.6f,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%d,%d",
                        row.t, x(0), x(1), x(2), x(3), r.ref.q(0), r.ref.q(1), r.torque(0),
                        r.torque(1), r.clipped != 0 ? 1 : 0, static_cast<int>(r.fault));
  csv.append(line, static_cast<std::size_t>(n));
  if (with_patient) {
    n = std::snprintf(line, sizeof line, ",%.9g,%.9g", row.patient_torque(0),
                      row.patient_torque(1));
    csv.append(line, static_cast<std::size_t>(n));
  }
  csv.push_back('\n');
}

std::string session_csv_header3(bool with_patient) {
  std::string h =
      "t,theta1,omega1,theta2,omega2,theta3,omega3,ref_theta1,ref_theta2,ref_theta3,tau1,"
      "tau2,tau3,clipped,fault";
  h += with_patient ? ",tau_patient1,tau_patient2,tau_patient3\n" : "\n";
  return h;
}

void append_csv_row(const control::SessionRowOf<3>& row, std::string& csv, bool with_patient) {
  const JointState<double, 3>& x = row.x;
  const control::TickResult<double, 3>& r = row.tick;
  char line[512];
  int n = std::snprintf(
      line, sizeof line, "%.6f,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%d,%d",
      row.t, x(0), x(1), x(2), x(3), x(4), x(5), r.ref.q(0), r.ref.q(1), r.ref.q(2), r.torque(0),
      r.torque(1), r.torque(2), r.clipped != 0 ? 1 : 0, static_cast<int>(r.fault));
  csv.append(line, static_cast<std::size_t>(n));
  if (with_patient) {
    n = std::snprintf(line, sizeof line, ",%.9g,%.9g,%.9g", row.patient_torque(0),
                      row.patient_torque(1), row.patient_torque(2));
    csv.append(line, static_cast<std::size_t>(n));
  }
  csv.push_back('\n');
}

}  // namespace exoleg::io
