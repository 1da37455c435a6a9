#pragma once
// One writer per results folder: `seatbench run`, `run --resume` and `merge` hold an advisory
// lock (flock(2)) on ".<name>.lock" beside their --out folder <name> for as long as they run.
// The lock file names its holder (pid and command line); the kernel releases the lock when the
// holder ends however it ends, so a lock file left by a killed process is taken over (and the
// takeover said). The holder removes the lock file when it is done.
#include <string>

namespace seatbench::bench {

class FolderLock {
 public:
  // takes the lock of results folder `dir` for `command` (the holder's command line, shown to a
  // second writer); throws std::invalid_argument naming `dir` and the holder's pid and command
  // when another process holds it. `said` receives a line when a stale lock was taken over.
  FolderLock(const std::string& dir, const std::string& command, std::string* said = nullptr);
  ~FolderLock();
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;

  const std::string& path() const { return path_; }

 private:
  std::string path_;
  int fd_ = -1;
};

// the process's command line as typed (arguments separated by spaces), for FolderLock
std::string ProcessCommandLine();

}  // namespace seatbench::bench
