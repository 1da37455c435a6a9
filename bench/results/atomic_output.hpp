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

// writes `files` (relative path → content) into `dir` atomically: everything goes to a
// temporary sibling folder that replaces `dir` only when complete (an older `dir` is
// swapped out in one step and then removed); on failure nothing is left behind
void WriteResultsDir(const std::string& dir, const std::map<std::string, std::string>& files);

}  // namespace seatbench::bench
