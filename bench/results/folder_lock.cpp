#include "bench/results/folder_lock.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>

#include "io/format.hpp"

namespace seatbench::bench {

namespace fs = std::filesystem;

namespace {

// what a lock file says of its holder: "pid <n>\n<command>\n", cut to a line's worth
std::string Holder(int fd) {
  char text[4096] = {};
  const ssize_t n = ::pread(fd, text, sizeof text - 1, 0);
  if (n <= 0) return {};
  std::string s(text, static_cast<std::size_t>(n));
  while (!s.empty() && (s.back() == '\n' || s.back() == '\0')) s.pop_back();
  for (char& c : s) {
    if (c == '\n') c = ' ';
  }
  return io::Shorten(s, 300);
}

}  // namespace

FolderLock::FolderLock(const std::string& dir, const std::string& command, std::string* said) {
  fs::path target = fs::absolute(dir).lexically_normal();
  if (target.filename().empty()) target = target.parent_path();
  path_ = (target.parent_path() / ("." + target.filename().string() + ".lock")).string();
  std::error_code ec;
  fs::create_directories(target.parent_path(), ec);
  // a lock file unlinked by its holder between our open and our flock is not the lock any more:
  // open again until the file locked is the one the name points to
  for (int attempt = 0; attempt < 100; ++attempt) {
    const int fd = ::open(path_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC | O_NOFOLLOW, 0666);
    if (fd < 0) {
      throw std::invalid_argument(dir + ": cannot take the folder's lock " + path_ + " (" + std::strerror(errno) +
                                  "); choose a folder you can write with --out");
    }
    if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
      const int e = errno;
      const std::string holder = Holder(fd);
      ::close(fd);
      if (e != EWOULDBLOCK) {
        throw std::invalid_argument(dir + ": cannot take the folder's lock " + path_ + " (" + std::strerror(e) + ")");
      }
      throw std::invalid_argument(dir + ": another seatbench is writing this folder (" +
                                  (holder.empty() ? std::string("its pid unknown") : holder) +
                                  "); wait for it to end, or give another --out (lock " + path_ + ")");
    }
    struct stat held = {}, named = {};
    if (::fstat(fd, &held) != 0 || ::stat(path_.c_str(), &named) != 0 || held.st_ino != named.st_ino ||
        held.st_dev != named.st_dev) {
      ::close(fd);
      continue;
    }
    const std::string stale = Holder(fd);
    // a file of that name that no seatbench wrote is the user's: neither rewritten nor removed
    if (!stale.empty() && !stale.starts_with("pid ")) {
      ::close(fd);
      throw std::invalid_argument(dir + ": " + path_ + " exists and is not a seatbench lock; move it away or give "
                                  "another --out (nothing was written)");
    }
    if (!stale.empty() && said != nullptr) {
      *said = dir + ": took over the folder's lock from " + stale + ", which no longer runs";
    }
    const std::string text = "pid " + std::to_string(::getpid()) + "\n" + command + "\n";
    if (::ftruncate(fd, 0) != 0 || ::pwrite(fd, text.data(), text.size(), 0) != static_cast<ssize_t>(text.size())) {
      // the lock holds without its note: a second writer is still refused, only without the pid
    }
    fd_ = fd;
    return;
  }
  throw std::invalid_argument(dir + ": cannot take the folder's lock " + path_ + " (it keeps being replaced)");
}

FolderLock::~FolderLock() {
  if (fd_ < 0) return;
  // unlinked while held: a process that opened it meanwhile sees another inode and opens again
  ::unlink(path_.c_str());
  ::close(fd_);
}

std::string ProcessCommandLine() {
  std::ifstream in("/proc/self/cmdline", std::ios::binary);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (text.empty()) return "seatbench";
  while (!text.empty() && text.back() == '\0') text.pop_back();
  for (char& c : text) {
    if (c == '\0') c = ' ';
  }
  return text;
}

}  // namespace seatbench::bench
