#pragma once
// Damper test-rig data (docs/model.md §3.4): a CSV file with a header, one row per sample, read into
// SI units. Columns are found by name (defaults time_s, displacement_m, force_n, voltage_v,
// and velocity_m_per_s / acceleration_m_per_s2 when present). Velocity and acceleration are
// taken from columns when there are any, else derived from the displacement by a
// Savitzky–Golay differentiator whose window, order and accurate band are reported.
//
// Timing. A time step longer than 1.5 nominal steps is a gap (lost rows, a pause) and starts
// a new segment. The nominal step is the pooled Σ(t_last − t_first) / Σ(n − 1) over the
// segments, not the median step, which rounded time stamps bias: the NEES rig file, sampled at
// 3004.8 Hz, has steps that read 0.3 or 0.4 ms, so its median step says 3333 Hz. The gap
// threshold is first 1.5 median steps, then once more 1.5 nominal steps. Each segment of
// n samples has the uniform grid t_first + i·dt, dt = (t_last − t_first)/(n − 1); the jitter
// is the largest distance of a sample from its segment's grid.
//
// Uniform sampling rule (Savitzky–Golay only; velocity and acceleration columns need none):
// every sample must lie within half a step of its segment's grid, and the segment is then
// differentiated on that grid. Within half a step each time stamp still names its sample
// unambiguously, which is what rounded or jittered stamps of a uniformly clocked acquisition
// look like (the NEES file: 0.27 steps). A clock whose rate drifts or changes runs off the grid
// and the file is refused, naming the first such line. Time always strictly increases (a row
// that breaks it is a bad row), so no step is ≤ 0.
//
// Held channels (FindClippedRuns). A run of at least clipped_min_run exactly equal
// consecutive values in a measured channel is reported: "clipped" at the channel's extreme
// (a saturated sensor or amplifier), "pinned" elsewhere (a stuck or dropped-out channel).
// exclude_clipped drops the samples of every held run, clipped or pinned (a sensor held at a
// value it does not reach at its limit is as wrong: a pinned acceleration mid-range), but not a
// channel that never changes; a removed stretch splits its segment as a gap does, so no
// derivative is taken across it.
#include <cstddef>
#include <iosfwd>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "damper/savitzky_golay.hpp"
#include "io/csv.hpp"
#include "plant/parameter.hpp"

namespace seatbench::damper {

// what a damper rig records, at most (Assumed; beyond it a column or unit is wrong): strokes of
// 1 m, forces of 10 MN, 100 m/s, 1e6 m/s^2, sampled at 1 Hz to 10 MHz
inline constexpr double kMaxRigStrokeM = 1.0;
inline constexpr double kMaxRigForceN = 1e7;
inline constexpr double kMaxRigVelocityMPerS = 100.0;
inline constexpr double kMaxRigAccelMPerS2 = 1e6;
inline constexpr double kMinRigRateHz = 1.0;
inline constexpr double kMaxRigRateHz = 1e7;

// ---- units ----

enum class TimeUnit { kS, kMs };
enum class LengthUnit { kM, kCm, kMm };
enum class ForceUnit { kN, kKn };

double ToSi(TimeUnit u);
double ToSi(LengthUnit u);
double ToSi(ForceUnit u);

// "mm" → LengthUnit::kMm etc.; throws "unknown <quantity> unit '<text>'; known units: …"
TimeUnit ParseTimeUnit(std::string_view text);
LengthUnit ParseLengthUnit(std::string_view text);
ForceUnit ParseForceUnit(std::string_view text);

// ---- rig files ----

// The default shortest held run. In the NEES rig file (3004.8 Hz, 74068 rows) the longest run
// of identical consecutive values is 7 samples (acceleration and voltage; force 5, displacement
// 3): ADC quantisation of a slow signal. 20 keeps a margin of about 3 over that, and is well
// below the held stretches another NEES test has (force 217 samples, acceleration 406).
inline constexpr std::size_t kDefaultClippedMinRun = 20;

struct RigCsvOptions {
  std::string time_col = "time_s";
  std::string disp_col = "displacement_m";
  std::string force_col = "force_n";
  std::string voltage_col = "voltage_v";
  // empty: the default name is used when the file has it, else the quantity is derived
  std::string vel_col;
  std::string acc_col;
  // the voltage of a file without a voltage column (with one, the column wins)
  std::optional<double> constant_voltage_v;
  TimeUnit time_unit = TimeUnit::kS;
  // displacement, and velocity and acceleration columns per second (squared)
  LengthUnit length_unit = LengthUnit::kM;
  ForceUnit force_unit = ForceUnit::kN;
  bool skip_bad_rows = false;
  SavitzkyGolayOptions savitzky_golay;
  // a file whose voltage spans at most this is a constant-voltage file
  double voltage_tolerance_v = 0.02;
  // the shortest run of identical values reported by FindClippedRuns
  std::size_t clipped_min_run = kDefaultClippedMinRun;
  // drop the samples of held runs, clipped or pinned (a channel that never changes is kept)
  bool exclude_clipped = false;
};

inline constexpr const char* kDefaultVelocityColumn = "velocity_m_per_s";
inline constexpr const char* kDefaultAccelerationColumn = "acceleration_m_per_s2";
// RigImportReport::velocity_source / acceleration_source of a derived quantity
inline constexpr const char* kSavitzkyGolaySource = "savitzky_golay";

// a run of identical consecutive values in one channel (FindClippedRuns)
struct ClippedRun {
  std::string channel;  // "displacement", "force", "velocity" or "acceleration"
  bool clipped = false;  // at the channel's maximum or minimum; false: pinned elsewhere
  double value = 0.0;    // the held value, SI units
  std::size_t first_index = 0;  // index of the first sample in the series searched
  std::size_t samples = 0;
  std::size_t first_line = 0;  // file lines of the first and last sample (0 for synthetic data)
  std::size_t last_line = 0;
};

// how a file was turned into samples (reported by `seatbench identify`)
struct RigImportReport {
  std::size_t rows_read = 0;     // data rows kept by the CSV reader
  std::size_t skipped_rows = 0;  // bad rows skipped (missing or non-numeric values,
                                 // time not increasing)
  std::vector<std::size_t> skipped_lines;  // the first few
  std::string velocity_source;             // "column '<name>'" or "savitzky_golay"
  std::string acceleration_source;
  int sg_window = 0;  // 0 when nothing was derived
  int sg_order = 0;
  double sg_window_s = 0.0;
  double sg_velocity_band_hz = 0.0;      // gain within 1 % of the ideal derivative below this
  double sg_acceleration_band_hz = 0.0;
  std::size_t segments = 1;  // contiguous stretches (a gap or an excluded clipped run starts one)
  std::size_t dropped_samples = 0;  // window edges and segments shorter than the window
  double sample_rate_hz = 0.0;      // 1 / the nominal step (pooled over segments, see above)
  double time_step_min_s = 0.0;     // the shortest and longest step within segments
  double time_step_max_s = 0.0;
  double time_jitter_max_s = 0.0;   // the largest distance of a sample from its segment's grid
  double voltage_min_v = 0.0;
  double voltage_max_v = 0.0;
  double voltage_p999_v = 0.0;      // CommandPercentile(…, kRobustCommandFraction)
  std::size_t negative_voltage_samples = 0;
  bool constant_voltage = true;
  // every held run, clipped or pinned, in the file's usable rows (first_index counts those
  // rows, before any sample is dropped)
  std::vector<ClippedRun> clipped_runs;
  std::size_t excluded_clipped_samples = 0;  // dropped by exclude_clipped
};

// one file's samples in SI units
struct RigSeries {
  std::string source;
  std::vector<double> t_s, x_m, xd_m_per_s, xdd_m_per_s2, force_n, phi_v;
  std::vector<std::size_t> line;  // file line of each sample (0 for synthetic data)
  RigImportReport report;

  std::size_t size() const { return t_s.size(); }
  void Reserve(std::size_t n);
  void Append(const RigSeries& other, std::size_t i);  // sample i of other
  // mean voltage (the voltage of a constant-voltage file)
  double MeanVoltage() const;
};

// throws std::invalid_argument naming the file for an unreadable file or bad content
RigSeries ReadRigCsv(const std::string& path, const RigCsvOptions& options);
// the same from a stream; `source` names it in messages
RigSeries ReadRigCsv(std::istream& in, const std::string& source, const RigCsvOptions& options);

// The runs of at least min_run (≥ 2) exactly equal consecutive values in displacement, force,
// and velocity and acceleration unless derived (source kSavitzkyGolaySource: a smoothed
// derivative repeats only what the displacement does), channel by channel in file order. A run
// is clipped when its value is within 1e-3 of the channel's range of its maximum or minimum
// over the series, and pinned otherwise; a channel that never changes is pinned (a dead
// channel, not a saturated one). The command voltage is not searched: it is the rig's
// set-point, held on purpose in constant and stepped tests (a stepped test holds its highest
// level for seconds), and a held command is still the command the damper received.
std::vector<ClippedRun> FindClippedRuns(const RigSeries& series,
                                        std::size_t min_run = kDefaultClippedMinRun);

// The fraction of the command samples, pooled over files, at or below the returned voltage
// (linear between order statistics; fraction in [0, 1]: 0 the minimum, 1 the maximum).
// A robust φ_max: the 99.9th percentile ignores a spike of fewer than 0.1 % of the samples
// (the NEES file: a 2.69 V spike over a 2.255 V on-level). Throws for no samples.
double CommandPercentile(const std::vector<const RigSeries*>& data, double fraction);
double CommandPercentile(const RigSeries& series, double fraction);
inline constexpr double kRobustCommandFraction = 0.999;

// the samples before and from the time t_first + (1 − fraction)·span, for a time-contiguous
// hold-out (fraction in [0, 1))
std::pair<RigSeries, RigSeries> SplitTail(const RigSeries& series, double fraction);

// block b of `blocks` equal time spans of a series (a blocked k-fold: neighbouring samples are
// not independent, so a fold holds out a contiguous stretch), and the samples before and
// after it (0 ≤ b < blocks, blocks ≥ 2)
struct BlockSplit {
  RigSeries before, block, after;
  std::size_t first = 0;  // the block's first sample in the series
};
BlockSplit SplitBlock(const RigSeries& series, int b, int blocks);

// CSV text of rig samples in the reader's default columns (with velocity and acceleration
// columns when with_derivatives); reading it back gives the same values
std::string RigCsvText(const RigSeries& series, bool with_derivatives);

}  // namespace seatbench::damper

namespace seatbench::plant {
template <>
struct EnumNames<damper::TimeUnit> {
  static constexpr std::pair<damper::TimeUnit, std::string_view> kTable[] = {
      {damper::TimeUnit::kS, "s"}, {damper::TimeUnit::kMs, "ms"}};
};
template <>
struct EnumNames<damper::LengthUnit> {
  static constexpr std::pair<damper::LengthUnit, std::string_view> kTable[] = {
      {damper::LengthUnit::kM, "m"}, {damper::LengthUnit::kCm, "cm"}, {damper::LengthUnit::kMm, "mm"}};
};
template <>
struct EnumNames<damper::ForceUnit> {
  static constexpr std::pair<damper::ForceUnit, std::string_view> kTable[] = {
      {damper::ForceUnit::kN, "N"}, {damper::ForceUnit::kKn, "kN"}};
};
}  // namespace seatbench::plant
