#include "bench/results/atomic_output.hpp"

#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <functional>
#include <stdexcept>

#include "io/write_fd.hpp"

namespace seatbench::bench {

namespace fs = std::filesystem;

namespace {

// the marker's text; a marker is valid when its file starts with kMarkerTag
constexpr const char* kMarkerText = "written by seatbench: the next job writing here replaces this folder as a whole\n";
constexpr std::string_view kMarkerTag = "written by seatbench";

std::string Reason(int error) { return std::strerror(error); }

// "<parent>/.<name>.tmp-XXXXXX" for mkstemp/mkdtemp
std::string TemporaryPattern(const fs::path& target) {
  // appended, not `"." + string + …`: g++ 12 -O3 reports a false -Wrestrict in the latter
  std::string name = ".";
  name += target.filename().string();
  name += ".tmp-XXXXXX";
  return (target.parent_path() / name).string();
}

// the nearest existing folder at or above `path`; throws naming `shown` when a component on
// the way is an existing file
fs::path NearestFolder(const fs::path& path, const std::string& shown) {
  std::error_code ec;
  for (fs::path p = path; !p.empty(); p = p.parent_path()) {
    const fs::file_status s = fs::status(p, ec);
    if (fs::is_directory(s)) return p;
    if (fs::exists(s)) {
      throw std::invalid_argument(shown + ": " + p.string() + " is a file, not a folder (nothing was written)");
    }
    if (p == p.parent_path()) break;
  }
  return fs::path("/");
}

// throws naming `shown` unless a temporary can be made in the nearest folder above `path`
void ProbeWritable(const fs::path& path, const std::string& shown) {
  const fs::path folder = NearestFolder(path, shown);
  std::string pattern = (folder / ".seatbench-probe-XXXXXX").string();
  if (::mkdtemp(pattern.data()) == nullptr) {
    throw std::invalid_argument(shown + ": cannot write in " + folder.string() + " (" + Reason(errno) +
                                "); choose another location (nothing was written)");
  }
  ::rmdir(pattern.c_str());
}

// writes `content` to the new file `path` (which must not exist)
void WriteNewFile(const fs::path& path, const std::string& content, const std::string& shown) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd < 0) throw std::invalid_argument(shown + ": cannot create the file (" + Reason(errno) + ")");
  try {
    WriteAll(fd, content, shown);
  } catch (...) {
    ::close(fd);
    throw;
  }
  if (::close(fd) != 0) throw std::invalid_argument(shown + ": cannot write the file (" + Reason(errno) + ")");
}

// flushes the file system holding `dir` (every file written there) to the disk, then
// `dir`'s own entry list; best effort (a file system that cannot sync is used as it is)
void SyncToDisk(const fs::path& dir) {
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return;
  ::syncfs(fd);
  ::fsync(fd);
  ::close(fd);
}

// a valid marker: a small regular file that starts with kMarkerTag
bool HasValidMarker(const fs::path& dir) {
  const fs::path marker = dir / kResultsMarker;
  std::error_code ec;
  if (!fs::is_regular_file(fs::symlink_status(marker, ec))) return false;
  const int fd = ::open(marker.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
  if (fd < 0) return false;
  char head[64] = {};
  const ssize_t n = ::read(fd, head, sizeof head);
  ::close(fd);
  return n >= static_cast<ssize_t>(kMarkerTag.size()) && std::string_view(head, kMarkerTag.size()) == kMarkerTag;
}

// the process's file-creation mask (read once: umask() sets it as it reads it)
mode_t CreationMask() {
  static const mode_t mask = [] {
    const mode_t m = ::umask(022);
    ::umask(m);
    return m;
  }();
  return mask;
}

// `path` as an absolute, normal path naming its last component: a trailing separator
// dropped; "x/." or "x/.." (a folder named by its relation, not its name) refused
fs::path Target(const std::string& path) {
  fs::path p = fs::absolute(path).lexically_normal();
  if (p.filename().empty() && p.has_parent_path() && p != p.root_path()) p = p.parent_path();
  const fs::path leaf = fs::path(path).lexically_normal().filename();
  if (p == p.root_path() || leaf == "." || leaf == "..") {
    throw std::invalid_argument(path + ": give the name of the file or folder to write, not '.', '..' or '/' "
                                "(nothing was written)");
  }
  return p;
}

// a results folder `dir` may be replaced: absent, empty, or marked
void CheckReplaceable(const fs::path& target, const std::string& shown) {
  std::error_code ec;
  const fs::file_status s = fs::symlink_status(target, ec);
  if (!fs::exists(s)) return;
  if (fs::is_symlink(s)) {
    throw std::invalid_argument(shown + ": is a symbolic link; give the folder it points to, or a new folder");
  }
  if (!fs::is_directory(s)) {
    throw std::invalid_argument(shown + ": exists and is not a folder; choose a results folder that does not exist");
  }
  if (fs::is_empty(target, ec) || HasValidMarker(target)) return;
  throw std::invalid_argument(shown + ": the folder exists and holds files seatbench did not write (it has no " +
                              kResultsMarker + " marker); the results would replace it and delete them. "
                              "Choose a new folder with --out, or move the files away first");
}

}  // namespace

void WriteAll(int fd, std::string_view content, const std::string& shown) {
  const int error = io::WriteFully(fd, content);
  if (error == ENOSPC || error == EDQUOT) throw DiskFullError(shown + ": the disk is full (" + Reason(error) + ")");
  if (error != 0) throw std::invalid_argument(shown + ": cannot write the file (" + Reason(error) + ")");
}

void CheckOutputFile(const std::string& path) {
  if (!path.empty() && path.back() == '/') {
    throw std::invalid_argument(path + ": names a folder; give the name of a file to write (nothing was written)");
  }
  const fs::path target = Target(path);
  std::error_code ec;
  const fs::file_status s = fs::status(target, ec);
  if (fs::is_directory(s)) {
    throw std::invalid_argument(path + ": is a folder; give the name of a file to write (nothing was written)");
  }
  if (fs::exists(s) && !fs::is_regular_file(s)) {
    throw std::invalid_argument(path + ": exists and is not a regular file; give the name of a file to write "
                                "(nothing was written)");
  }
  ProbeWritable(target.parent_path(), path);
}

void WriteFileAtomic(const std::string& path, const std::string& content) {
  CheckOutputFile(path);
  const fs::path target = Target(path);
  std::error_code ec;
  fs::create_directories(target.parent_path(), ec);
  if (ec) throw std::invalid_argument(path + ": cannot create its folder (" + ec.message() + ")");
  std::string tmp = TemporaryPattern(target);
  const int fd = ::mkstemp(tmp.data());
  if (fd < 0) throw std::invalid_argument(path + ": cannot write the file (" + Reason(errno) + ")");
  bool written = false;
  try {
    WriteAll(fd, content, path);
    // mkstemp makes the file private (0600); a written file has the usual mode
    written = ::fchmod(fd, 0666 & ~CreationMask()) == 0;
  } catch (...) {
    ::close(fd);
    ::unlink(tmp.c_str());
    throw;
  }
  const int error = written ? 0 : errno;
  if (::close(fd) != 0 || !written) {
    ::unlink(tmp.c_str());
    throw std::invalid_argument(path + ": cannot write the file (" + Reason(written ? errno : error) + ")");
  }
  // rename(2) replaces a file in one step and refuses to put a file over a folder
  if (::rename(tmp.c_str(), target.c_str()) != 0) {
    const int e = errno;
    ::unlink(tmp.c_str());
    throw std::invalid_argument(path + ": cannot write the file (" + Reason(e) + ")");
  }
}

void CheckResultsDirReplaceable(const std::string& dir) {
  const fs::path target = Target(dir);
  CheckReplaceable(target, dir);
  ProbeWritable(target.parent_path(), dir);
}

void CheckRelativeName(const std::string& name) {
  const fs::path p(name);
  bool ok = !name.empty() && p.is_relative() && name.find('\0') == std::string::npos &&
            name.find('\\') == std::string::npos;
  for (const fs::path& part : p) {
    if (part.empty() || part == "." || part == "..") ok = false;
  }
  if (ok && name.back() == '/') ok = false;
  if (!ok) {
    throw std::invalid_argument("the results file name '" + name.substr(0, name.find('\0')) +
                                "' would leave its folder; names are relative paths without '.', '..' or empty parts");
  }
}

void WriteResultsDir(const std::string& dir, const std::map<std::string, std::string>& files) {
  for (const auto& entry : files) CheckRelativeName(entry.first);
  CheckResultsDirReplaceable(dir);
  const fs::path target = Target(dir);
  std::error_code ec;
  fs::create_directories(target.parent_path(), ec);
  if (ec) throw std::invalid_argument(dir + ": cannot create its folder (" + ec.message() + ")");
  std::string tmp_name = TemporaryPattern(target);
  if (::mkdtemp(tmp_name.data()) == nullptr) {
    throw std::invalid_argument(dir + ": cannot write the results folder (" + Reason(errno) + ")");
  }
  const fs::path tmp = tmp_name;
  const auto fail = [&](const char* what, int error) {
    throw std::invalid_argument(dir + ": " + what + " (" + Reason(error) + ")");
  };
  // until the exchange, `tmp` is the folder this call made; after it, the replaced results
  bool exchanged = false;
  try {
    ::chmod(tmp.c_str(), 0777 & ~CreationMask());  // mkdtemp makes it private (0700)
    for (const auto& [name, content] : files) {
      const fs::path path = tmp / name;
      fs::create_directories(path.parent_path());
      WriteNewFile(path, content, (fs::path(dir) / name).string());
    }
    WriteNewFile(tmp / kResultsMarker, kMarkerText, (fs::path(dir) / kResultsMarker).string());
    // on the disk before it takes the old folder's place: power loss leaves one or the other
    SyncToDisk(tmp);
    if (::renameat2(AT_FDCWD, tmp.c_str(), AT_FDCWD, target.c_str(), RENAME_NOREPLACE) == 0) {
      SyncToDisk(target.parent_path());
      return;
    }
    const int error = errno;
    if (error != EEXIST && error != EINVAL && error != ENOSYS) fail("cannot write the results folder", error);
    // the folder appeared or changed since the check: check it again just before replacing it
    CheckReplaceable(target, dir);
    if (error == EEXIST) {
      if (::renameat2(AT_FDCWD, tmp.c_str(), AT_FDCWD, target.c_str(), RENAME_EXCHANGE) != 0) {
        fail("cannot replace the results folder", errno);
      }
      exchanged = true;
      // what was swapped out must be what was checked: a results folder of seatbench's
      if (!fs::is_directory(fs::symlink_status(tmp, ec)) || !(fs::is_empty(tmp, ec) || HasValidMarker(tmp))) {
        // swapped back, `tmp` is this call's folder again; if not, it is left as it is
        exchanged = ::renameat2(AT_FDCWD, tmp.c_str(), AT_FDCWD, target.c_str(), RENAME_EXCHANGE) != 0;
        throw std::invalid_argument(dir + ": the folder changed while the results were written; nothing replaced");
      }
    } else if (!fs::exists(fs::symlink_status(target, ec))) {
      // a file system without renameat2's flags (NFS, CIFS, 9p) and no folder yet: rename(2)
      // puts the new folder in place (over an empty folder made meanwhile, at most)
      if (::rename(tmp.c_str(), target.c_str()) != 0) fail("cannot write the results folder", errno);
      SyncToDisk(target.parent_path());
      return;
    } else {
      // without renameat2's flags, an old folder moves aside to a fresh name (rename(2) puts a
      // folder over an empty folder only), then the new one takes its place
      std::string aside = TemporaryPattern(target);
      if (::mkdtemp(aside.data()) == nullptr) fail("cannot replace the results folder", errno);
      if (::rename(target.c_str(), aside.c_str()) != 0) {
        const int e = errno;
        ::rmdir(aside.c_str());
        fail("cannot replace the results folder", e);
      }
      if (::rename(tmp.c_str(), target.c_str()) != 0) {
        const int e = errno;
        ::rename(aside.c_str(), target.c_str());
        fail("cannot replace the results folder", e);
      }
      SyncToDisk(target.parent_path());
      fs::remove_all(aside, ec);
      return;
    }
  } catch (const fs::filesystem_error& e) {
    if (!exchanged) fs::remove_all(tmp, ec);
    throw std::invalid_argument(dir + ": cannot write the results folder (" + e.code().message() + ")");
  } catch (...) {
    if (!exchanged) fs::remove_all(tmp, ec);
    throw;
  }
  SyncToDisk(target.parent_path());
  // the replaced results folder, marked by seatbench (checked above)
  fs::remove_all(tmp, ec);
}

}  // namespace seatbench::bench
