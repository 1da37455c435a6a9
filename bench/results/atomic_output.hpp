#pragma once
// Atomic outputs: every result file or folder seatbench writes appears under its final
// name only when complete. The content goes to a hidden temporary sibling
// (".<name>.tmp-XXXXXX", created exclusively, so never a path that existed) that is then
// renamed over the target, so an error, a kill or a second interrupt leaves the previous
// version (or nothing) under the final name, never a half-written one.
//
// What these functions may remove: their own temporaries, a regular file they replace, and
// a results folder carrying a valid kResultsMarker that they replace. Nothing else: a
// folder where a file goes, or a folder of the user's where results go, is refused before
// anything is written.
#include <map>
#include <stdexcept>
#include <string>
#include <string_view>

namespace seatbench::bench {

// a write that failed because the file system is full (ENOSPC, EDQUOT): what was written so far
// stays, so a job stopped by it can be finished once space is freed
struct DiskFullError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// writes all of `content` to `fd`, retrying short writes; throws DiskFullError on a full disk
// and std::invalid_argument naming `shown` on any other failure
void WriteAll(int fd, std::string_view content, const std::string& shown);

// throws std::invalid_argument naming `path` when a file could not be written there: `path`
// exists and is not a regular file (a folder, a FIFO, a device), a component of its parent is
// a file, or the nearest existing folder above it is not writable. Writes nothing (a probe
// temporary is created and removed).
void CheckOutputFile(const std::string& path);

// writes `content` to `path` atomically, creating the parent folders; throws
// std::invalid_argument naming the file when it cannot be written (CheckOutputFile first)
void WriteFileAtomic(const std::string& path, const std::string& content);

// the file every results folder holds, so that a later job knows seatbench wrote the folder
inline constexpr const char* kResultsMarker = ".seatbench-results";

// throws std::invalid_argument, before anything is written, when `dir` could not be
// written as a results folder: it exists and is not a folder seatbench wrote (a file, or a
// non-empty folder without a valid kResultsMarker: replacing it would delete files
// seatbench did not write), or the folder above it cannot be written
void CheckResultsDirReplaceable(const std::string& dir);

// throws std::invalid_argument naming `name` unless it is a relative path that stays inside
// its folder: no empty, "." or ".." component, not absolute, no NUL, no backslash
void CheckRelativeName(const std::string& name);

// writes `files` (relative path → content, each CheckRelativeName) and kResultsMarker into
// `dir` atomically: everything goes to a temporary sibling folder, synced to the disk, that
// replaces `dir` only when complete (an older results folder is swapped out in one step and
// then removed); on failure nothing is left behind. CheckResultsDirReplaceable first.
void WriteResultsDir(const std::string& dir, const std::map<std::string, std::string>& files);

}  // namespace seatbench::bench
