#pragma once
// Atomic outputs: every result file or folder seatbench writes appears under its final
// name only when complete. The content goes to a hidden temporary sibling
// (".<name>.tmp-<pid>") that is then renamed over the target, so an error, a kill or a
// second interrupt leaves the previous version (or nothing) under the final name, never
// a half-written one.
#include <map>
#include <string>

namespace seatbench::bench {

// writes `content` to `path` atomically, creating the parent folders; throws
// std::invalid_argument naming the file when it cannot be written
void WriteFileAtomic(const std::string& path, const std::string& content);

// the file every results folder holds, so that a later job knows seatbench wrote the folder
inline constexpr const char* kResultsMarker = ".seatbench-results";

// throws std::invalid_argument, before anything is written, when `dir` exists and is not a
// folder seatbench may replace: a file, or a non-empty folder with neither kResultsMarker
// nor a summary.json in it or in a sub-folder (results and baselines of an earlier version)
// — replacing it would delete files seatbench did not write
void CheckResultsDirReplaceable(const std::string& dir);

// writes `files` (relative path → content) and kResultsMarker into `dir` atomically:
// everything goes to a temporary sibling folder that replaces `dir` only when complete (an
// older `dir` is swapped out in one step and then removed); on failure nothing is left
// behind. CheckResultsDirReplaceable first.
void WriteResultsDir(const std::string& dir, const std::map<std::string, std::string>& files);

}  // namespace seatbench::bench
