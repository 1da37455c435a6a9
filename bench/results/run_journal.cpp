#include "bench/results/run_journal.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <stdexcept>

#include "bench/results/atomic_output.hpp"
#include "io/input_file.hpp"
#include "scenarios/rng.hpp"

namespace seatbench::bench {

namespace fs = std::filesystem;

namespace {

std::string Hex(std::uint64_t v) {
  char text[17] = {};
  const auto end = std::to_chars(text, text + 16, v, 16).ptr;
  return std::string(text, end);
}

std::int64_t NowNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

// at most one sync of the journal to the disk per second
constexpr std::int64_t kSyncIntervalNs = 1'000'000'000;

}  // namespace

std::string JournalRecord(const Json& entry) {
  const std::string text = entry.dump();
  return std::to_string(text.size()) + " " + Hex(scenarios::Fnv1a64(text)) + " " + text + "\n";
}

JournalContents ReadJournal(const std::string& dir) {
  JournalContents out;
  const fs::path path = fs::path(dir) / kRunJournal;
  std::error_code ec;
  if (!fs::exists(fs::symlink_status(path, ec))) return out;
  const std::string text = io::ReadInputFile(path.string());
  std::size_t at = 0;
  const auto drop = [&](const std::string& why) {
    out.dropped = path.string() + ": dropped " + std::to_string(text.size() - at) + " bytes from byte " +
                  std::to_string(at) + " on (" + why + "): the run in flight when the job stopped, which runs again";
  };
  while (at < text.size()) {
    // "<bytes> <checksum> "
    std::size_t bytes = 0;
    std::uint64_t checksum = 0;
    const char* p = text.data() + at;
    const char* end = text.data() + text.size();
    auto [after_bytes, e1] = std::from_chars(p, end, bytes);
    if (e1 != std::errc{} || after_bytes == end || *after_bytes != ' ') {
      drop("a record cut short or without its length");
      break;
    }
    auto [after_sum, e2] = std::from_chars(after_bytes + 1, end, checksum, 16);
    if (e2 != std::errc{} || after_sum == end || *after_sum != ' ') {
      drop("a record cut short or without its checksum");
      break;
    }
    const char* body = after_sum + 1;
    if (static_cast<std::size_t>(end - body) < bytes + 1 || body[bytes] != '\n') {
      drop("a record cut short");
      break;
    }
    const std::string_view entry(body, bytes);
    if (scenarios::Fnv1a64(entry) != checksum) {
      drop("a record whose checksum does not match");
      break;
    }
    try {
      out.runs.push_back(ParseRunEntry(Json::parse(entry), "record " + std::to_string(out.runs.size() + 1)));
    } catch (const std::exception& e) {
      drop(std::string("a record that is not a run: ") + e.what());
      break;
    }
    at = static_cast<std::size_t>(body + bytes + 1 - text.data());
    out.intact_bytes = at;
  }
  return out;
}

RunJournal::RunJournal(const std::string& dir, std::uintmax_t keep_bytes)
    : path_((fs::path(dir) / kRunJournal).string()), bytes_(keep_bytes), last_sync_ns_(NowNs()) {
  fd_ = ::open(path_.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC | O_NOFOLLOW, 0666);
  if (fd_ < 0) throw std::invalid_argument(path_ + ": cannot write the run journal (" + std::strerror(errno) + ")");
  if (::ftruncate(fd_, static_cast<off_t>(keep_bytes)) != 0) {
    const int e = errno;
    ::close(fd_);
    throw std::invalid_argument(path_ + ": cannot cut the run journal back to its intact records (" +
                                std::strerror(e) + ")");
  }
  Sync();
  // the journal's own entry in its folder
  const int folder = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (folder >= 0) {
    ::fsync(folder);
    ::close(folder);
  }
}

RunJournal::~RunJournal() {
  if (fd_ < 0) return;
  Sync();
  ::close(fd_);
}

void RunJournal::Append(const Json& entry) {
  const std::string record = JournalRecord(entry);
  try {
    WriteAll(fd_, record, path_);
  } catch (...) {
    // a record cut short by a full disk is torn: cut it off, so that the journal holds whole records
    if (::ftruncate(fd_, static_cast<off_t>(bytes_)) != 0) {
      // ReadJournal drops it on resume
    }
    throw;
  }
  bytes_ += record.size();
  ++records_;
  if (NowNs() - last_sync_ns_ >= kSyncIntervalNs) Sync();
}

void RunJournal::Sync() {
  // the whole file system: the series files of the journal's runs, written before their records, too
  ::syncfs(fd_);
  last_sync_ns_ = NowNs();
}

}  // namespace seatbench::bench
