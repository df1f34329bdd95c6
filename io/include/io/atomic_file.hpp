// exoleg io: the one way the tool writes a file — the whole content through a temporary file
// in the same directory and a rename, so that a failure or an interruption (SIGINT, SIGTERM)
// never leaves a partial file, and never over something that is not a file (docs/inputs.md,
// "Outputs").
#pragma once

#include <cstddef>
#include <functional>
#include <iosfwd>
#include <memory>
#include <string>

#include "io/error.hpp"

namespace exoleg::io {

/// Writes `content` to `path`:
///  - a new path, or an existing regular file (also through symbolic links: the link's target
///    is replaced, the link stays): atomically, a temporary file next to the target, then
///    fsync and rename(2);
///  - an existing character device or FIFO (/dev/null, /dev/stdout on a terminal or pipe):
///    written through, never replaced;
///  - anything else that exists (a directory, a socket, a block device, a dangling link):
///    refused with InputError (exit 2), left as it is.
/// The temporary file is removed on every failure, and by a SIGINT/SIGTERM/SIGHUP handler if
/// the process is interrupted while it exists (the handler then re-raises the signal with its
/// default action; a signal the process ignores stays ignored). Other failures: IoFailure
/// (exit 3) naming `option` (e.g. "--output") and the system's reason; `path` is left as it was.
void write_file_atomically(const std::string& path, const std::string& content,
                           const std::string& option = "");

/// The output of a command that writes to `out` (its standard output) unless given a file:
/// `content` to `out` when `path` is empty, else to `path` by write_file_atomically (failures
/// naming `option`).
void write_output(const std::string& path, const std::string& content, std::ostream& out,
                  const std::string& option = "--output");

/// A file written in pieces as they are computed (the rows of a long `control` session), by
/// the rules of write_file_atomically: for a new path or a regular file, the pieces go to the
/// registered temporary file, and commit() fsyncs and renames it (before commit, and if the
/// object is destroyed without it, e.g. by an exception, the temporary file is removed and
/// `path` is left as it was; SIGINT/SIGTERM/SIGHUP remove it too); a character device or FIFO
/// is written through as the pieces come (a reader of a pipe sees the rows as they are
/// computed); anything else is refused with InputError at construction. Memory: none beyond
/// what the caller buffers.
class StreamedOutput {
 public:
  StreamedOutput(const std::string& path, const std::string& option);
  ~StreamedOutput();
  StreamedOutput(const StreamedOutput&) = delete;
  StreamedOutput& operator=(const StreamedOutput&) = delete;
  /// Writes `n` bytes; throws IoFailure (exit 3) naming the option and the system's reason.
  void write(const char* data, std::size_t n);
  void write(const std::string& s) { write(s.data(), s.size()); }
  /// Makes the file appear whole at `path` (fsync, rename); throws IoFailure on failure.
  void commit();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// A temporary file in the system's temporary directory (TMPDIR, else /tmp) holding `content`
/// for a helper process to read (the checked numbers of an animated run): registered like the
/// temporary outputs (SIGINT/SIGTERM/SIGHUP remove it) and removed with the object. Throws
/// IoFailure naming `option` if it cannot be written.
class ScratchFile {
 public:
  ScratchFile(const std::string& suffix, const std::string& content, const std::string& option);
  ~ScratchFile();
  ScratchFile(const ScratchFile&) = delete;
  ScratchFile& operator=(const ScratchFile&) = delete;
  [[nodiscard]] const std::string& path() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Checks that `path` may be written by write_file_atomically (or by a helper process that
/// writes a temporary file and renames it, e.g. the figures of `reproduce`): it does not exist,
/// or it is a regular file (`write_through` also allows a character device or FIFO). Throws
/// InputError (exit 2) naming `option` otherwise.
void check_output_path(const std::string& path, const std::string& option,
                       bool write_through = true);

/// Registers a child process that writes files of ours (the plot script): an interrupting
/// signal is passed on to it before this process ends, so it can remove its temporary files.
/// 0 unregisters.
void set_output_child(int pid) noexcept;

namespace detail {
/// Test seam: called once the temporary file holds part of the content (nullptr: nothing).
extern void (*after_partial_write)();
}  // namespace detail

/// Checks, before any work, that a file can be written at `path`: its directory exists and is
/// writable, and `path` is not a directory nor anything else write_file_atomically refuses
/// (check_output_path). Throws InputError (exit 2) naming `option`.
void require_writable_output(const std::string& path, const std::string& option);

/// For a file another program writes (e.g. a GIF from matplotlib): calls `produce(tmp)` with a
/// new, empty temporary path next to `path` whose name ends in `suffix` (the writer may choose
/// the format by it, e.g. ".gif"), then renames it to `path`. If `produce` throws, or leaves an
/// empty file, the temporary file is removed (`path` is left as it was) and the error
/// propagates (IoFailure naming `option` for the rename or an empty file). The rules of
/// write_file_atomically apply: a character device or FIFO at `path` is written through (the
/// temporary file is then in the system's temporary directory, and copied), anything else
/// that is not a regular file is refused; SIGINT/SIGTERM/SIGHUP remove the temporary file.
void produce_file_atomically(const std::string& path, const std::string& suffix,
                             const std::function<void(const std::string& tmp)>& produce,
                             const std::string& option = "");

}  // namespace exoleg::io
