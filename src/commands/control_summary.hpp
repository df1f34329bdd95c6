// exoleg control: how a session's report is written — one CSV row per tick, and the summary on
// stderr (tracking error, peak torque, saturation, the latched fault and what the supervisor
// outputs after it); the numbers are the library's (control::SessionSummary).
#pragma once

#include <string>

#include "exoleg/control/simulate_session.hpp"

namespace exoleg::cli {

// The session's CSV rows are the io target's (io/csv.hpp: session_csv_header, append_csv_row).

/// What the supervisor outputs after a fault, as the summary says it (N joints).
template <int N>
std::string safe_output_text(const control::SafetyLimits<double, N>& safety);

/// The summary: `what` (controller and reference), the rate [Hz], length [s], the plant, and
/// the session's summary (torque limits and the safe output from its `safety`); for the 2- and
/// the 3-link leg (N = 2, 3: the 3-link one adds the RMS error after the first stride and the
/// RMS torques).
template <int N>
std::string summary_text(const control::SessionSummaryOf<N>& s, const std::string& what,
                         double rate, double t_end, const std::string& plant);

}  // namespace exoleg::cli
