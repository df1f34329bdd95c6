#include "io/bounded_read.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "io/error.hpp"

namespace exoleg::io {

const char* file_kind(unsigned mode) noexcept {
  switch (mode & S_IFMT) {
    case S_IFREG:
      return "a regular file";
    case S_IFDIR:
      return "a directory";
    case S_IFCHR:
      return "a character device";
    case S_IFBLK:
      return "a block device";
    case S_IFIFO:
      return "a FIFO";
    case S_IFSOCK:
      return "a socket";
    case S_IFLNK:
      return "a symbolic link";
    default:
      return "not a file";
  }
}

std::string size_in_words(std::size_t bytes) {
  if (bytes >= (std::size_t{1} << 20) && bytes % (std::size_t{1} << 20) == 0) {
    return std::to_string(bytes >> 20) + " MB";
  }
  if (bytes >= 1024 && bytes % 1024 == 0) return std::to_string(bytes >> 10) + " kB";
  return std::to_string(bytes) + " bytes";
}

namespace {

/// Closes the descriptor on every path out of read_text_file.
struct Fd {
  int fd;
  ~Fd() {
    if (fd >= 0) ::close(fd);
  }
};

std::string too_large(const std::string& path, const std::string& what, std::size_t limit) {
  return what + ": '" + path + "' is larger than " + size_in_words(limit) +
         " (the limit of an input)";
}

/// Opens `path` for reading and checks the open file: a regular file of at most `limit` bytes.
/// Returns the descriptor (the caller owns it) and its size.
int open_checked(const std::string& path, const std::string& what, std::size_t limit,
                 std::size_t& size) {
  const std::string who = what + ": ";
  // O_NONBLOCK: opening a FIFO for reading would otherwise wait for a writer; a regular file
  // reads the same with or without it.
  Fd f{::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_NOCTTY | O_CLOEXEC)};
  if (f.fd < 0) {
    throw InputError(who + "cannot open '" + path + "': " + std::strerror(errno));
  }
  struct stat st {};
  if (::fstat(f.fd, &st) != 0) {
    throw InputError(who + "cannot read '" + path + "': " + std::strerror(errno));
  }
  if (!S_ISREG(st.st_mode)) {
    throw InputError(who + "'" + path + "' is not a regular file (it is " +
                     file_kind(static_cast<unsigned>(st.st_mode)) + ")");
  }
  if (st.st_size < 0 || static_cast<unsigned long long>(st.st_size) > limit) {
    throw InputError(too_large(path, what, limit));
  }
  size = static_cast<std::size_t>(st.st_size);
  const int fd = f.fd;
  f.fd = -1;
  return fd;
}

}  // namespace

std::string read_text_file(const std::string& path, const std::string& what, std::size_t limit) {
  const std::string who = what + ": ";
  std::size_t size = 0;
  const Fd f{open_checked(path, what, limit, size)};
  const std::string too_large_text = too_large(path, what, limit);
  // Read at most limit + 1 bytes: a file that grows while it is read is caught as well.
  std::string text(size, '\0');
  std::size_t got = 0;
  char spill[4096];
  for (;;) {
    char* dst = got < text.size() ? &text[got] : spill;
    const std::size_t room = got < text.size() ? text.size() - got : sizeof spill;
    const ssize_t n = ::read(f.fd, dst, room);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw InputError(who + "cannot read '" + path + "': " + std::strerror(errno));
    }
    if (n == 0) break;
    if (dst == spill) {
      if (got + static_cast<std::size_t>(n) > limit) throw InputError(too_large_text);
      text.append(spill, static_cast<std::size_t>(n));
    }
    got += static_cast<std::size_t>(n);
  }
  text.resize(got);  // a file that shrank while it was read
  return text;
}

}  // namespace exoleg::io
