// exoleg identify: the log CSV of --input, parsed from its text (commands/identify_log.cpp), and
// the library's log errors (exoleg/ident/log_identification.hpp) as one line. Separate from
// commands/identify.cpp so that the fuzzer (fuzz/fuzz_ident_log.cpp) reaches the reader.
#pragma once

#include <string>
#include <vector>

#include "common/cli.hpp"
#include "exoleg/ident/log_identification.hpp"

namespace exoleg::cli {

/// Largest number of rows of a log (a 1 kHz log of about 14 hours).
inline constexpr std::size_t kMaxLogRows = 50000000;

/// A parsed log: the samples and the line of the file each came from (1: the header).
struct LogFile {
  ident::SessionLog log;
  std::vector<long> line;
};

/// The log's content as a SessionLog with its lines: a header naming t, theta1, theta2, tau1, tau2
/// [s, rad, N m] (any order, other columns ignored; omega1, omega2 [rad/s] used when both exist),
/// then one row per sample, every used field a finite number (blank lines skipped). `path` names
/// the log in the messages. Throws UsageError starting with "--input: " that names the missing
/// column or the line and column of the bad field ("--input: PATH:N: column theta1: ...",
/// io/csv_reader.hpp).
/// Does not check time order or sampling: ident::validate does (describe_log_error).
LogFile parse_log(const std::string& text, const std::string& path);

/// A library Error about the log (ident::validate, ident::identify_log) as one line starting
/// with "--input: " (or "--cutoff: " for the cut-off), naming the line of `file` where there is
/// one as the CSV reader does ("--input: PATH:N: t must increase"; a bad_row Error's index is
/// the sample's).
std::string describe_log_error(const Error& e, const LogFile& file, const std::string& path);

}  // namespace exoleg::cli
