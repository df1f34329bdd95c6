// exoleg io: the one way the tool reads a file — only a regular file, and only up to a
// documented size (docs/inputs.md), so that a device (/dev/zero), a FIFO, a directory or a
// multi-gigabyte file given by mistake is one clear error, never a hang.
#pragma once

#include <cstddef>
#include <string>

#include "io/error.hpp"

namespace exoleg::io {

/// The largest input file the tool reads [bytes]: 64 MB (a 1 kHz recording of an hour is about
/// 130 MB as CSV; a therapy reference or an identification log of minutes is well below).
inline constexpr std::size_t kMaxInputFileBytes = std::size_t{64} << 20;

/// The whole content of the regular file `path`, at most `limit` bytes. Opens without blocking
/// (a FIFO with no writer is refused, not waited on), then checks the open file (fstat: no
/// race between a check and the read). Throws InputError (exit 2), one line that starts with
/// `what` (e.g. "--reference mirror"): "'PATH' is not a regular file (a directory | a character
/// device | a FIFO | ...)", "'PATH' is larger than N MB", "cannot open 'PATH': REASON".
std::string read_text_file(const std::string& path, const std::string& what,
                           std::size_t limit = kMaxInputFileBytes);

/// What a file of this st_mode is, in words ("a directory", "a FIFO", ...).
const char* file_kind(unsigned mode) noexcept;

/// `bytes` as the message states a limit ("64 MB", "512 kB", "100 bytes").
std::string size_in_words(std::size_t bytes);

}  // namespace exoleg::io
