#include "bench/report/residual_figures.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "analysis/inference.hpp"
#include "analysis/welch_psd.hpp"
#include "bench/report/gnuplot.hpp"
#include "io/format.hpp"

namespace seatbench::bench {

namespace dm = damper;

namespace {

constexpr double kLowFraction = 0.05, kHighFraction = 0.95;  // of the command: the low and high levels
constexpr std::size_t kMinBinSamples = 20;  // a bin (or a mid level) with fewer says nothing
constexpr const char* kLevelNames[] = {"low", "mid", "high"};
constexpr std::size_t kLoopSamplesPerLevel = 3000;  // enough to see a loop, few enough to plot
constexpr std::size_t kVelocityBins = 25;
constexpr std::size_t kCommandBins = 12;
constexpr std::size_t kPsdSegment = 1024;  // samples, or a quarter of a shorter file

// one sample of a file with the chosen model's force
struct ResidualSample {
  double velocity, command, measured, model;
  double residual() const { return measured - model; }
};

std::vector<ResidualSample> Pooled(const IdentifyStudy& s, std::size_t model) {
  std::vector<ResidualSample> out;
  for (const EvaluatedFile& e : s.evaluated) {
    const dm::RigSeries& r = *e.series;
    for (std::size_t i = 0; i < r.size(); ++i) {
      out.push_back({r.xd_m_per_s[i], r.phi_v[i], r.force_n[i], e.forces[model][i]});
    }
  }
  return out;
}

// the residual's mean and RMS in equal bins of `key` over [lo, hi]; bins of fewer than
// kMinBinSamples samples left out
std::string BinnedCsv(const std::vector<ResidualSample>& samples, double (*key)(const ResidualSample&), double lo,
                      double hi, std::size_t bins, const std::string& key_column) {
  std::vector<std::size_t> count(bins, 0);
  std::vector<double> sum(bins, 0.0), sum2(bins, 0.0);
  const double width = (hi - lo) / static_cast<double>(bins);
  for (const ResidualSample& x : samples) {
    const double k = key(x);
    if (!(k >= lo && k <= hi)) continue;
    const auto b = width > 0.0 ? std::min(bins - 1, static_cast<std::size_t>((k - lo) / width)) : 0;
    ++count[b];
    sum[b] += x.residual();
    sum2[b] += x.residual() * x.residual();
  }
  std::string out = key_column + ",samples,residual_mean_n,residual_rms_n\n";
  for (std::size_t b = 0; b < bins; ++b) {
    if (count[b] < kMinBinSamples) continue;
    const auto n = static_cast<double>(count[b]);
    out += io::FormatNumber(lo + (static_cast<double>(b) + 0.5) * width, 6) + "," + std::to_string(count[b]) + "," +
           io::FormatNumber(sum[b] / n, 6) + "," + io::FormatNumber(std::sqrt(sum2[b] / n), 6) + "\n";
  }
  return out;
}

// the residual's and the measured force's Welch PSD on one file
std::string PsdCsv(const dm::RigSeries& r, const std::vector<double>& model, std::string& note) {
  std::string out = "frequency_hz,residual_psd_n2_per_hz,measured_psd_n2_per_hz\n";
  std::size_t segment = std::min(kPsdSegment, r.size() / 4);
  segment -= segment % 2;
  if (segment < 16 || !(r.report.sample_rate_hz > 0.0)) {
    note = "too short for a spectrum";
    return out;
  }
  std::vector<double> residual(r.size());
  for (std::size_t i = 0; i < r.size(); ++i) residual[i] = r.force_n[i] - model[i];
  const analysis::WelchPsd welch(segment);
  const analysis::Psd pr = welch.Compute(residual, r.report.sample_rate_hz);
  const analysis::Psd pm = welch.Compute(r.force_n, r.report.sample_rate_hz);
  for (std::size_t k = 1; k < pr.frequency_hz.size(); ++k) {  // bin 0 holds the removed means
    out += io::FormatNumber(pr.frequency_hz[k], 6) + "," + io::FormatNumber(pr.density[k], 6) + "," +
           io::FormatNumber(pm.density[k], 6) + "\n";
  }
  note = io::FormatNumber(static_cast<double>(segment), 6) + "-sample segments (" +
         io::FormatWith("%.3g", pr.df_hz) + " Hz resolution), " + std::to_string(pr.segment_count) + " averaged";
  return out;
}

std::string ResidualScript(const std::vector<std::string>& levels) {
  std::ostringstream gp;
  gp << FigureStart(FigureFormat::kPng, "residuals.png", 1500, 900) << "set datafile separator ','\n"
     << "set key top left\nset multiplot layout 2,3 title 'where the model fails: residual = measured - model'\n";
  for (std::size_t l = 0; l < 3; ++l) {
    gp << "set title " << GnuplotQuote(l < levels.size() ? levels[l] : "(no level)") << "\n"
       << "set xlabel 'velocity (m/s)'\nset ylabel 'force (N)'\n";
    if (l < levels.size()) {
      gp << "plot 'loops_by_command.csv' every ::1 using ($1==" << l + 1 << "?$3:1/0):4 with points pt 7 ps 0.3 lc rgb '"
         << kFigureReference << "' title 'measured', '' every ::1 using ($1==" << l + 1
         << "?$3:1/0):5 with points pt 7 ps 0.3 lc rgb '" << kFigurePalette[0] << "' title 'model'\n";
    } else {
      gp << "set label 1 'no data' at graph 0.5,0.5 center\nplot 1/0 notitle\nunset label 1\n";
    }
  }
  gp << "set title 'PSD'\nset logscale xy\nset format y '%.0e'\nset xlabel 'frequency (Hz)'\n"
     << "set ylabel 'PSD (N^2/Hz)'\nplot 'psd.csv' every ::1 using 1:3 with lines lw 1 lc rgb '" << kFigureReference
     << "' title 'measured force', '' every ::1 using 1:2 with lines lw 2 lc rgb '" << kFigurePalette[3]
     << "' title 'residual'\nunset logscale\nset format y '%g'\n";
  for (const auto& [file, label] : {std::pair{"vs_velocity.csv", "velocity (m/s)"}, std::pair{"vs_command.csv", "command (V)"}}) {
    gp << "set title 'residual against " << (std::string(file) == "vs_velocity.csv" ? "velocity" : "command")
       << "'\nset xlabel '" << label << "'\nset ylabel 'residual (N)'\nplot '" << file
       << "' every ::1 using 1:3 with linespoints pt 7 ps 0.5 lw 2 lc rgb '" << kFigurePalette[3]
       << "' title 'mean', '' every ::1 using 1:4 with linespoints pt 7 ps 0.5 lw 1 lc rgb '" << kFigurePalette[0]
       << "' title 'RMS', 0 with lines lc rgb '" << kFigureReference << "' notitle\n";
  }
  gp << "unset multiplot\n";
  return gp.str();
}

}  // namespace

ResidualFigures RenderResidualFigures(const IdentifyStudy& s, std::ostream* gnuplot_log) {
  ResidualFigures out;
  if (s.evaluated.empty() || s.ranking.empty()) return out;
  const std::size_t model = s.ranking.front().model;
  const std::string name = s.fits[model].model;
  const std::vector<ResidualSample> samples = Pooled(s, model);
  if (samples.empty()) return out;

  // three command levels of the pooled data, each with the samples near it
  std::vector<const dm::RigSeries*> series;
  for (const EvaluatedFile& e : s.evaluated) series.push_back(e.series);
  const double lo = dm::CommandPercentile(series, 0.0), hi = dm::CommandPercentile(series, 1.0);
  const double tol = std::max(0.025 * (hi - lo), 1e-9);
  // low and high: the 5th and 95th percentile; mid: the median of the commands between them
  // (an on/off test has few: then half way)
  const double low = dm::CommandPercentile(series, kLowFraction);
  const double high = dm::CommandPercentile(series, kHighFraction);
  std::vector<double> between;
  for (const ResidualSample& x : samples) {
    if (x.command > low + tol && x.command < high - tol) between.push_back(x.command);
  }
  const double mid = between.size() >= kMinBinSamples ? analysis::Quantile(between, 0.5) : 0.5 * (low + high);
  // a level with fewer than kMinBinSamples samples near it (the middle of an on/off test) says
  // nothing: its plot says "no data" instead
  std::vector<double> levels;
  for (const double level : {low, mid, high}) {
    const auto near = std::count_if(samples.begin(), samples.end(),
                                    [&](const ResidualSample& x) { return std::abs(x.command - level) <= tol; });
    if (static_cast<std::size_t>(near) < kMinBinSamples) continue;
    if (levels.empty() || level - levels.back() > tol) levels.push_back(level);
  }
  std::string loops = "level,command_v,velocity_m_per_s,force_measured_n,force_model_n,residual_n\n";
  std::vector<std::string> titles;
  for (std::size_t l = 0; l < levels.size(); ++l) {
    std::size_t n = 0;
    for (const ResidualSample& x : samples) {
      if (std::abs(x.command - levels[l]) > tol) continue;
      loops += std::to_string(l + 1) + "," + io::FormatNumber(x.command, 6) + "," + io::FormatNumber(x.velocity, 9) +
               "," + io::FormatNumber(x.measured, 9) + "," + io::FormatNumber(x.model, 9) + "," +
               io::FormatNumber(x.residual(), 9) + "\n";
      if (++n == kLoopSamplesPerLevel) break;
    }
    const std::string which = levels.size() == 3 ? kLevelNames[l] : levels.size() == 1 ? "the one" : kLevelNames[2 * l];
    titles.push_back(which + " command, " + io::FormatWith("%.3g", levels[l]) + " V +- " + io::FormatWith("%.2g", tol) +
                     " V (" + std::to_string(n) + " samples)");
  }
  out.files["residuals/loops_by_command.csv"] = loops;

  // the spectrum on the last file (a held-out one when there are any), as loops.png
  std::string psd_note;
  out.files["residuals/psd.csv"] = PsdCsv(*s.evaluated.back().series, s.evaluated.back().forces[model], psd_note);

  std::vector<double> velocity;
  velocity.reserve(samples.size());
  for (const ResidualSample& x : samples) velocity.push_back(x.velocity);
  const double v_lo = analysis::Quantile(velocity, 0.005), v_hi = analysis::Quantile(velocity, 0.995);
  out.files["residuals/vs_velocity.csv"] = BinnedCsv(
      samples, [](const ResidualSample& x) { return x.velocity; }, v_lo, v_hi, kVelocityBins, "velocity_m_per_s");
  out.files["residuals/vs_command.csv"] = BinnedCsv(
      samples, [](const ResidualSample& x) { return x.command; }, lo, hi, kCommandBins, "command_v");

  std::map<std::string, std::string> data;
  for (const auto& [path, text] : out.files) data[path.substr(path.find('/') + 1)] = text;
  const GnuplotResult g = RunGnuplot(GnuplotCommand(), ResidualScript(titles), data, {"residuals.png"});
  if (g.ok) {
    out.files["residuals.png"] = g.outputs.at("residuals.png");
  } else if (gnuplot_log != nullptr) {
    *gnuplot_log << "identify: no residual figure (" << g.message << ")\n";
  }

  std::ostringstream md;
  md << "## Residuals of " << name << " (measured - model)\n\n"
     << "Force against velocity, measured and model, at " << levels.size() << " command level"
     << (levels.size() == 1 ? "" : "s") << " (the 5th and 95th percentile of the command over every file, and the median of the commands between them):";
  for (const std::string& t : titles) md << " " << t << ";";
  md << " the residual's Welch PSD beside the measured force's on " << s.evaluated.back().series->source << " ("
     << psd_note << "); its mean and RMS in " << kVelocityBins << " velocity bins (0.5th to 99.5th percentile) and "
     << kCommandBins << " command bins (bins of fewer than " << kMinBinSamples << " samples left out), over every file. Data in `residuals/*.csv`"
     << (g.ok ? "; the figure is `residuals.png`." : " (no figure: gnuplot did not draw it).") << "\n\n";
  out.markdown = md.str();
  return out;
}

}  // namespace seatbench::bench
