// ReadRegularFile: stat, open non-blocking, fstat, read (see locus/core/read_file.hpp).
#include "locus/core/read_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "locus/core/error.hpp"

namespace locus {
namespace {

[[noreturn]] void Refuse(const std::string& path, const std::string& message) {
  throw InputError({.input = path}, message);
}

// Refuses anything but a regular file, naming what it is.
void RequireRegular(const std::string& path, const struct stat& st, std::string_view what) {
  const std::string not_regular =
      ", not a regular file (the " + std::string(what) + " must be a file on disk)";
  if (S_ISREG(st.st_mode)) return;
  if (S_ISDIR(st.st_mode)) Refuse(path, "is a directory, not a " + std::string(what));
  if (S_ISFIFO(st.st_mode)) Refuse(path, "is a FIFO" + not_regular);
  if (S_ISCHR(st.st_mode)) Refuse(path, "is a character device" + not_regular);
  if (S_ISBLK(st.st_mode)) Refuse(path, "is a block device" + not_regular);
  if (S_ISSOCK(st.st_mode)) Refuse(path, "is a socket" + not_regular);
  Refuse(path, "is not a regular file (the " + std::string(what) + " must be a file on disk)");
}

void RequireSize(const std::string& path, const struct stat& st, std::string_view what) {
  if (static_cast<unsigned long long>(st.st_size) > kMaxInputFileBytes) {
    Refuse(path, "the " + std::string(what) + " is larger than " +
                     std::to_string(kMaxInputFileBytes >> 20) + " MiB, the limit of input files");
  }
}

// Closes the descriptor on every path out.
class Descriptor {
 public:
  explicit Descriptor(int fd) : fd_(fd) {}
  ~Descriptor() {
    if (fd_ >= 0) ::close(fd_);
  }
  Descriptor(const Descriptor&) = delete;
  Descriptor& operator=(const Descriptor&) = delete;
  int get() const { return fd_; }

 private:
  int fd_;
};

}  // namespace

std::string ReadRegularFile(const std::string& path, std::string_view what) {
  const std::string cannot_open = "cannot open the " + std::string(what) + ": ";
  if (path.empty()) Refuse(path, cannot_open + "the file name is empty");
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) Refuse(path, cannot_open + std::strerror(errno));
  RequireRegular(path, st, what);
  RequireSize(path, st, what);
  const Descriptor fd(::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC));
  if (fd.get() < 0) Refuse(path, cannot_open + std::strerror(errno));
  // The path may have been replaced between stat and open: check what was opened.
  if (::fstat(fd.get(), &st) != 0) Refuse(path, cannot_open + std::strerror(errno));
  RequireRegular(path, st, what);
  RequireSize(path, st, what);
  std::string text;
  text.reserve(static_cast<std::size_t>(st.st_size));
  char buffer[1 << 16];
  for (;;) {
    const ssize_t n = ::read(fd.get(), buffer, sizeof buffer);
    if (n == 0) break;
    if (n < 0) {
      if (errno == EINTR) continue;
      Refuse(path, "cannot read the " + std::string(what) + ": " + std::strerror(errno));
    }
    text.append(buffer, static_cast<std::size_t>(n));
    if (text.size() > kMaxInputFileBytes) {
      Refuse(path, "the " + std::string(what) + " grew beyond " +
                       std::to_string(kMaxInputFileBytes >> 20) + " MiB while it was read");
    }
  }
  return text;
}

}  // namespace locus
