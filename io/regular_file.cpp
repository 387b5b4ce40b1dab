// Bounded reads of regular files (see regular_file.hpp).
#include "io/regular_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace keel::io {
namespace {

const char* kind_of(mode_t m) {
  if (S_ISDIR(m)) return "is a directory";
  if (S_ISFIFO(m)) return "is a named pipe (FIFO)";
  if (S_ISCHR(m)) return "is a character device";
  if (S_ISBLK(m)) return "is a block device";
  if (S_ISSOCK(m)) return "is a socket";
  return "is not a regular file";
}

}  // namespace

bool read_regular_file(const std::string& path, uint64_t max_bytes, std::string_view what, std::string& out,
                       std::string& error) {
  // O_NONBLOCK: opening a FIFO with no writer must not block (it is refused just below).
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY);
  if (fd < 0) {
    error = std::string("cannot open: ") + std::strerror(errno);
    return false;
  }
  struct stat st{};
  if (::fstat(fd, &st) != 0) {
    error = std::string("cannot stat: ") + std::strerror(errno);
    ::close(fd);
    return false;
  }
  if (!S_ISREG(st.st_mode)) {
    error = std::string(kind_of(st.st_mode)) + ", not a regular file";
    ::close(fd);
    return false;
  }
  const auto over = [&](uint64_t n, bool more) {
    error = std::string(more ? "more than " : "") + std::to_string(n) + " bytes, over the " +
            std::to_string(max_bytes) + "-byte limit for " + std::string(what);
  };
  if (static_cast<uint64_t>(st.st_size) > max_bytes) {
    over(static_cast<uint64_t>(st.st_size), false);
    ::close(fd);
    return false;
  }
  std::string data;
  data.resize(static_cast<size_t>(st.st_size));
  size_t got = 0;
  for (;;) {
    if (got == data.size()) {
      if (data.size() >= max_bytes) {  // grown past the limit while we read
        char probe;
        if (::read(fd, &probe, 1) > 0) {
          over(max_bytes, true);
          ::close(fd);
          return false;
        }
        break;
      }
      data.resize(std::min<uint64_t>(max_bytes, data.size() + 65536));
    }
    const ssize_t n = ::read(fd, data.data() + got, data.size() - got);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      error = std::string("read failed: ") + std::strerror(errno);
      ::close(fd);
      return false;
    }
    if (n == 0) break;
    got += static_cast<size_t>(n);
  }
  ::close(fd);
  data.resize(got);
  out = std::move(data);
  return true;
}

}  // namespace keel::io
