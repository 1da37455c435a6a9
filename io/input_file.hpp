#pragma once
// Reading a user's input file (parameters, matrices, tolerances, histories, rig and road
// CSV): only a regular file, of bounded size, opened so that it cannot block. A FIFO with no
// writer, a device such as /dev/zero or a folder is refused at once with its path, instead
// of hanging or filling the memory.
#include <cstddef>
#include <sstream>
#include <string>

namespace seatbench::io {

// the largest input file seatbench reads (1 GiB): far above any parameter file, matrix,
// results summary or rig recording it is given, far below this machine's memory
inline constexpr std::size_t kMaxInputBytes = std::size_t{1} << 30;

// throws std::invalid_argument "<path>: …" unless `path` is a regular file (symbolic links
// followed) of at most `max_bytes`; the message says what it is instead (a folder, a FIFO,
// a device, missing)
void CheckInputFile(const std::string& path, std::size_t max_bytes = kMaxInputBytes);

// the whole of the file, after CheckInputFile; the file is opened non-blocking and read to
// at most `max_bytes` (a file that grows past it while read is refused too)
std::string ReadInputFile(const std::string& path, std::size_t max_bytes = kMaxInputBytes);

// the file as a text stream: ReadInputFile's text (read through the one descriptor it
// opened, so a path swapped for a FIFO meanwhile cannot block it)
std::istringstream OpenInputStream(const std::string& path, std::size_t max_bytes = kMaxInputBytes);

}  // namespace seatbench::io
