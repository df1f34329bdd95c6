// exoleg io: the two ways a read or a write of the io target fails. The faces turn them into
// their own failure: the CLI's exit status 2 and 3 (its UsageError and RunFailure are these
// types, src/common/cli.hpp), Python's ValueError and RuntimeError.
#pragma once

#include <stdexcept>

namespace exoleg::io {

/// An input rejected as it is (a path that is not a regular file or is too large, a file that
/// is not in its format, an output path that may not be written): the user must change it.
/// The CLI: exit status 2; Python: ValueError. what() is one line that names the option or
/// file (and, for a defect in a file, its line: "FILE:LINE: message", io/csv_reader.hpp).
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A read or a write that failed at run time for a reason of the system (a full disk, a
/// removed directory, a failed rename): the CLI's exit status 3; Python: RuntimeError. what()
/// is one line that names the option or file and the system's reason.
class IoFailure : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace exoleg::io
