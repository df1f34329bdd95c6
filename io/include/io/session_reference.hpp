// exoleg io: the therapy reference a session tracks, from its specification (`exoleg control
// --reference`, Python's exoleg.control(reference=...): sine, minjerk, or mirroring a recorded
// master from a CSV file, read by the one CSV reader): the text is parsed here, the reference
// built by the library (control/simulate_session.hpp: sine_reference(),
// minimum_jerk_reference(), mirror_reference()).
#pragma once

#include <functional>
#include <string>

#include "exoleg/control/simulate_session.hpp"

namespace exoleg::io {

/// A recorded master trajectory, linearly interpolated (the library's type).
using Recording = control::RecordedMotion;

/// The reference of a session (the library's SessionReference) and its text for the summary.
struct ReferenceSource {
  std::string description;  ///< the specification as given ("sine" when empty)
  control::SessionReference reference;
};

/// Parses a reference specification (empty: the default sine); throws InputError naming
/// `option` (the CLI's --reference, Python's reference), the kind and the key.
ReferenceSource parse_reference(const std::string& spec,
                                const std::string& option = "--reference");

/// The reference of a 3-link session (the library's SessionReference3) and its text.
struct ReferenceSource3 {
  std::string description;  ///< the specification as given ("gait" when empty)
  control::SessionReference3 reference;
};

/// Parses the reference of a 3-link session: gait[:period=S] (the default; period in
/// [kGaitMinPeriod, kGaitMaxPeriod] s, default kGaitDefaultPeriod) or
/// mirror:FILE.csv[,cutoff=2,hip-scale=1,knee-scale=1,ankle-scale=1] (parse_recording3; the
/// scales about the standing rest). Throws InputError naming `option`, the kind and the key.
ReferenceSource3 parse_reference3(const std::string& spec,
                                  const std::string& option = "--reference");

/// A recorded 3-link master trajectory (the library's type).
using Recording3 = control::RecordedMotion3;
/// Reads the recording of a 3-link `mirror:FILE`: the file, or (fuzzing, tests) text in memory.
using RecordingReader3 = std::function<Recording3(const std::string& file)>;
/// parse_reference3 with the mirror's file read by `read`.
ReferenceSource3 parse_reference3(const std::string& spec, const RecordingReader3& read,
                                  const std::string& option = "--reference");

/// The 3-link mirror's CSV: a header naming t and theta1,theta2,theta3 [s, rad] or
/// hip_flexion_deg,knee_flexion_deg,ankle_dorsiflexion_deg (clinical.hpp's angles); at least 2
/// rows, t strictly increasing, every number finite. Throws InputError ("--reference mirror:
/// ...").
Recording3 parse_recording3(const std::string& text, const std::string& path,
                            const std::string& option = "--reference");

/// Reads the recording of `mirror:FILE`: read_recording, or (fuzzing, tests) text in memory.
using RecordingReader = std::function<Recording(const std::string& file)>;
/// parse_reference with the mirror's file read by `read`.
ReferenceSource parse_reference(const std::string& spec, const RecordingReader& read,
                                const std::string& option = "--reference");

/// The mirror's CSV (header naming t and theta1,theta2 [s, rad] or knee_flexion_deg,
/// ankle_dorsiflexion_deg; at least 2 rows, t strictly increasing, every number finite) from
/// its text; `path` names it in the messages. Throws InputError ("--reference mirror: ...").
Recording parse_recording(const std::string& text, const std::string& path,
                          const std::string& option = "--reference");

/// parse_recording of the file (io/bounded_read.hpp: a regular file of at most 64 MB).
Recording read_recording(const std::string& path, const std::string& option = "--reference");

}  // namespace exoleg::io
