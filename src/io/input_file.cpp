#include "robotune/io/input_file.hpp"

#include <cerrno>
#include <cstring>
#include <fcntl.h>
#include <mutex>
#include <set>
#include <utility>
#include <sys/stat.h>
#include <unistd.h>

#include "robotune/error.hpp"

namespace robotune {
namespace {

std::string size_text(std::uintmax_t bytes) {
  if (bytes >= (1u << 20)) return std::to_string(bytes >> 20) + " MiB (" + std::to_string(bytes) + " bytes)";
  return std::to_string(bytes) + " bytes";
}

// The files this process has opened as inputs, by device and inode (so that any path to
// one names it).
std::mutex inputs_mutex;
std::set<std::pair<dev_t, ino_t>> inputs;

void note_input(const struct stat& st) {
  const std::lock_guard<std::mutex> lock(inputs_mutex);
  inputs.emplace(st.st_dev, st.st_ino);
}

struct Fd {
  int fd;
  ~Fd() {
    if (fd >= 0) ::close(fd);
  }
};

// Opens without blocking (a FIFO with no writer would block a plain open) and checks
// the kind and the size of what was opened.
int open_checked(const std::string& path, const std::string& what, std::uintmax_t limit,
                 std::uintmax_t& size) {
  struct stat st;
  if (::stat(path.c_str(), &st) != 0)
    throw Error(path + ": cannot open the " + what + ": " + std::strerror(errno));
  if (S_ISDIR(st.st_mode)) throw Error(path + ": is a folder, not a " + what);
  if (!S_ISREG(st.st_mode))
    throw Error(path + ": is not a regular file (a FIFO, socket or device); the " + what +
                " must be a regular file");
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) throw Error(path + ": cannot open the " + what + ": " + std::strerror(errno));
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {  // replaced between stat and open
    ::close(fd);
    throw Error(path + ": is not a regular file; the " + what + " must be a regular file");
  }
  note_input(st);
  size = static_cast<std::uintmax_t>(st.st_size);
  if (size > limit) {
    ::close(fd);
    throw Error(path + ": the " + what + " is " + size_text(size) + "; the limit is " +
                size_text(limit));
  }
  return fd;
}

}  // namespace

bool is_input_file(const std::string& path) {
  struct stat st;
  if (::stat(path.c_str(), &st) != 0) return false;
  const std::lock_guard<std::mutex> lock(inputs_mutex);
  return inputs.count({st.st_dev, st.st_ino}) > 0;
}

std::uintmax_t check_input_file(const std::string& path, const std::string& what,
                                std::uintmax_t limit) {
  std::uintmax_t size = 0;
  Fd f{open_checked(path, what, limit, size)};
  return size;
}

std::string read_input_file(const std::string& path, const std::string& what,
                            std::uintmax_t limit) {
  std::uintmax_t size = 0;
  Fd f{open_checked(path, what, limit, size)};
  std::string text;
  text.reserve(static_cast<std::size_t>(size));
  char buf[65536];
  for (;;) {
    const ssize_t n = ::read(f.fd, buf, sizeof buf);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw Error(path + ": cannot read the " + what + ": " + std::strerror(errno));
    }
    if (n == 0) break;
    if (text.size() + static_cast<std::size_t>(n) > limit)
      throw Error(path + ": the " + what + " grew beyond the limit of " + size_text(limit) +
                  " while it was read");
    text.append(buf, static_cast<std::size_t>(n));
  }
  return text;
}

}  // namespace robotune
