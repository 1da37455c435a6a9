#pragma once
// Drawing with gnuplot: a script and its data files go to a private temporary folder,
// gnuplot runs there once (`gnuplot -d script.gp`, no shell, init files ignored) and the
// images it wrote are read back. Nothing of the folder's name reaches the script, so
// the same data give the same images.
#include <filesystem>
#include <map>
#include <string>
#include <string_view>
#include <vector>

namespace seatbench::bench {

// environment variable naming the gnuplot binary (a path, or a name looked up on PATH)
inline constexpr const char* kGnuplotEnv = "SEATBENCH_GNUPLOT";

// the gnuplot binary to run: `configured` when not empty, else $SEATBENCH_GNUPLOT when
// set and not empty, else "gnuplot"
std::string GnuplotCommand(const std::string& configured = {});

struct GnuplotResult {
  bool found = false;  // the binary could be started
  bool ok = false;     // it exited with status 0 and wrote every requested output
  std::string message;  // why not, with the tail of gnuplot's output
  std::map<std::string, std::string> outputs;  // file name → bytes, when ok
};

// Writes `files` (name → content, plain names without folders) and `script` as
// script.gp into a fresh temporary folder, runs `gnuplot -d script.gp` with that
// folder as working directory, stdout and stderr to a log, and reads back the files
// named in `outputs`. The folder is always removed. Never throws for a missing or
// failing gnuplot: that is reported in the result.
GnuplotResult RunGnuplot(const std::string& gnuplot, const std::string& script,
                         const std::map<std::string, std::string>& files,
                         const std::vector<std::string>& outputs);

// RFC 4648 base64 with padding (for data: URIs)
std::string Base64(std::string_view bytes);

}  // namespace seatbench::bench
