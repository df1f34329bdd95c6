// exoleg io: trajectories as CSV (SI units, radians), the format of `simulate` and of
// every data file `reproduce` writes (the readers: io/csv_reader.hpp).
#pragma once

#include <ostream>
#include <string>

#include "exoleg/control/simulate_session.hpp"
#include "exoleg/ident/excitation.hpp"
#include "exoleg/sim/simulate.hpp"

namespace exoleg::io {

/// The CSV header of a trajectory.
inline constexpr const char* kTrajectoryHeader = "t,theta1,omega1,theta2,omega2,tau1,tau2,energy";

/// The CSV header of a trajectory of `joints` joints (2 or 3), without the newline:
/// t,theta1,omega1,...,thetaN,omegaN,tau1,...,tauN,energy (kTrajectoryHeader for 2).
std::string trajectory_header(int joints);

/// One CSV row per output time (no header): t [s] to 10 significant digits, the state to 15,
/// the torques to 10, the energy to 15; for the 2-link leg and the 3-link one.
void write_trajectory_csv(std::ostream& out, const Trajectory<double>& tr);
void write_trajectory_csv(std::ostream& out, const Trajectory<double, 3>& tr);

/// The header line and the rows of a trajectory.
std::string trajectory_csv(const Trajectory<double>& tr);
std::string trajectory_csv(const Trajectory<double, 3>& tr);

/// The `mirror:` reference CSV of an excitation (`exoleg excite`): the header t,theta1,theta2
/// and one row per sample, t [s] to 6 significant digits, the angles [rad] to 10.
std::string excitation_csv(const ident::ExcitationSamples& s);
/// The 3-link excitation's `mirror:` CSV (`exoleg excite --links 3`): t,theta1,theta2,theta3.
std::string excitation_csv(const ident::JointExcitationSamples<3>& s);

/// The header line of a session's CSV (`exoleg control`, Python's ControlSession.to_csv):
/// t,theta1,omega1,theta2,omega2,ref_theta1,ref_theta2,tau1,tau2,clipped,fault, then
/// tau_patient1,tau_patient2 when `with_patient`, and the newline.
std::string session_csv_header(bool with_patient);

/// Appends the CSV row of one tick (the columns of session_csv_header) to `csv`: t [s] to the
/// microsecond, the numbers to 9 significant digits, clipped 0/1, fault its code.
void append_csv_row(const control::SessionRow& row, bool with_patient, std::string& csv);

/// The header line of a 3-link session's CSV (`exoleg control --links 3`):
/// t,theta1,omega1,theta2,omega2,theta3,omega3,ref_theta1,ref_theta2,ref_theta3,tau1,tau2,tau3,
/// clipped,fault (with a patient also tau_patient1,tau_patient2,tau_patient3) and the newline.
std::string session_csv_header3(bool with_patient = false);

/// Appends the CSV row of one tick of a 3-link session (session_csv_header3's columns; the
/// formats of append_csv_row).
void append_csv_row(const control::SessionRowOf<3>& row, std::string& csv,
                    bool with_patient = false);

}  // namespace exoleg::io
