// exoleg CLI: the one way the tool writes a file — the whole content through a temporary file
// in the same directory and a rename, so that a failure never leaves a partial file.
#pragma once

#include <string>

namespace exoleg::cli {

/// Writes `content` to `path` atomically (temporary file next to it, then rename(2)); on any
/// failure the temporary file is removed, `path` is left as it was, and RunFailure (exit 3)
/// names `option` (e.g. "--output") and the system's reason.
void write_file_atomically(const std::string& path, const std::string& content,
                           const std::string& option = "");

}  // namespace exoleg::cli
