#pragma once
// The run journal of a results folder being written (docs/results.md "Interruption and
// resume"): `seatbench run` appends each completed run's record to DIR/runs.journal the
// moment the run ends, so that a job killed by anything (SIGKILL, the OOM killer, a crashing
// law, power loss) loses only the runs in flight. The final results folder replaces DIR, and
// with it the journal, when the job completes.
//
// A record is one line, self-checking: "<bytes> <checksum> <entry>\n", with <entry> the run's
// summary entry (RunEntryJson) on one line, <bytes> its length and <checksum> its FNV-1a 64
// in hex. Records are written with one write(2) each (what the kernel holds survives the
// process), and the file is synced to the disk at most once a second and when it is closed
// (what power loss can cost: the last second's runs).
#include <cstdint>
#include <string>
#include <vector>

#include "bench/results/results_io.hpp"

namespace seatbench::bench {

inline constexpr const char* kRunJournal = "runs.journal";

// "<bytes> <checksum> <entry>\n" for `entry`
std::string JournalRecord(const Json& entry);

struct JournalContents {
  std::vector<RunResult> runs;       // the intact records, in order
  std::uintmax_t intact_bytes = 0;   // the length of the file's intact prefix
  std::string dropped;               // why the rest was dropped (empty: nothing was)
};

// reads DIR/runs.journal (absent: no runs); the first record that is torn (cut short, a
// wrong length or checksum, not a run entry) and everything after it are dropped, and
// `dropped` says so naming the file and the byte offset
JournalContents ReadJournal(const std::string& dir);

// appends records to DIR/runs.journal (created when absent); the file is cut back to
// `keep_bytes` first (a resumed job drops a torn tail before it appends)
class RunJournal {
 public:
  RunJournal(const std::string& dir, std::uintmax_t keep_bytes);
  ~RunJournal();
  RunJournal(const RunJournal&) = delete;
  RunJournal& operator=(const RunJournal&) = delete;

  // appends one record; throws DiskFullError (atomic_output.hpp) when the disk is full, and
  // std::invalid_argument naming the file on any other failure
  void Append(const Json& entry);
  // syncs what was appended to the disk
  void Sync();

  std::uintmax_t bytes() const { return bytes_; }
  std::size_t records() const { return records_; }

 private:
  std::string path_;
  int fd_ = -1;
  std::uintmax_t bytes_ = 0;
  std::size_t records_ = 0;
  std::int64_t last_sync_ns_ = 0;
};

}  // namespace seatbench::bench
