// exoleg control: the simulated patient of a session (--patient) and what a cooperative
// session reports (docs/control.md, "Patient-cooperative control").
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "exoleg/control/simulate_session.hpp"

namespace exoleg::cli {

/// The help text of --patient.
extern const char* const kPatientHelp;

/// Parses effort=F[,delay=S][,spasticity=K][,threshold=V][,passive=on|off][,fatigue=F2@T]
/// (strict: every key once, numbers finite and in range); throws UsageError naming --patient.
/// \param[in] dt the controller period [s], which bounds the delay line
control::PatientOptions<double> parse_patient(const std::string& spec, double dt);

/// One line describing the patient, for the summary.
std::string patient_description(const control::PatientOptions<double>& p);

/// The 3-link session's patient of a --patient specification (parse_patient): its effort,
/// delay, spasticity, fatigue and passive flag, with the three joints' default stiffness and
/// damping (patient.hpp).
control::PatientOptions<double, 3> patient3_of(const control::PatientOptions<double>& p);

/// The summary lines of a session's cooperative measures (RMS torques, work share, first and
/// last repetition), N = 2 or 3 joints.
template <int N>
std::string cooperative_text(const control::SessionSummaryOf<N>& r);

/// A session's cooperative measures as JSON (SI units; errors also in degrees).
template <int N>
nlohmann::json cooperative_json(const control::SessionSummaryOf<N>& r);

}  // namespace exoleg::cli
