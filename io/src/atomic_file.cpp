#include "io/atomic_file.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <climits>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <memory>
#include <ostream>

#include "io/error.hpp"
#include "io/bounded_read.hpp"

namespace exoleg::io {

namespace detail {
void (*after_partial_write)() = nullptr;
}  // namespace detail

namespace {

// --- The temporary files an interrupting signal removes -------------------------------------
// Async-signal-safe: fixed storage, written with the signals blocked, read by the handler
// (unlink, kill and raise are async-signal-safe, POSIX.1-2017 2.4.3).
constexpr int kSlots = 4;
char g_temp[kSlots][PATH_MAX + 1];
volatile sig_atomic_t g_temp_used[kSlots];
volatile sig_atomic_t g_child = 0;
constexpr int kSignals[] = {SIGINT, SIGTERM, SIGHUP};

extern "C" void remove_temporaries_and_reraise(int sig) {
  for (int i = 0; i < kSlots; ++i) {
    if (g_temp_used[i] != 0) ::unlink(g_temp[i]);
  }
  if (g_child > 0) {  // the plot script: it removes its own temporary file, then ends
    const auto child = static_cast<pid_t>(g_child);
    ::kill(child, sig);
    while (::waitpid(child, nullptr, 0) < 0 && errno == EINTR) {
    }
  }
  ::signal(sig, SIG_DFL);
  ::raise(sig);  // delivered when the handler returns: the default action, the usual status
}

/// Installs the handler for each interrupting signal whose disposition is the default, at
/// every temporary file (a signal the process ignores, nohup or a background job, stays
/// ignored; one that somebody else handles keeps its handler).
void install_handlers() {
  for (const int sig : kSignals) {
    struct sigaction old {};
    if (::sigaction(sig, nullptr, &old) != 0 || old.sa_handler != SIG_DFL) continue;
    struct sigaction sa {};
    sa.sa_handler = remove_temporaries_and_reraise;
    sigemptyset(&sa.sa_mask);
    for (const int s : kSignals) sigaddset(&sa.sa_mask, s);
    sa.sa_flags = 0;
    ::sigaction(sig, &sa, nullptr);
  }
}

/// Blocks the interrupting signals for its lifetime (the registry is consistent whenever the
/// handler can run).
struct SignalsBlocked {
  sigset_t old{};
  SignalsBlocked() {
    sigset_t set;
    sigemptyset(&set);
    for (const int s : kSignals) sigaddset(&set, s);
    ::sigprocmask(SIG_BLOCK, &set, &old);
  }
  ~SignalsBlocked() { ::sigprocmask(SIG_SETMASK, &old, nullptr); }
  SignalsBlocked(const SignalsBlocked&) = delete;
  SignalsBlocked& operator=(const SignalsBlocked&) = delete;
};

/// A temporary file next to its target: created, registered, removed unless committed.
class TempFile {
 public:
  /// A temporary file named TARGET.tmp-XXXXXX[SUFFIX] (or, with `in_dir`, in that directory).
  TempFile(const std::string& target, const std::string& who, const std::string& suffix = "",
           const std::string& in_dir = "") {
    install_handlers();
    name_ =
        in_dir.empty() ? target + ".tmp-XXXXXX" + suffix : in_dir + "/exoleg.tmp-XXXXXX" + suffix;
    const SignalsBlocked blocked;
    for (int i = 0; i < kSlots; ++i) {
      if (g_temp_used[i] == 0) {
        slot_ = i;
        break;
      }
    }
    if (slot_ < 0 || name_.size() > PATH_MAX) {
      throw IoFailure(who + "cannot create a file next to '" + target + "': " +
                       (slot_ < 0 ? "too many files open for writing" : "the name is too long"));
    }
    fd_ = ::mkstemps(name_.data(), static_cast<int>(suffix.size()));
    if (fd_ < 0) {
      throw IoFailure(who + "cannot create a file next to '" + target +
                       "': " + std::strerror(errno));
    }
    std::memcpy(g_temp[slot_], name_.c_str(), name_.size() + 1);
    g_temp_used[slot_] = 1;
  }
  ~TempFile() {
    if (fd_ >= 0) ::close(fd_);
    const SignalsBlocked blocked;
    if (!committed_) ::unlink(name_.c_str());
    g_temp_used[slot_] = 0;
  }
  TempFile(const TempFile&) = delete;
  TempFile& operator=(const TempFile&) = delete;

  [[nodiscard]] int fd() const { return fd_; }
  [[nodiscard]] const std::string& name() const { return name_; }
  /// Closes the file; -1 with errno on failure.
  int close() {
    const int rc = ::close(fd_);
    fd_ = -1;
    return rc;
  }
  /// Renames it onto `target`; -1 with errno on failure (the destructor then removes it).
  int rename_to(const std::string& target) {
    const SignalsBlocked blocked;
    const int rc = std::rename(name_.c_str(), target.c_str());
    if (rc == 0) committed_ = true;
    return rc;
  }

 private:
  std::string name_;
  int fd_ = -1;
  int slot_ = -1;
  bool committed_ = false;
};

/// Writes the `size` bytes at `p` to `fd`; false with errno on failure. With `announced`
/// (a partial write of a temporary file), the test seam is called once after the first chunk.
bool write_all(int fd, const char* p, std::size_t size, bool* announced) {
  std::size_t left = size;
  while (left > 0) {
    // Chunks of 1 MB: a signal is handled between them.
    const std::size_t chunk = left < (std::size_t{1} << 20) ? left : (std::size_t{1} << 20);
    const ssize_t n = ::write(fd, p, chunk);
    if (n < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    p += n;
    left -= static_cast<std::size_t>(n);
    if (announced != nullptr && !*announced && detail::after_partial_write != nullptr) {
      *announced = true;
      detail::after_partial_write();
    }
  }
  return true;
}

/// What is at `path`: 0 (nothing), or its stat after following links; `real` the path to
/// replace (the link's target for a link to a regular file).
struct Existing {
  bool exists = false;
  mode_t mode = 0;
  std::string real;
};

Existing examine(const std::string& path, const std::string& who) {
  Existing e;
  e.real = path;
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) {
    const int err = errno;
    struct stat lst {};
    if (err == ENOENT && ::lstat(path.c_str(), &lst) == 0 && S_ISLNK(lst.st_mode)) {
      throw InputError(who + "'" + path + "' is a symbolic link to a missing file; not written");
    }
    if (err != ENOENT) {
      throw IoFailure(who + "cannot write '" + path + "': " + std::strerror(err));
    }
    return e;
  }
  e.exists = true;
  e.mode = st.st_mode;
  struct stat lst {};
  if (S_ISREG(st.st_mode) && ::lstat(path.c_str(), &lst) == 0 && S_ISLNK(lst.st_mode)) {
    const std::unique_ptr<char, decltype(&std::free)> real(::realpath(path.c_str(), nullptr),
                                                           &std::free);
    if (real == nullptr) {
      throw IoFailure(who + "cannot resolve the link '" + path + "': " + std::strerror(errno));
    }
    e.real = real.get();
  }
  return e;
}

void refuse(const std::string& who, const std::string& path, mode_t mode) {
  throw InputError(who + "'" + path + "' exists and is " + file_kind(static_cast<unsigned>(mode)) +
                   ", not a regular file; it is not replaced (allowed: a new path, a regular "
                   "file, a character device or a FIFO)");
}

}  // namespace

void set_output_child(int pid) noexcept {
  install_handlers();
  g_child = pid;
}

void check_output_path(const std::string& path, const std::string& option, bool write_through) {
  const std::string who = option.empty() ? "" : option + ": ";
  const Existing e = examine(path, who);
  if (!e.exists || S_ISREG(e.mode)) return;
  if (write_through && (S_ISCHR(e.mode) || S_ISFIFO(e.mode))) return;
  if (!write_through && (S_ISCHR(e.mode) || S_ISFIFO(e.mode))) {
    throw InputError(who + "'" + path + "' exists and is " +
                     file_kind(static_cast<unsigned>(e.mode)) +
                     ", not a regular file; it is not replaced (allowed here: a new path or a "
                     "regular file)");
  }
  refuse(who, path, e.mode);
}

struct StreamedOutput::Impl {
  std::string path;
  std::string who;
  Existing e;
  int through_fd = -1;            ///< a character device or FIFO, written through
  std::unique_ptr<TempFile> tmp;  ///< else the temporary file next to the target
  bool announced = false;         ///< the test seam was called
  bool committed = false;
  ~Impl() {
    if (through_fd >= 0) ::close(through_fd);
  }
  [[noreturn]] void fail(int err) const {
    throw IoFailure(who + "cannot write '" + path + "': " + std::strerror(err));
  }
};

StreamedOutput::StreamedOutput(const std::string& path, const std::string& option)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.path = path;
  m.who = option.empty() ? "" : option + ": ";
  m.e = examine(path, m.who);
  if (m.e.exists && (S_ISCHR(m.e.mode) || S_ISFIFO(m.e.mode))) {
    // Written through (no O_CREAT: if it vanished since, nothing is created in its place).
    m.through_fd = ::open(path.c_str(), O_WRONLY | O_NOCTTY | O_CLOEXEC);
    if (m.through_fd < 0) {
      throw IoFailure(m.who + "cannot open '" + path + "': " + std::strerror(errno));
    }
    return;
  }
  if (m.e.exists && !S_ISREG(m.e.mode)) refuse(m.who, path, m.e.mode);
  m.tmp = std::make_unique<TempFile>(m.e.real, m.who);
  // mkstemp creates the file 0600; give it the usual permissions of a data file (umask
  // applies: ours is read back and applied, as open(2) would).
  const mode_t mask = ::umask(0);
  ::umask(mask);
  ::fchmod(m.tmp->fd(), static_cast<mode_t>(0666 & ~mask));
}

StreamedOutput::~StreamedOutput() = default;

void StreamedOutput::write(const char* data, std::size_t n) {
  Impl& m = *impl_;
  if (m.committed) throw IoFailure(m.who + "'" + m.path + "' is already complete");
  const int fd = m.tmp != nullptr ? m.tmp->fd() : m.through_fd;
  if (!write_all(fd, data, n, m.tmp != nullptr ? &m.announced : nullptr)) m.fail(errno);
}

void StreamedOutput::commit() {
  Impl& m = *impl_;
  if (m.committed) return;
  m.committed = true;
  if (m.tmp == nullptr) {
    const int fd = m.through_fd;
    m.through_fd = -1;
    if (::close(fd) != 0) m.fail(errno);
    return;
  }
  // The data reach the disk before the name does: after a crash, the old file or the new one.
  if (::fsync(m.tmp->fd()) != 0 && errno != EINVAL && errno != EROFS) m.fail(errno);
  if (m.tmp->close() != 0) m.fail(errno);
  // The target may have changed since examine(): a non-regular file is still never replaced.
  struct stat now {};
  if (::stat(m.e.real.c_str(), &now) == 0 && !S_ISREG(now.st_mode)) {
    refuse(m.who, m.path, now.st_mode);
  }
  if (m.tmp->rename_to(m.e.real) != 0) m.fail(errno);
}

void write_file_atomically(const std::string& path, const std::string& content,
                           const std::string& option) {
  StreamedOutput out(path, option);
  out.write(content);
  out.commit();
}

void write_output(const std::string& path, const std::string& content, std::ostream& out,
                  const std::string& option) {
  if (path.empty()) {
    out << content;
  } else {
    write_file_atomically(path, content, option);
  }
}

struct ScratchFile::Impl {
  std::unique_ptr<TempFile> tmp;
};

ScratchFile::ScratchFile(const std::string& suffix, const std::string& content,
                         const std::string& option)
    : impl_(std::make_unique<Impl>()) {
  const std::string who = option.empty() ? "" : option + ": ";
  const char* env = std::getenv("TMPDIR");
  const std::string dir = env != nullptr && *env != '\0' ? env : "/tmp";
  impl_->tmp = std::make_unique<TempFile>(dir + "/exoleg", who, suffix, dir);
  TempFile& t = *impl_->tmp;
  if (!write_all(t.fd(), content.data(), content.size(), nullptr) || t.close() != 0) {
    throw IoFailure(who + "cannot write the temporary file '" + t.name() +
                     "': " + std::strerror(errno));
  }
}

ScratchFile::~ScratchFile() = default;

const std::string& ScratchFile::path() const { return impl_->tmp->name(); }

void require_writable_output(const std::string& path, const std::string& option) {
  namespace fs = std::filesystem;
  const std::string who = option.empty() ? "" : option + ": ";
  if (path.empty()) throw InputError(who + "the output path is empty");
  std::error_code ec;
  if (fs::is_directory(path, ec)) throw InputError(who + "'" + path + "' is a directory");
  check_output_path(path, option);
  const Existing e = examine(path, who);
  if (e.exists && (S_ISCHR(e.mode) || S_ISFIFO(e.mode))) return;  // written through
  fs::path dir = fs::path(e.real).parent_path();
  if (dir.empty()) dir = ".";
  if (!fs::is_directory(dir, ec)) {
    throw InputError(who + "cannot write '" + path + "': no directory '" + dir.string() + "'");
  }
  if (::access(dir.c_str(), W_OK | X_OK) != 0) {
    throw InputError(who + "cannot write '" + path + "': the directory '" + dir.string() +
                     "' is not writable (" + std::strerror(errno) + ")");
  }
}

void produce_file_atomically(const std::string& path, const std::string& suffix,
                             const std::function<void(const std::string& tmp)>& produce,
                             const std::string& option) {
  const std::string who = option.empty() ? "" : option + ": ";
  const Existing e = examine(path, who);
  const bool through = e.exists && (S_ISCHR(e.mode) || S_ISFIFO(e.mode));
  if (e.exists && !through && !S_ISREG(e.mode)) refuse(who, path, e.mode);
  std::string tmpdir;
  if (through) {
    const char* env = std::getenv("TMPDIR");
    tmpdir = env != nullptr && *env != '\0' ? env : "/tmp";
  }
  TempFile tmp(e.real, who, suffix, tmpdir);
  const mode_t mask = ::umask(0);
  ::umask(mask);
  ::fchmod(tmp.fd(), static_cast<mode_t>(0666 & ~mask));
  tmp.close();
  produce(tmp.name());
  struct stat st {};
  if (::stat(tmp.name().c_str(), &st) != 0 || st.st_size == 0) {
    throw IoFailure(who + "nothing was written to '" + path + "'");
  }
  if (through) {  // copied into the device or FIFO; the temporary file goes with `tmp`
    write_file_atomically(
        path,
        read_text_file(tmp.name(), who + "the produced file", static_cast<std::size_t>(st.st_size)),
        option);
    return;
  }
  struct stat now {};
  if (::stat(e.real.c_str(), &now) == 0 && !S_ISREG(now.st_mode)) refuse(who, path, now.st_mode);
  if (tmp.rename_to(e.real) != 0) {
    throw IoFailure(who + "cannot write '" + path + "': " + std::strerror(errno));
  }
}

}  // namespace exoleg::io
