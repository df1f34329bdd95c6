// exoleg io: the log of a session (the input of `exoleg identify --input` and of Python's
// exoleg.identify(path)), a CSV read by the one CSV reader (io/csv_reader.hpp) into the
// library's ident::SessionLog. The checks of the samples themselves (time order, sampling,
// motion) are the library's (ident::validate).
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "exoleg/ident/log_identification.hpp"

namespace exoleg::io {

/// Largest number of rows of a log (a 1 kHz log of about 14 hours).
inline constexpr std::size_t kMaxLogRows = 50000000;

/// A parsed log of N joints: the samples and the line of the file each came from (1: the
/// header).
template <int N>
struct JointLogFile {
  ident::JointLog<N> log;
  std::vector<long> line;
};
/// A parsed 2-link log.
using LogFile = JointLogFile<2>;
/// A parsed 3-link log.
using LogFile3 = JointLogFile<3>;

/// The log's content as a SessionLog with its lines: a header naming t, theta1, theta2, tau1, tau2
/// [s, rad, N m] (any order, other columns ignored; omega1, omega2 [rad/s] used when both exist),
/// then one row per sample, every used field a finite number (blank lines skipped). `path` names
/// the log in the messages, `option` begins them. Throws InputError "OPTION: ..." that names the
/// missing column or the line and column of the bad field ("--input: PATH:N: column theta1:
/// ...", io/csv_reader.hpp). Does not check time order or sampling: ident::validate does.
LogFile parse_log(const std::string& text, const std::string& path,
                  const std::string& option = "--input");

/// parse_log of a 3-link (hip, knee, ankle) log: the header names t, theta1, theta2, theta3,
/// tau1, tau2, tau3 (omega1, omega2, omega3 used when all three exist): `exoleg simulate
/// --links 3` and `exoleg control --links 3` write it.
LogFile3 parse_log3(const std::string& text, const std::string& path,
                    const std::string& option = "--input");

/// parse_log of the file at `path` (io/bounded_read.hpp: a regular file of at most 64 MB).
LogFile read_session_log(const std::string& path, const std::string& option = "--input");

}  // namespace exoleg::io
