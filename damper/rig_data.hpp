#pragma once
// Damper test-rig data (SPEC §3.4): a CSV file with a header, one row per sample, read into
// SI units. Columns are found by name (defaults time_s, displacement_m, force_n, voltage_v,
// and velocity_m_per_s / acceleration_m_per_s2 when present). Velocity and acceleration are
// taken from columns when there are any, else derived from the displacement by a
// Savitzky–Golay differentiator whose window, order and accurate band are reported.
#include <cstddef>
#include <iosfwd>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "damper/savitzky_golay.hpp"
#include "plant/parameter.hpp"

namespace seatbench::damper {

// ---- a small strict CSV reader (numeric columns by header name) ----

struct CsvColumnRequest {
  std::string name;
  bool required = true;
};

struct CsvColumns {
  std::vector<std::string> header;
  // one vector per request, in request order; empty for an absent optional column
  std::vector<std::vector<double>> values;
  std::vector<bool> present;
  std::vector<std::size_t> lines;  // file line number (1-based) of each kept row
  std::size_t skipped_rows = 0;
  std::vector<std::size_t> skipped_lines;  // the first kMaxListedLines skipped
  static constexpr std::size_t kMaxListedLines = 20;
};

// Reads the requested numeric columns of comma-separated text. The header is the first line
// that is neither blank nor a '#' comment (a UTF-8 BOM and surrounding double quotes are
// stripped); blank and comment lines are ignored. A row with too few fields or a value that
// is not a finite number throws std::invalid_argument "<source>: line N: …", or is skipped
// and counted when skip_bad_rows.
CsvColumns ReadCsvColumns(std::istream& in, const std::string& source,
                          const std::vector<CsvColumnRequest>& columns, bool skip_bad_rows);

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
};

inline constexpr const char* kDefaultVelocityColumn = "velocity_m_per_s";
inline constexpr const char* kDefaultAccelerationColumn = "acceleration_m_per_s2";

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
  std::size_t segments = 1;              // contiguous stretches (a gap starts a new one)
  std::size_t dropped_samples = 0;       // window edges and segments shorter than the window
  double sample_rate_hz = 0.0;           // from the median time step
  double voltage_min_v = 0.0;
  double voltage_max_v = 0.0;
  bool constant_voltage = true;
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

// the samples before and from the time t_first + (1 − fraction)·span, for a time-contiguous
// hold-out (fraction in [0, 1))
std::pair<RigSeries, RigSeries> SplitTail(const RigSeries& series, double fraction);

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
