// exoleg io: trajectories as CSV (SI units, radians), the format of `simulate` and of
// every data file `reproduce` writes (the readers: io/csv_reader.hpp).
#pragma once

#include <ostream>
#include <string>

#include "exoleg/ident/excitation.hpp"
#include "exoleg/sim/simulate.hpp"

namespace exoleg::io {

/// The CSV header of a trajectory.
inline constexpr const char* kTrajectoryHeader = "t,theta1,omega1,theta2,omega2,tau1,tau2,energy";

/// One CSV row per output time (no header).
void write_trajectory_csv(std::ostream& out, const Trajectory<double>& tr);

/// The header line and the rows of one or more trajectories, one after the other.
std::string trajectory_csv(const Trajectory<double>& tr);

/// The `mirror:` reference CSV of an excitation (`exoleg excite`): the header t,theta1,theta2
/// and one row per sample, t [s] to 6 significant digits, the angles [rad] to 10.
std::string excitation_csv(const ident::ExcitationSamples& s);

}  // namespace exoleg::io
