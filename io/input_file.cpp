#include "io/input_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace seatbench::io {

namespace {

std::string Bytes(std::size_t n) {
  if (n >= (std::size_t{1} << 30) && n % (std::size_t{1} << 30) == 0) return std::to_string(n >> 30) + " GiB";
  if (n >= (std::size_t{1} << 20) && n % (std::size_t{1} << 20) == 0) return std::to_string(n >> 20) + " MiB";
  return std::to_string(n) + " bytes";
}

// what a non-regular file is, for the message
const char* Kind(mode_t mode) {
  if (S_ISDIR(mode)) return "is a folder, expected a file";
  if (S_ISFIFO(mode)) return "is a FIFO (named pipe), expected a regular file: a pipe can block or never end";
  if (S_ISCHR(mode) || S_ISBLK(mode)) return "is a device, expected a regular file";
  if (S_ISSOCK(mode)) return "is a socket, expected a regular file";
  return "is not a regular file";
}

void CheckStat(const std::string& path, const struct stat& st, std::size_t max_bytes) {
  if (!S_ISREG(st.st_mode)) throw std::invalid_argument(path + ": " + Kind(st.st_mode));
  if (static_cast<unsigned long long>(st.st_size) > max_bytes) {
    throw std::invalid_argument(path + ": the file is " + Bytes(static_cast<std::size_t>(st.st_size)) +
                                ", above the " + Bytes(max_bytes) + " seatbench reads");
  }
}

}  // namespace

void CheckInputFile(const std::string& path, std::size_t max_bytes) {
  struct stat st{};
  if (::stat(path.c_str(), &st) != 0) {
    throw std::invalid_argument(path + ": cannot open the file (" + std::strerror(errno) + ")");
  }
  CheckStat(path, st, max_bytes);
}

std::string ReadInputFile(const std::string& path, std::size_t max_bytes) {
  CheckInputFile(path, max_bytes);
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) throw std::invalid_argument(path + ": cannot open the file (" + std::strerror(errno) + ")");
  std::string text;
  try {
    struct stat st{};
    if (::fstat(fd, &st) != 0) throw std::invalid_argument(path + ": cannot read the file (" + std::strerror(errno) + ")");
    CheckStat(path, st, max_bytes);  // the file opened, not only the path looked at
    text.reserve(static_cast<std::size_t>(st.st_size));
    char buf[1 << 16];
    while (true) {
      const ssize_t n = ::read(fd, buf, sizeof buf);
      if (n < 0 && errno == EINTR) continue;
      if (n < 0) throw std::invalid_argument(path + ": cannot read the file (" + std::strerror(errno) + ")");
      if (n == 0) break;
      if (text.size() + static_cast<std::size_t>(n) > max_bytes) {
        throw std::invalid_argument(path + ": the file grew above the " + Bytes(max_bytes) + " seatbench reads");
      }
      text.append(buf, static_cast<std::size_t>(n));
    }
  } catch (...) {
    ::close(fd);
    throw;
  }
  ::close(fd);
  return text;
}

std::istringstream OpenInputStream(const std::string& path, std::size_t max_bytes) {
  return std::istringstream(ReadInputFile(path, max_bytes));
}

}  // namespace seatbench::io
