#include "bench/results/atomic_output.hpp"

#include <fcntl.h>
#include <stdio.h>
#include <unistd.h>

#include <cerrno>
#include <filesystem>
#include <fstream>
#include <functional>
#include <stdexcept>

namespace seatbench::bench {

namespace fs = std::filesystem;

namespace {

// ".<name>.<tag>-<pid>" beside `target`
fs::path HiddenSibling(const fs::path& target, const char* tag) {
  // appended, not `"." + string + …`: g++ 12 -O3 reports a false -Wrestrict in the latter
  std::string name = ".";
  name += target.filename().string();
  name += '.';
  name += tag;
  name += '-';
  name += std::to_string(::getpid());
  return target.parent_path() / name;
}

void WriteBytes(const fs::path& path, const std::string& content, const std::string& name) {
  std::ofstream f(path, std::ios::binary);
  f << content;
  f.close();
  if (!f) throw std::invalid_argument(name + ": cannot write the file");
}

// puts `from` in place of `to`: an existing `to` is exchanged in one step (Linux
// renameat2), so no moment passes without a complete `to`; the old one ends up at `from`
// and is removed. Returns false when `to` did not exist.
bool Replace(const fs::path& from, const fs::path& to) {
  if (::renameat2(AT_FDCWD, from.c_str(), AT_FDCWD, to.c_str(), RENAME_NOREPLACE) == 0) return false;
  if (errno == EEXIST &&
      ::renameat2(AT_FDCWD, from.c_str(), AT_FDCWD, to.c_str(), RENAME_EXCHANGE) == 0) {
    return true;
  }
  // a file system without renameat2 flags: rename() replaces a file atomically; a
  // folder is moved aside first
  if (!fs::is_directory(to)) {
    fs::rename(from, to);
    return false;
  }
  const fs::path aside = HiddenSibling(to, "old");
  fs::remove_all(aside);
  fs::rename(to, aside);
  fs::rename(from, to);
  fs::rename(aside, from);
  return true;
}

// runs `write`, which fills `tmp`; on failure removes `tmp` and rethrows (a file-system
// error as std::invalid_argument "<what> (<reason>)")
void WithTemporary(const fs::path& tmp, const std::string& what, const std::function<void()>& write) {
  try {
    write();
  } catch (const fs::filesystem_error& e) {
    std::error_code ec;
    fs::remove_all(tmp, ec);
    throw std::invalid_argument(what + " (" + e.code().message() + ")");
  } catch (...) {
    std::error_code ec;
    fs::remove_all(tmp, ec);
    throw;
  }
}

}  // namespace

void WriteFileAtomic(const std::string& path, const std::string& content) {
  const fs::path target = fs::absolute(path);
  const fs::path tmp = HiddenSibling(target, "tmp");
  WithTemporary(tmp, path + ": cannot write the file", [&] {
    fs::create_directories(target.parent_path());
    WriteBytes(tmp, content, path);
    Replace(tmp, target);
    fs::remove(tmp);  // the replaced file, if any
  });
}

void CheckResultsDirReplaceable(const std::string& dir) {
  const fs::path target = fs::absolute(dir);
  std::error_code ec;
  if (!fs::exists(target, ec)) return;
  if (!fs::is_directory(target, ec)) {
    throw std::invalid_argument(dir + ": exists and is not a folder; choose a results folder that does not exist");
  }
  if (fs::is_empty(target, ec) || fs::exists(target / kResultsMarker, ec) || fs::exists(target / "summary.json", ec)) {
    return;
  }
  // a baseline of an earlier version: one summary.json per job folder
  for (const auto& entry : fs::directory_iterator(target, ec)) {
    if (entry.is_directory(ec) && fs::exists(entry.path() / "summary.json", ec)) return;
  }
  throw std::invalid_argument(dir + ": the folder exists and holds files seatbench did not write (it has neither " +
                              kResultsMarker + " nor a summary.json); the results would replace it and delete them. "
                              "Choose a new folder with --out, or move the files away first");
}

void WriteResultsDir(const std::string& dir, const std::map<std::string, std::string>& files) {
  CheckResultsDirReplaceable(dir);
  const fs::path target = fs::absolute(dir);
  const fs::path tmp = HiddenSibling(target, "tmp");
  WithTemporary(tmp, dir + ": cannot write the results folder", [&] {
    fs::create_directories(target.parent_path());
    fs::remove_all(tmp);
    fs::create_directories(tmp);
    for (const auto& [name, content] : files) {
      const fs::path path = tmp / name;
      fs::create_directories(path.parent_path());
      WriteBytes(path, content, (fs::path(dir) / name).string());
    }
    WriteBytes(tmp / kResultsMarker,
               "written by seatbench: the next job writing here replaces this folder as a whole\n",
               (fs::path(dir) / kResultsMarker).string());
    Replace(tmp, target);
    fs::remove_all(tmp);  // the replaced folder, if any
  });
}

}  // namespace seatbench::bench
