#include "bench/report/gnuplot.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

extern char** environ;

namespace seatbench::bench {

namespace fs = std::filesystem;

std::string GnuplotCommand(const std::string& configured) {
  if (!configured.empty()) return configured;
  const char* env = std::getenv(kGnuplotEnv);
  if (env != nullptr && *env != '\0') return env;
  return "gnuplot";
}

namespace {

constexpr std::string_view kScratchPrefix = "seatbench-gnuplot-";

// the scratch folders of seatbench processes that are gone (killed while drawing, so their
// destructor never ran): "seatbench-gnuplot-<pid>-XXXXXX" of this user, holding plain files
// only, whose owner neither holds its lock (an flock on the folder, for as long as it draws: so
// a live owner in another pid namespace or on another host sharing the folder keeps it) nor
// runs here under that pid. Their files and the folder are removed; anything else is left
// alone, and a failure to look leaves everything.
void RemoveScratchOfDeadProcesses(const fs::path& tmp) noexcept {
  try {
    std::error_code ec;
    for (fs::directory_iterator it(tmp, ec), end; !ec && it != end; it.increment(ec)) {
      const fs::path folder = it->path();
      const std::string name = folder.filename().string();
      if (!name.starts_with(kScratchPrefix)) continue;
      const std::string rest = name.substr(kScratchPrefix.size());
      const std::size_t dash = rest.find('-');
      if (dash == 0 || dash == std::string::npos || dash > 9 || rest.size() - dash - 1 != 6 ||
          rest.find_first_not_of("0123456789") != dash) {
        continue;
      }
      const long pid = std::strtol(rest.c_str(), nullptr, 10);
      struct stat st {};
      if (pid <= 0 || pid == ::getpid() || ::lstat(folder.c_str(), &st) != 0 || !S_ISDIR(st.st_mode) ||
          st.st_uid != ::getuid() || ::kill(static_cast<pid_t>(pid), 0) == 0 || errno != ESRCH) {
        continue;
      }
      const int fd = ::open(folder.c_str(), O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
      if (fd < 0) continue;
      if (::flock(fd, LOCK_EX | LOCK_NB) == 0) {
        std::error_code inner;
        std::vector<fs::path> files;
        bool plain = true;
        for (fs::directory_iterator f(folder, inner), last; !inner && f != last; f.increment(inner)) {
          plain = plain && !f->is_symlink(inner) && f->is_regular_file(inner);
          files.push_back(f->path());
        }
        if (!inner && plain) {
          for (const fs::path& f : files) fs::remove(f, inner);
          fs::remove(folder, inner);  // only when empty
        }
      }
      ::close(fd);
    }
  } catch (const std::exception&) {
    // a scratch folder left is no reason to fail a drawing
  }
}

// a fresh private folder under the system temporary folder, locked (flock) while it lives and
// removed on destruction (or by the next seatbench that draws, when this process is killed)
class TempDir {
 public:
  TempDir() {
    const fs::path tmp = fs::temp_directory_path();
    RemoveScratchOfDeadProcesses(tmp);
    std::string pattern = (tmp / (std::string(kScratchPrefix) + std::to_string(::getpid()) + "-XXXXXX")).string();
    if (::mkdtemp(pattern.data()) == nullptr) {
      throw std::runtime_error("cannot create a temporary folder: " + std::string(std::strerror(errno)));
    }
    path_ = pattern;
    lock_ = ::open(path_.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (lock_ >= 0) ::flock(lock_, LOCK_EX);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
    if (lock_ >= 0) ::close(lock_);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
  int lock_ = -1;
};

bool WriteText(const fs::path& path, const std::string& text) {
  std::ofstream f(path, std::ios::binary);
  f << text;
  f.close();
  return static_cast<bool>(f);
}

std::string ReadBytes(const fs::path& path) {
  std::ifstream f(path, std::ios::binary);
  std::ostringstream out;
  out << f.rdbuf();
  return out.str();
}

// the last non-empty lines of text, joined by " | "
std::string LastLines(const std::string& text, std::size_t lines) {
  std::vector<std::string> all;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    if (!line.empty()) all.push_back(line);
  }
  std::string out;
  for (std::size_t i = all.size() > lines ? all.size() - lines : 0; i < all.size(); ++i) {
    out += (out.empty() ? "" : " | ") + all[i];
  }
  return out.empty() ? "(no output)" : out;
}

// runs `gnuplot -d script.gp` in `dir`; returns the exit status, or -errno when it
// could not be started
int Spawn(const std::string& gnuplot, const fs::path& dir) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addchdir_np(&actions, dir.c_str());
  posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 1, "gnuplot.log", O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, 1, 2);
  std::string arg0 = gnuplot;
  std::string arg1 = "-d";
  std::string arg2 = "script.gp";
  char* argv[] = {arg0.data(), arg1.data(), arg2.data(), nullptr};
  pid_t pid = 0;
  const int rc = ::posix_spawnp(&pid, gnuplot.c_str(), &actions, nullptr, argv, environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) return -rc;
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) return -errno;
  }
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  return 128 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
}

}  // namespace

GnuplotResult RunGnuplot(const std::string& gnuplot, const std::string& script,
                         const std::map<std::string, std::string>& files,
                         const std::vector<std::string>& outputs) {
  GnuplotResult result;
  try {
    const TempDir dir;
    for (const auto& [name, content] : files) {
      if (!WriteText(dir.path() / name, content)) {
        result.message = "cannot write " + (dir.path() / name).string();
        return result;
      }
    }
    if (!WriteText(dir.path() / "script.gp", script)) {
      result.message = "cannot write the gnuplot script";
      return result;
    }
    const int status = Spawn(gnuplot, dir.path());
    if (status < 0) {
      result.message = "cannot run '" + gnuplot + "': " + std::strerror(-status);
      return result;
    }
    result.found = true;
    const std::string log = ReadBytes(dir.path() / "gnuplot.log");
    if (status != 0) {
      result.message = "'" + gnuplot + "' exited with status " + std::to_string(status) + ": " + LastLines(log, 5);
      return result;
    }
    for (const std::string& name : outputs) {
      const fs::path path = dir.path() / name;
      std::error_code ec;
      if (!fs::exists(path, ec) || fs::file_size(path, ec) == 0) {
        result.message = "gnuplot wrote no " + name + ": " + LastLines(log, 5);
        return result;
      }
      result.outputs[name] = ReadBytes(path);
    }
    result.ok = true;
  } catch (const std::exception& e) {
    result.message = e.what();
    result.outputs.clear();
  }
  return result;
}

std::string Base64(std::string_view bytes) {
  static constexpr char kAlphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const auto b0 = static_cast<unsigned char>(bytes[i]);
    const auto b1 = static_cast<unsigned char>(bytes[i + 1]);
    const auto b2 = static_cast<unsigned char>(bytes[i + 2]);
    out += kAlphabet[b0 >> 2];
    out += kAlphabet[((b0 & 0x03) << 4) | (b1 >> 4)];
    out += kAlphabet[((b1 & 0x0f) << 2) | (b2 >> 6)];
    out += kAlphabet[b2 & 0x3f];
  }
  if (i + 1 == bytes.size()) {
    const auto b0 = static_cast<unsigned char>(bytes[i]);
    out += kAlphabet[b0 >> 2];
    out += kAlphabet[(b0 & 0x03) << 4];
    out += "==";
  } else if (i + 2 == bytes.size()) {
    const auto b0 = static_cast<unsigned char>(bytes[i]);
    const auto b1 = static_cast<unsigned char>(bytes[i + 1]);
    out += kAlphabet[b0 >> 2];
    out += kAlphabet[((b0 & 0x03) << 4) | (b1 >> 4)];
    out += kAlphabet[(b1 & 0x0f) << 2];
    out += '=';
  }
  return out;
}

std::string FigureStart(FigureFormat format, const std::string& file, int width, int height) {
  return std::string("set terminal ") + (format == FigureFormat::kSvg ? "svg" : "pngcairo") + " size " +
         std::to_string(width) + "," + std::to_string(height) + " noenhanced font 'sans,9'\nset output " +
         GnuplotQuote(file) + "\nset grid\n";
}

std::string GnuplotQuote(std::string_view text) {
  std::string out = "'";
  for (const char c : text) {
    if (c == '\'') {
      out += "''";
    } else if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) {
      out += ' ';
    } else {
      out += c;
    }
  }
  return out + "'";
}

}  // namespace seatbench::bench
