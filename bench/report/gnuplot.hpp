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

// The one style of every figure seatbench draws (the report's, identify's loops, the
// real-time histogram): the terminal line, a grid, the palette and the reference colours.
enum class FigureFormat { kSvg, kPng };
// "set terminal svg size W,H noenhanced font 'sans,9'\nset output 'FILE'\nset grid\n" (pngcairo
// for kPng)
std::string FigureStart(FigureFormat format, const std::string& file, int width, int height);
// the lines of the laws (or models), in order: ten colours that stay apart in print
inline constexpr const char* kFigurePalette[] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd",
                                                 "#8c564b", "#e377c2", "#bcbd22", "#17becf", "#7f7f7f"};
inline constexpr const char* kFigureReference = "#000000";  // what the others are read against: passive, measured
inline constexpr const char* kFigureLimit = "#d62728";      // a limit or budget drawn across a plot
inline constexpr const char* kFigureShade = "#eeeeee";      // a band shaded behind a plot

// `text` as a gnuplot string literal: single quotes, a quote doubled, and every control
// character (a newline would end the command and start another) a blank; inside single
// quotes gnuplot expands nothing else
std::string GnuplotQuote(std::string_view text);

// RFC 4648 base64 with padding (for data: URIs)
std::string Base64(std::string_view bytes);

}  // namespace seatbench::bench
