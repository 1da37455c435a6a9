#include "damper/rig_data.hpp"

#include "io/csv.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <numeric>
#include <sstream>
#include <stdexcept>
#include <tuple>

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

// the value at `fraction` of the sorted v (not empty), linear between order statistics
double Percentile(std::vector<double> v, double fraction) {
  const double position = fraction * static_cast<double>(v.size() - 1);
  const auto k = static_cast<std::size_t>(position);
  const auto kth = v.begin() + static_cast<std::ptrdiff_t>(k);
  std::nth_element(v.begin(), kth, v.end());
  if (k + 1 == v.size()) return *kth;
  const double next = *std::min_element(kth + 1, v.end());
  return *kth + (position - static_cast<double>(k)) * (next - *kth);
}

// sample index ranges [starts[s], starts[s + 1]) split where a step exceeds max_step_s
std::vector<std::size_t> SegmentStarts(const std::vector<double>& t, double max_step_s) {
  std::vector<std::size_t> starts{0};
  for (std::size_t i = 1; i < t.size(); ++i) {
    if (t[i] - t[i - 1] > max_step_s) starts.push_back(i);
  }
  starts.push_back(t.size());
  return starts;
}

// a segment's uniform step (t_last − t_first)/(n − 1), for n ≥ 2
double SegmentStep(const std::vector<double>& t, std::size_t begin, std::size_t end) {
  return (t[end - 1] - t[begin]) / static_cast<double>(end - begin - 1);
}

// the first sample more than half a step off its segment's grid, if any
struct OffGrid {
  std::size_t index = 0, begin = 0, end = 0;
  double step_s = 0.0;
};

// the segments, nominal rate, steps and jitter of strictly increasing times t (≥ 2 samples)
std::vector<std::size_t> AnalyseTiming(const std::vector<double>& t, RigImportReport& report,
                                       std::optional<OffGrid>& off_grid) {
  std::vector<double> steps(t.size() - 1);
  for (std::size_t i = 1; i < t.size(); ++i) steps[i - 1] = t[i] - t[i - 1];
  // the gap threshold from the median step, then from the pooled step it gives
  double step_s = Percentile(steps, 0.5);
  std::vector<std::size_t> starts;
  for (int pass = 0; pass < 2; ++pass) {
    starts = SegmentStarts(t, 1.5 * step_s);
    double span = 0.0, count = 0.0;
    for (std::size_t s = 0; s + 1 < starts.size(); ++s) {
      span += t[starts[s + 1] - 1] - t[starts[s]];
      count += static_cast<double>(starts[s + 1] - starts[s] - 1);
    }
    step_s = span / count;  // count > 0: the shortest step is below either threshold
  }
  report.sample_rate_hz = 1.0 / step_s;
  report.time_step_min_s = report.time_step_max_s = step_s;
  report.time_jitter_max_s = 0.0;
  off_grid.reset();
  for (std::size_t s = 0; s + 1 < starts.size(); ++s) {
    const std::size_t begin = starts[s], end = starts[s + 1];
    if (end - begin < 2) continue;
    const double dt = SegmentStep(t, begin, end);
    for (std::size_t i = begin + 1; i < end; ++i) {
      report.time_step_min_s = std::min(report.time_step_min_s, steps[i - 1]);
      report.time_step_max_s = std::max(report.time_step_max_s, steps[i - 1]);
      const double deviation =
          std::abs(t[i] - (t[begin] + static_cast<double>(i - begin) * dt));
      report.time_jitter_max_s = std::max(report.time_jitter_max_s, deviation);
      if (deviation > 0.5 * dt && !off_grid) off_grid = OffGrid{i, begin, end, dt};
    }
  }
  return starts;
}

}  // namespace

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
  std::istringstream file = io::OpenCsv(path);
  return ReadRigCsv(file, path, options);
}

RigSeries ReadRigCsv(std::istream& file, const std::string& path, const RigCsvOptions& o) {
  const bool has_constant = o.constant_voltage_v.has_value();
  if (has_constant && !std::isfinite(*o.constant_voltage_v)) {
    throw std::invalid_argument("rig CSV: the constant voltage must be finite");
  }
  enum { kTime, kDisp, kForce, kVoltage, kVel, kAcc };
  const std::vector<io::CsvColumnRequest> requests{
      {o.time_col, true},
      {o.disp_col, true},
      {o.force_col, true},
      {o.voltage_col, !has_constant},
      {o.vel_col.empty() ? kDefaultVelocityColumn : o.vel_col, !o.vel_col.empty()},
      {o.acc_col.empty() ? kDefaultAccelerationColumn : o.acc_col, !o.acc_col.empty()}};
  io::CsvColumns csv = io::ReadCsvColumns(file, path, requests, o.skip_bad_rows, " (or skip such rows with --skip-bad-rows)");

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
    const double x = csv.values[kDisp][r] * length_scale;
    const double f = csv.values[kForce][r] * force_scale;
    const double v = has_vel ? csv.values[kVel][r] * length_scale : 0.0;
    const double a = has_acc ? csv.values[kAcc][r] * length_scale : 0.0;
    // time must increase; magnitudes no damper rig records mean a wrong column or unit, said
    // here rather than as a fit that overflows (limits Assumed, README "Inputs and errors")
    std::ostringstream problem;
    if (!raw.t_s.empty() && !(t > raw.t_s.back())) {
      problem << "column '" << o.time_col << "': " << csv.values[kTime][r] << " does not increase (previous row at line "
              << previous_line << ")";
    }
    for (const auto& [what, value, limit, unit] :
         {std::tuple{"displacement", x, kMaxRigStrokeM, "m"}, std::tuple{"force", f, kMaxRigForceN, "N"},
          std::tuple{"velocity", v, kMaxRigVelocityMPerS, "m/s"},
          std::tuple{"acceleration", a, kMaxRigAccelMPerS2, "m/s^2"}}) {
      if (problem.tellp() > 0 || std::abs(value) <= limit) continue;
      problem << what << " " << value << " " << unit << " is beyond the " << limit << " " << unit
              << " of any damper rig; check the column and its unit (--disp-unit, --force-unit)";
    }
    if (problem.tellp() > 0) {
      if (!o.skip_bad_rows) {
        throw std::invalid_argument(io::CsvWhere(path, csv.lines[r]) + ": " + problem.str() +
                                    " (or skip such rows with --skip-bad-rows)");
      }
      ++report.skipped_rows;
      if (report.skipped_lines.size() < io::CsvColumns::kMaxListedLines) {
        report.skipped_lines.push_back(csv.lines[r]);
      }
      continue;
    }
    raw.t_s.push_back(t);
    raw.x_m.push_back(x);
    raw.force_n.push_back(f);
    raw.phi_v.push_back(csv.present[kVoltage] ? csv.values[kVoltage][r] : *o.constant_voltage_v);
    raw.xd_m_per_s.push_back(v);
    raw.xdd_m_per_s2.push_back(a);
    raw.line.push_back(csv.lines[r]);
    previous_line = csv.lines[r];
  }
  std::sort(report.skipped_lines.begin(), report.skipped_lines.end());
  if (raw.size() < 3) {
    throw std::invalid_argument(path + ": needs at least three usable data rows, found " +
                                std::to_string(raw.size()));
  }
  std::optional<OffGrid> off_grid;
  const std::vector<std::size_t> starts = AnalyseTiming(raw.t_s, report, off_grid);
  if (!(report.sample_rate_hz >= kMinRigRateHz && report.sample_rate_hz <= kMaxRigRateHz)) {
    std::ostringstream out;
    out << path << ": the time column '" << o.time_col << "' steps by " << 1.0 / report.sample_rate_hz
        << " s, a sample rate of " << report.sample_rate_hz << " Hz, outside the " << kMinRigRateHz << " Hz to "
        << kMaxRigRateHz << " Hz a rig records at; check the column and --time-unit";
    throw std::invalid_argument(out.str());
  }
  const auto [vmin, vmax] = std::minmax_element(raw.phi_v.begin(), raw.phi_v.end());
  report.voltage_min_v = *vmin;
  report.voltage_max_v = *vmax;
  report.voltage_p999_v = CommandPercentile(raw, kRobustCommandFraction);
  report.negative_voltage_samples = static_cast<std::size_t>(
      std::count_if(raw.phi_v.begin(), raw.phi_v.end(), [](double v) { return v < 0.0; }));
  report.constant_voltage = *vmax - *vmin <= o.voltage_tolerance_v;
  report.velocity_source = has_vel ? "column '" + requests[kVel].name + "'" : kSavitzkyGolaySource;
  report.acceleration_source =
      has_acc ? "column '" + requests[kAcc].name + "'" : kSavitzkyGolaySource;
  report.clipped_runs = FindClippedRuns(raw, o.clipped_min_run);

  // the kept stretches: the timing segments, split around excluded clipped runs
  std::vector<bool> excluded(raw.size(), false);
  if (o.exclude_clipped) {
    for (const ClippedRun& run : report.clipped_runs) {
      if (run.samples == raw.size()) continue;  // a dead channel: nothing would be left
      std::fill_n(excluded.begin() + static_cast<std::ptrdiff_t>(run.first_index), run.samples,
                  true);
    }
  }
  report.excluded_clipped_samples =
      static_cast<std::size_t>(std::count(excluded.begin(), excluded.end(), true));
  std::vector<std::pair<std::size_t, std::size_t>> stretches;
  for (std::size_t s = 0; s + 1 < starts.size(); ++s) {
    for (std::size_t i = starts[s]; i < starts[s + 1];) {
      const std::size_t begin = i;
      while (i < starts[s + 1] && !excluded[i]) ++i;
      if (i > begin) stretches.emplace_back(begin, i);
      while (i < starts[s + 1] && excluded[i]) ++i;
    }
  }
  report.segments = stretches.size();

  // Savitzky–Golay per stretch, on its segment's uniform grid
  const bool derive = !(has_vel && has_acc);
  int window = 0;
  if (derive) {
    if (off_grid) {
      const std::size_t i = off_grid->index, begin = off_grid->begin;
      const double grid_t = raw.t_s[begin] + static_cast<double>(i - begin) * off_grid->step_s;
      std::ostringstream out;
      out << io::CsvWhere(path, raw.line[i]) << ": time " << raw.t_s[i] << " s is "
          << std::round(100.0 * std::abs(raw.t_s[i] - grid_t) / off_grid->step_s) / 100.0
          << " steps off the uniform grid of its segment (lines " << raw.line[begin] << " to "
          << raw.line[off_grid->end - 1] << ", step " << off_grid->step_s
          << " s; the step to this line is " << raw.t_s[i] - raw.t_s[i - 1]
          << " s); the Savitzky-Golay differentiator needs every sample within half a step of "
             "the grid, which rounded time stamps meet and a drifting or changing clock does "
             "not: give velocity and acceleration columns, or resample the file to a uniform "
             "time base";
      throw std::invalid_argument(out.str());
    }
    const double step_s = 1.0 / report.sample_rate_hz;
    window = o.savitzky_golay.ResolveWindow(step_s);
    const int order = o.savitzky_golay.order;
    report.sg_window = window;
    report.sg_order = order;
    report.sg_window_s = window * step_s;
    report.sg_velocity_band_hz =
        SavitzkyGolayAccurateBandHz(SavitzkyGolayWeights(window, order, 1, step_s), 1, step_s);
    report.sg_acceleration_band_hz =
        SavitzkyGolayAccurateBandHz(SavitzkyGolayWeights(window, order, 2, step_s), 2, step_s);
  }

  RigSeries series;
  series.source = path;
  series.report = report;
  series.Reserve(raw.size());
  const auto w = static_cast<std::size_t>(window);
  for (const auto& [begin, end] : stretches) {
    if (!derive) {
      for (std::size_t i = begin; i < end; ++i) series.Append(raw, i);
      continue;
    }
    if (end - begin < w) continue;
    const auto segment = std::upper_bound(starts.begin(), starts.end(), begin) - 1;
    const double dt = SegmentStep(raw.t_s, *segment, *(segment + 1));
    const std::vector<double> x(raw.x_m.begin() + static_cast<std::ptrdiff_t>(begin),
                                raw.x_m.begin() + static_cast<std::ptrdiff_t>(end));
    const SmoothedKinematics k = SavitzkyGolayKinematics(x, dt, window, report.sg_order);
    for (std::size_t j = 0; j < k.xd.size(); ++j) {
      const std::size_t i = begin + k.first + j;
      series.Append(raw, i);
      if (!has_vel) series.xd_m_per_s.back() = k.xd[j];
      if (!has_acc) series.xdd_m_per_s2.back() = k.xdd[j];
    }
  }
  series.report.dropped_samples = raw.size() - report.excluded_clipped_samples - series.size();
  if (series.size() < 3) {
    std::string why = derive ? "no segment is longer than the " + std::to_string(window) +
                                   "-sample Savitzky-Golay window"
                             : "fewer than three samples are left";
    if (report.excluded_clipped_samples > 0) {
      why += " after excluding " + std::to_string(report.excluded_clipped_samples) +
             " clipped samples";
    }
    throw std::invalid_argument(path + ": " + why);
  }
  return series;
}

std::vector<ClippedRun> FindClippedRuns(const RigSeries& s, std::size_t min_run) {
  if (min_run < 2) {
    throw std::invalid_argument("FindClippedRuns: min_run = " + std::to_string(min_run) +
                                " must be at least 2");
  }
  const auto measured = [](const std::string& source) { return source != kSavitzkyGolaySource; };
  const std::tuple<const char*, const std::vector<double>*, bool> channels[] = {
      {"displacement", &s.x_m, true},
      {"force", &s.force_n, true},
      {"velocity", &s.xd_m_per_s, measured(s.report.velocity_source)},
      {"acceleration", &s.xdd_m_per_s2, measured(s.report.acceleration_source)}};
  const auto line = [&](std::size_t i) { return i < s.line.size() ? s.line[i] : 0; };
  std::vector<ClippedRun> runs;
  for (const auto& [name, values, searched] : channels) {
    const std::vector<double>& x = *values;
    if (!searched || x.empty()) continue;
    const auto [lo, hi] = std::minmax_element(x.begin(), x.end());
    const double tolerance = 1e-3 * (*hi - *lo);
    for (std::size_t begin = 0; begin < x.size();) {
      std::size_t end = begin + 1;
      while (end < x.size() && x[end] == x[begin]) ++end;
      if (end - begin >= min_run) {
        ClippedRun& run = runs.emplace_back();
        run.channel = name;
        run.value = x[begin];
        run.clipped = *hi > *lo && (x[begin] >= *hi - tolerance || x[begin] <= *lo + tolerance);
        run.first_index = begin;
        run.samples = end - begin;
        run.first_line = line(begin);
        run.last_line = line(end - 1);
      }
      begin = end;
    }
  }
  return runs;
}

double CommandPercentile(const std::vector<const RigSeries*>& data, double fraction) {
  if (!(fraction >= 0.0 && fraction <= 1.0)) {
    throw std::invalid_argument("CommandPercentile: fraction = " + std::to_string(fraction) +
                                " must be in [0, 1]");
  }
  std::vector<double> phi;
  for (const RigSeries* s : data) phi.insert(phi.end(), s->phi_v.begin(), s->phi_v.end());
  if (phi.empty()) throw std::invalid_argument("CommandPercentile: no command samples");
  return Percentile(std::move(phi), fraction);
}

double CommandPercentile(const RigSeries& series, double fraction) {
  return CommandPercentile(std::vector<const RigSeries*>{&series}, fraction);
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

BlockSplit SplitBlock(const RigSeries& series, int b, int blocks) {
  if (!(blocks >= 2 && b >= 0 && b < blocks)) {
    throw std::invalid_argument("block " + std::to_string(b) + " of " + std::to_string(blocks) +
                                ": expected at least 2 blocks and a block among them");
  }
  BlockSplit parts;
  const std::string name = "block " + std::to_string(b + 1) + "/" + std::to_string(blocks) + ")";
  parts.before.source = series.source + " (before " + name;
  parts.block.source = series.source + " (" + name;
  parts.after.source = series.source + " (after " + name;
  parts.before.report = parts.block.report = parts.after.report = series.report;
  if (series.size() == 0) return parts;
  const double t0 = series.t_s.front(), span = series.t_s.back() - t0;
  const double lo = t0 + span * b / blocks, hi = t0 + span * (b + 1) / blocks;
  for (std::size_t i = 0; i < series.size(); ++i) {
    const double t = series.t_s[i];
    // the last block keeps the last sample
    const bool in = t >= lo && (t < hi || b + 1 == blocks);
    if (in && parts.block.size() == 0) parts.first = i;
    (in ? parts.block : t < lo ? parts.before : parts.after).Append(series, i);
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
