// exoleg identify: the library's log errors (exoleg/ident/log_identification.hpp) as one line
// naming the line of the log (read by io/session_log.hpp). Separate from commands/identify.cpp
// so that the fuzzer (fuzz/fuzz_ident_log.cpp) reaches it.
#pragma once

#include <string>
#include <vector>

#include "common/cli.hpp"
#include "exoleg/ident/log_identification.hpp"
#include "io/session_log.hpp"

namespace exoleg::cli {

// The log's reader is the io target's (io/session_log.hpp: parse_log, LogFile), here
// unqualified (common/cli.hpp).

/// A library Error about the log (ident::validate, ident::identify_log) as one line starting
/// with "--input: " (or "--cutoff: " for the cut-off), naming the line of the file where there
/// is one as the CSV reader does ("--input: PATH:N: t must increase"; a bad_row Error's index
/// is the sample's, `lines` the file's line of each sample: LogFile's or LogFile3's `line`).
std::string describe_log_error(const Error& e, const std::vector<long>& lines,
                               const std::string& path);

}  // namespace exoleg::cli
