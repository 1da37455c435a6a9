#include "damper/rig_data.hpp"

#include "damper/csv_fields.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <numeric>
#include <sstream>
#include <stdexcept>

namespace seatbench::damper {

namespace {



template <class E>
E ParseUnit(std::string_view text, std::string_view quantity) {
  E unit{};
  if (!plant::EnumFromString(text, unit)) {
    throw std::invalid_argument("unknown " + std::string(quantity) + " unit '" + std::string(text) +
                                "'; known units: " + plant::EnumChoices<E>());
  }
  return unit;
}

double Median(std::vector<double> v) {
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

}  // namespace

CsvColumns ReadCsvColumns(std::istream& file, const std::string& path,
                          const std::vector<CsvColumnRequest>& columns, bool skip_bad_rows) {
  CsvColumns out;
  std::string line;
  std::size_t line_number = 0;
  bool has_header = false;
  while (std::getline(file, line)) {
    ++line_number;
    if (line_number == 1 && line.starts_with("\xEF\xBB\xBF")) line.erase(0, 3);
    const std::string_view trimmed = Trim(line);
    if (trimmed.empty() || trimmed.front() == '#') continue;
    has_header = true;
    break;
  }
  if (!has_header) throw std::invalid_argument(path + ": no header line");
  for (const auto field : SplitFields(Trim(line))) out.header.emplace_back(field);

  // requested column → field index
  std::vector<std::size_t> index(columns.size(), 0);
  out.present.assign(columns.size(), false);
  out.values.resize(columns.size());
  std::size_t needed = 0;
  for (std::size_t c = 0; c < columns.size(); ++c) {
    const auto it = std::find(out.header.begin(), out.header.end(), columns[c].name);
    if (it == out.header.end()) {
      if (!columns[c].required) continue;
      std::string list;
      for (const auto& h : out.header) list += (list.empty() ? "'" : ", '") + h + "'";
      throw std::invalid_argument(CsvWhere(path, line_number) + ": no column '" +
                                  columns[c].name + "'; the header has " + Shorten(list, 400));
    }
    index[c] = static_cast<std::size_t>(it - out.header.begin());
    out.present[c] = true;
    needed = std::max(needed, index[c] + 1);
  }

  std::vector<double> row(columns.size());
  while (std::getline(file, line)) {
    ++line_number;
    const std::string_view trimmed = Trim(line);
    if (trimmed.empty() || trimmed.front() == '#') continue;
    const std::vector<std::string_view> fields = SplitFields(trimmed);
    std::string problem;
    if (fields.size() < needed) {
      problem = "expected at least " + std::to_string(needed) + " fields, found " +
                std::to_string(fields.size());
    } else {
      for (std::size_t c = 0; c < columns.size() && problem.empty(); ++c) {
        if (!out.present[c]) continue;
        if (!ParseNumber(fields[index[c]], row[c])) {
          problem = "column '" + columns[c].name + "': '" + Shorten(fields[index[c]]) +
                    "' is not a finite number";
        }
      }
    }
    if (!problem.empty()) {
      if (!skip_bad_rows) {
        throw std::invalid_argument(CsvWhere(path, line_number) + ": " + problem +
                                    " (or skip such rows with --skip-bad-rows)");
      }
      ++out.skipped_rows;
      if (out.skipped_lines.size() < CsvColumns::kMaxListedLines) out.skipped_lines.push_back(line_number);
      continue;
    }
    for (std::size_t c = 0; c < columns.size(); ++c) {
      if (out.present[c]) out.values[c].push_back(row[c]);
    }
    out.lines.push_back(line_number);
  }
  return out;
}

double ToSi(TimeUnit u) { return u == TimeUnit::kMs ? 1e-3 : 1.0; }
double ToSi(LengthUnit u) {
  return u == LengthUnit::kCm ? 1e-2 : (u == LengthUnit::kMm ? 1e-3 : 1.0);
}
double ToSi(ForceUnit u) { return u == ForceUnit::kKn ? 1e3 : 1.0; }

TimeUnit ParseTimeUnit(std::string_view text) { return ParseUnit<TimeUnit>(text, "time"); }
LengthUnit ParseLengthUnit(std::string_view text) {
  return ParseUnit<LengthUnit>(text, "displacement");
}
ForceUnit ParseForceUnit(std::string_view text) { return ParseUnit<ForceUnit>(text, "force"); }

void RigSeries::Reserve(std::size_t n) {
  for (auto* v : {&t_s, &x_m, &xd_m_per_s, &xdd_m_per_s2, &force_n, &phi_v}) v->reserve(n);
  line.reserve(n);
}

void RigSeries::Append(const RigSeries& o, std::size_t i) {
  t_s.push_back(o.t_s[i]);
  x_m.push_back(o.x_m[i]);
  xd_m_per_s.push_back(o.xd_m_per_s[i]);
  xdd_m_per_s2.push_back(o.xdd_m_per_s2[i]);
  force_n.push_back(o.force_n[i]);
  phi_v.push_back(o.phi_v[i]);
  line.push_back(i < o.line.size() ? o.line[i] : 0);
}

double RigSeries::MeanVoltage() const {
  if (phi_v.empty()) return 0.0;
  return std::accumulate(phi_v.begin(), phi_v.end(), 0.0) / static_cast<double>(phi_v.size());
}

RigSeries ReadRigCsv(const std::string& path, const RigCsvOptions& options) {
  std::ifstream file = OpenCsv(path);
  return ReadRigCsv(file, path, options);
}

RigSeries ReadRigCsv(std::istream& file, const std::string& path, const RigCsvOptions& o) {
  const bool has_constant = o.constant_voltage_v.has_value();
  if (has_constant && !std::isfinite(*o.constant_voltage_v)) {
    throw std::invalid_argument("rig CSV: the constant voltage must be finite");
  }
  enum { kTime, kDisp, kForce, kVoltage, kVel, kAcc };
  const std::vector<CsvColumnRequest> requests{
      {o.time_col, true},
      {o.disp_col, true},
      {o.force_col, true},
      {o.voltage_col, !has_constant},
      {o.vel_col.empty() ? kDefaultVelocityColumn : o.vel_col, !o.vel_col.empty()},
      {o.acc_col.empty() ? kDefaultAccelerationColumn : o.acc_col, !o.acc_col.empty()}};
  CsvColumns csv = ReadCsvColumns(file, path, requests, o.skip_bad_rows);

  RigSeries raw;
  raw.source = path;
  RigImportReport& report = raw.report;
  report.rows_read = csv.lines.size();
  report.skipped_rows = csv.skipped_rows;
  report.skipped_lines = csv.skipped_lines;

  // SI units, and time must increase (a row that breaks it is a bad row)
  const double time_scale = ToSi(o.time_unit);
  const double length_scale = ToSi(o.length_unit);
  const double force_scale = ToSi(o.force_unit);
  const bool has_vel = csv.present[kVel];
  const bool has_acc = csv.present[kAcc];
  std::size_t previous_line = 0;
  for (std::size_t r = 0; r < csv.lines.size(); ++r) {
    const double t = csv.values[kTime][r] * time_scale;
    if (!raw.t_s.empty() && !(t > raw.t_s.back())) {
      if (!o.skip_bad_rows) {
        std::ostringstream out;
        out << CsvWhere(path, csv.lines[r]) << ": column '" << o.time_col << "': "
            << csv.values[kTime][r] << " does not increase (previous row at line " << previous_line
            << ") (or skip such rows with --skip-bad-rows)";
        throw std::invalid_argument(out.str());
      }
      ++report.skipped_rows;
      if (report.skipped_lines.size() < CsvColumns::kMaxListedLines) {
        report.skipped_lines.push_back(csv.lines[r]);
      }
      continue;
    }
    raw.t_s.push_back(t);
    raw.x_m.push_back(csv.values[kDisp][r] * length_scale);
    raw.force_n.push_back(csv.values[kForce][r] * force_scale);
    raw.phi_v.push_back(csv.present[kVoltage] ? csv.values[kVoltage][r] : *o.constant_voltage_v);
    raw.xd_m_per_s.push_back(has_vel ? csv.values[kVel][r] * length_scale : 0.0);
    raw.xdd_m_per_s2.push_back(has_acc ? csv.values[kAcc][r] * length_scale : 0.0);
    raw.line.push_back(csv.lines[r]);
    previous_line = csv.lines[r];
  }
  std::sort(report.skipped_lines.begin(), report.skipped_lines.end());
  if (raw.size() < 3) {
    throw std::invalid_argument(path + ": needs at least three usable data rows, found " +
                                std::to_string(raw.size()));
  }
  std::vector<double> steps(raw.size() - 1);
  for (std::size_t i = 1; i < raw.size(); ++i) steps[i - 1] = raw.t_s[i] - raw.t_s[i - 1];
  const double median_dt = Median(steps);
  report.sample_rate_hz = 1.0 / median_dt;
  const auto [vmin, vmax] = std::minmax_element(raw.phi_v.begin(), raw.phi_v.end());
  report.voltage_min_v = *vmin;
  report.voltage_max_v = *vmax;
  report.constant_voltage = *vmax - *vmin <= o.voltage_tolerance_v;
  report.velocity_source = has_vel ? "column '" + requests[kVel].name + "'" : "savitzky_golay";
  report.acceleration_source = has_acc ? "column '" + requests[kAcc].name + "'" : "savitzky_golay";
  if (has_vel && has_acc) return raw;

  // Savitzky–Golay per contiguous segment; a gap (skipped rows, a pause) starts a new one
  const int window = o.savitzky_golay.ResolveWindow(median_dt);
  const int order = o.savitzky_golay.order;
  report.sg_window = window;
  report.sg_order = order;
  report.sg_window_s = window * median_dt;
  report.sg_velocity_band_hz =
      SavitzkyGolayAccurateBandHz(SavitzkyGolayWeights(window, order, 1, median_dt), 1, median_dt);
  report.sg_acceleration_band_hz =
      SavitzkyGolayAccurateBandHz(SavitzkyGolayWeights(window, order, 2, median_dt), 2, median_dt);
  std::vector<std::size_t> starts{0};
  for (std::size_t i = 1; i < raw.size(); ++i) {
    const double dt = steps[i - 1];
    if (dt > 1.5 * median_dt) {
      starts.push_back(i);
    } else if (std::abs(dt - median_dt) > 0.1 * median_dt) {
      std::ostringstream out;
      out << CsvWhere(path, raw.line[i]) << ": time step " << dt
          << " s differs from the median step " << median_dt
          << " s by more than 10 %; the Savitzky-Golay differentiator needs uniform sampling "
             "(give velocity and acceleration columns, or resample the file)";
      throw std::invalid_argument(out.str());
    }
  }
  starts.push_back(raw.size());
  report.segments = starts.size() - 1;

  RigSeries series;
  series.source = path;
  series.report = report;
  series.Reserve(raw.size());
  const auto w = static_cast<std::size_t>(window);
  for (std::size_t s = 0; s + 1 < starts.size(); ++s) {
    const std::size_t begin = starts[s];
    const std::size_t end = starts[s + 1];
    if (end - begin < w) continue;
    const double dt = (raw.t_s[end - 1] - raw.t_s[begin]) / static_cast<double>(end - begin - 1);
    const std::vector<double> x(raw.x_m.begin() + static_cast<std::ptrdiff_t>(begin),
                                raw.x_m.begin() + static_cast<std::ptrdiff_t>(end));
    const SmoothedKinematics k = SavitzkyGolayKinematics(x, dt, window, order);
    for (std::size_t j = 0; j < k.xd.size(); ++j) {
      const std::size_t i = begin + k.first + j;
      series.Append(raw, i);
      if (!has_vel) series.xd_m_per_s.back() = k.xd[j];
      if (!has_acc) series.xdd_m_per_s2.back() = k.xdd[j];
    }
  }
  series.report.dropped_samples = raw.size() - series.size();
  if (series.size() < 3) {
    throw std::invalid_argument(path + ": no segment is longer than the " +
                                std::to_string(window) + "-sample Savitzky-Golay window");
  }
  return series;
}

std::pair<RigSeries, RigSeries> SplitTail(const RigSeries& series, double fraction) {
  if (!(fraction >= 0.0 && fraction < 1.0)) {
    throw std::invalid_argument("hold-out fraction must be in [0, 1)");
  }
  std::pair<RigSeries, RigSeries> parts;
  parts.first.source = series.source;
  parts.second.source = series.source + " (held-out tail)";
  parts.first.report = parts.second.report = series.report;
  if (series.size() == 0) return parts;
  const double cut =
      series.t_s.front() + (1.0 - fraction) * (series.t_s.back() - series.t_s.front());
  for (std::size_t i = 0; i < series.size(); ++i) {
    (fraction > 0.0 && series.t_s[i] >= cut ? parts.second : parts.first).Append(series, i);
  }
  return parts;
}

std::string RigCsvText(const RigSeries& s, bool with_derivatives) {
  std::string out = "time_s,displacement_m,force_n,voltage_v";
  if (with_derivatives) out += std::string(",") + kDefaultVelocityColumn + "," + kDefaultAccelerationColumn;
  out += "\n";
  char buf[32];
  auto put = [&](double v, char sep) {
    const auto result = std::to_chars(buf, buf + sizeof buf, v);
    out.append(buf, result.ptr);
    out += sep;
  };
  for (std::size_t i = 0; i < s.size(); ++i) {
    put(s.t_s[i], ',');
    put(s.x_m[i], ',');
    put(s.force_n[i], ',');
    put(s.phi_v[i], with_derivatives ? ',' : '\n');
    if (with_derivatives) {
      put(s.xd_m_per_s[i], ',');
      put(s.xdd_m_per_s2[i], '\n');
    }
  }
  return out;
}

}  // namespace seatbench::damper
