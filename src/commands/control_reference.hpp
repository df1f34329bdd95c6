// exoleg control: the therapy reference a session tracks, from its --reference specification
// (sine, minjerk, or mirroring a recorded master from a CSV file): the text is parsed here,
// the reference built by the library (control/simulate_session.hpp: sine_reference(),
// minimum_jerk_reference(), mirror_reference()).
#pragma once

#include <functional>
#include <string>

#include "common/cli.hpp"
#include "exoleg/control/simulate_session.hpp"

namespace exoleg::cli {

/// The help text of --reference: the kinds, their keys and defaults.
extern const char* const kReferenceHelp;

/// A recorded master trajectory, linearly interpolated (the library's type).
using Recording = control::RecordedMotion;

/// The reference of a session (the library's SessionReference) and its text for the summary.
struct ReferenceSource {
  std::string description;  ///< the specification as given ("sine" when empty)
  control::SessionReference reference;
};

/// Parses a --reference specification (empty: the default sine); throws UsageError naming
/// --reference, the kind and the key.
ReferenceSource parse_reference(const std::string& spec);

/// Reads the recording of `mirror:FILE`: read_recording, or (fuzzing, tests) text in memory.
using RecordingReader = std::function<Recording(const std::string& file)>;
/// parse_reference with the mirror's file read by `read`.
ReferenceSource parse_reference(const std::string& spec, const RecordingReader& read);

/// The mirror's CSV (header naming t and theta1,theta2 [s, rad] or knee_flexion_deg,
/// ankle_dorsiflexion_deg; at least 2 rows, t strictly increasing, every number finite) from
/// its text; `path` names it in the messages. Throws UsageError ("--reference mirror: ...").
Recording parse_recording(const std::string& text, const std::string& path);

/// parse_recording of the file (io/bounded_read.hpp: a regular file of at most 64 MB).
Recording read_recording(const std::string& path);

}  // namespace exoleg::cli
