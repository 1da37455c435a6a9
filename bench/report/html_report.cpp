#include "bench/report/html_report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <map>
#include <ostream>
#include <sstream>
#include <stdexcept>

#include "analysis/iso2631.hpp"
#include "bench/engine/build_info.hpp"
#include "bench/engine/frontier.hpp"
#include "bench/report/gnuplot.hpp"
#include "bench/engine/parallel.hpp"
#include "bench/report/tables.hpp"
#include "bench/report/text_table.hpp"

namespace seatbench::bench {

namespace {

using controllers::ActuationLayer;

// `decimals` after the point; "n/a" when not finite
std::string Dec(double v, int decimals) {
  if (!std::isfinite(v)) return "n/a";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  const std::string text = buf;
  // no "-0.0" for a value that rounds to zero
  return text.find_first_not_of("-0.") == std::string::npos && text[0] == '-' ? text.substr(1) : text;
}

// the metric, NaN when absent
double At(const Metrics& m, const std::string& key) {
  const auto it = m.find(key);
  return it == m.end() ? std::nan("") : it->second;
}

std::string BandLabel(const Band& b) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%g-%g Hz", b.lo_hz, b.hi_hz);
  return buf;
}

std::string Escape(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

struct Group {
  std::string scenario;
  ActuationLayer layer;
  bool operator==(const Group&) const = default;
};

// (scenario, layer) groups in the order the matrix ran them
template <class Run>
std::vector<Group> GroupsOf(const std::vector<Run>& runs) {
  std::vector<Group> groups;
  for (const Run& r : runs) {
    const Group g{r.scenario, r.layer};
    if (std::find(groups.begin(), groups.end(), g) == groups.end()) groups.push_back(g);
  }
  return groups;
}

// controllers of one group in run order
std::vector<std::string> ControllersOf(const std::vector<RunRecord>& records, const Group& g) {
  std::vector<std::string> out;
  for (const RunRecord& r : records) {
    if (r.scenario == g.scenario && r.layer == g.layer &&
        std::find(out.begin(), out.end(), r.controller) == out.end()) {
      out.push_back(r.controller);
    }
  }
  return out;
}

int PassiveRuns(const std::vector<RunRecord>& records, const Group& g) {
  return static_cast<int>(std::count_if(records.begin(), records.end(), [&](const RunRecord& r) {
    return r.scenario == g.scenario && r.layer == g.layer && r.controller == "passive";
  }));
}

}  // namespace

RunPlot MakeRunPlot(const RunRecord& record, const Config& config, double window_s) {
  const Series& s = record.series;
  if (s.size() == 0) {
    throw std::invalid_argument("MakeRunPlot: " + record.scenario + "/" + record.controller +
                                " has no series (MatrixSpec::keep_series was false)");
  }
  const SimulationParams& sim = config.spec.sim;
  const double fs = 1.0 / sim.dt_ctrl_s;
  RunPlot p;
  p.controller = record.controller;
  p.scenario = record.scenario;
  p.layer = record.layer;
  const auto settle_samples = static_cast<std::size_t>(std::llround(sim.settle_s * fs));
  if (s.size() >= settle_samples + 2) p.seat_accel_psd = SeatAccelPsd(s, sim, config.analysis);

  // the window, from settle_s (or from 0 when the run is not longer than that)
  const std::size_t first = s.size() > settle_samples ? settle_samples : 0;
  const std::size_t last =
      std::min(s.size(), first + static_cast<std::size_t>(std::llround(window_s * fs)));
  auto slice = [&](const std::vector<double>& v) {
    if (v.size() < last) return std::vector<double>(last - first, std::nan(""));
    return std::vector<double>(v.begin() + static_cast<std::ptrdiff_t>(first),
                               v.begin() + static_cast<std::ptrdiff_t>(last));
  };
  p.time_s = slice(s.time_s);
  p.seat_accel_m_per_s2 = slice(s.seat_accel_m_per_s2);
  p.seat_vel_m_per_s = slice(s.seat_vel_m_per_s);
  p.seat_disp_m = slice(s.seat_disp_m);
  p.ref_seat_accel_m_per_s2 = slice(s.ref_seat_accel_m_per_s2);
  p.ref_seat_vel_m_per_s = slice(s.ref_seat_vel_m_per_s);
  p.ref_seat_disp_m = slice(s.ref_seat_disp_m);
  p.e1_m_s = slice(s.e1_m_s);
  p.e2_m = slice(s.e2_m);
  p.e3_m_per_s = slice(s.e3_m_per_s);
  p.demanded_force_n = slice(s.demanded_force_n);
  p.produced_force_n = slice(s.produced_force_n.size() == s.size() ? s.produced_force_n : s.damper_force_n);
  return p;
}

ProgressFn CollectRunPlots(const Config& config, std::vector<RunPlot>& plots, ProgressFn next) {
  return [&config, &plots, next = std::move(next)](std::size_t done, std::size_t total, const RunRecord& last) {
    if (last.repetition == 0 && last.series.size() > 0) plots.push_back(MakeRunPlot(last, config));
    if (next) next(done, total, last);
  };
}

std::string ComfortTables(const std::vector<RunRecord>& records, const AnalysisParams& analysis) {
  const auto means = MeanOverRepetitions(records);
  std::vector<Band> bands{kOrganBand};
  for (const Band& b : analysis.bands_hz) {
    if (std::find(bands.begin(), bands.end(), b) == bands.end()) bands.push_back(b);
  }
  const std::string organ = BandRmsKey(kOrganBand);
  std::ostringstream out;
  for (const Group& g : GroupsOf(records)) {
    const int reps = PassiveRuns(records, g);
    out << "## Comfort: " << g.scenario << " — layer " << LayerName(g.layer);
    if (reps > 1) out << " (mean of " << reps << " seeds)";
    out << "\n\n";

    TextTable comfort;
    comfort.header = {"controller",     "a_w (m/s^2)", "VDV (m/s^1.75)", "MTVV (m/s^2)",
                      "MTVV/a_w",       "VDV/(a_w T^1/4)", "crest factor", "SEAT (%)",
                      "4-12 Hz RMS (m/s^2)", "4-12 Hz reduction (%)", "a_w reduction (%)", "comfort class"};
    TextTable band_table;
    band_table.header = {"controller"};
    for (const Band& b : bands) band_table.header.push_back(BandLabel(b) + " RMS (m/s^2) / reduction (%)");
    TextTable road;
    road.header = {"controller",         "stroke RMS (mm)",   "stroke max (mm)",    "tyre load RMS (N)",
                   "body a_w (m/s^2)",   "damper force RMS (N)", "chattering (N)", "damper power (W)",
                   "voltage mean (V)",   "saturation (%)",    "s sign changes (1/s)", "force error RMS (N)"};
    for (const std::string& c : ControllersOf(records, g)) {
      const Metrics& m = means.at(GroupKey{g.scenario, g.layer, c});
      const double a_w = At(m, "seat_a_w_m_per_s2");
      const double mtvv_ratio = At(m, "seat_mtvv_a_w_ratio");
      const double vdv_ratio = At(m, "seat_vdv_a_w_t_ratio");
      // ISO 2631-1 §6.3.3 limits of the basic method
      const auto flag = [](double ratio, double limit) { return Dec(ratio, 2) + (ratio > limit ? " *" : ""); };
      comfort.rows.push_back({c, Dec(a_w, 4), Dec(At(m, "seat_vdv_m_per_s1_75"), 4),
                              Dec(At(m, "seat_mtvv_m_per_s2"), 4), flag(mtvv_ratio, 1.5),
                              flag(vdv_ratio, 1.75), Dec(At(m, "seat_crest_factor_ratio"), 2),
                              Dec(At(m, "seat_seat_pct"), 1), Dec(At(m, organ), 4),
                              Dec(At(m, organ + "_reduction_pct"), 1),
                              Dec(At(m, "seat_a_w_m_per_s2_reduction_pct"), 1),
                              std::isfinite(a_w) ? std::string(analysis::ComfortClass(a_w)) : "n/a"});
      std::vector<std::string> band_row{c};
      for (const Band& b : bands) {
        const std::string key = BandRmsKey(b);
        band_row.push_back(Dec(At(m, key), 4) + " / " + Dec(At(m, key + "_reduction_pct"), 1));
      }
      band_table.rows.push_back(band_row);
      road.rows.push_back({c, Dec(1e3 * At(m, "stroke_rms_m"), 2), Dec(1e3 * At(m, "stroke_max_abs_m"), 2),
                           Dec(At(m, "tyre_load_rms_n"), 1), Dec(At(m, "body_a_w_m_per_s2"), 4),
                           Dec(At(m, "damper_force_rms_n"), 1), Dec(At(m, "damper_force_chattering_n"), 2),
                           Dec(At(m, "damper_power_mean_w"), 2), Dec(At(m, "voltage_mean_v"), 3),
                           Dec(100.0 * At(m, "voltage_saturation_ratio"), 1),
                           Dec(At(m, "s_sign_change_rate_hz"), 1), Dec(At(m, "force_error_rms_n"), 2)});
    }
    out << "### ISO 2631-1 comfort (seat, Wk weighting)\n\n" << comfort.Markdown() << "\n";
    out << "\\* MTVV/a_w > 1.5 or VDV/(a_w T^1/4) > 1.75: ISO 2631-1 asks for the additional methods.\n\n";
    out << "### Seat-acceleration band RMS and reduction vs passive\n\n" << band_table.Markdown() << "\n";
    out << "### Working space, road holding and actuation\n\n" << road.Markdown() << "\n";
  }
  return out.str();
}

std::string MarkdownToHtml(const std::string& markdown, int heading_shift) {
  std::ostringstream out;
  std::istringstream in(markdown);
  std::string line;
  bool in_table = false;
  bool in_body = false;
  bool in_list = false;
  const auto close = [&] {
    if (in_table) out << (in_body ? "</tbody>" : "") << "</table>\n";
    if (in_list) out << "</ul>\n";
    in_table = in_body = in_list = false;
  };
  while (std::getline(in, line)) {
    if (line.starts_with("|")) {
      std::vector<std::string> cells;
      std::string cell;
      std::istringstream row(line.substr(1));
      while (std::getline(row, cell, '|')) {
        const auto b = cell.find_first_not_of(' ');
        const auto e = cell.find_last_not_of(' ');
        cells.push_back(b == std::string::npos ? "" : cell.substr(b, e - b + 1));
      }
      if (std::all_of(cells.begin(), cells.end(), [](const std::string& c) {
            return !c.empty() && c.find_first_not_of("-:") == std::string::npos;
          })) {
        continue;  // the |---| rule under the header
      }
      if (!in_table) {
        close();
        in_table = true;
        out << "<table>\n<thead><tr>";
        for (const auto& c : cells) out << "<th>" << Escape(c) << "</th>";
        out << "</tr></thead>\n";
        continue;
      }
      if (!in_body) {
        out << "<tbody>\n";
        in_body = true;
      }
      out << "<tr>";
      for (const auto& c : cells) out << "<td>" << Escape(c) << "</td>";
      out << "</tr>\n";
    } else if (line.starts_with("#")) {
      close();
      const auto level = line.find_first_not_of('#');
      const int h = std::min(6, static_cast<int>(level) + heading_shift);
      out << "<h" << h << ">" << Escape(line.substr(std::min(line.size(), level + 1))) << "</h" << h << ">\n";
    } else if (line.starts_with("- ")) {
      if (!in_list) {
        close();
        in_list = true;
        out << "<ul>\n";
      }
      out << "<li>" << Escape(line.substr(2)) << "</li>\n";
    } else if (line.empty()) {
      close();
    } else {
      close();
      out << "<p>" << Escape(line.starts_with("\\") ? line.substr(1) : line) << "</p>\n";
    }
  }
  close();
  return out.str();
}

namespace {

// one embedded figure
struct Figure {
  std::string id;
  std::string caption;
  std::string file;  // PNG gnuplot writes
  std::string data_uri;
};

struct FigureGroup {
  std::string heading;
  std::vector<Figure> figures;
  bool verdict = false;  // shown with the verdict at the top of the page, not under Figures
};

// fixed colours by controller, in order of first appearance
constexpr const char* kColours[] = {"#7f7f7f", "#1f77b4", "#d62728", "#2ca02c", "#ff7f0e",
                                    "#9467bd", "#8c564b", "#e377c2", "#bcbd22", "#17becf"};

std::string Num9(double v) {
  if (!std::isfinite(v)) return "NaN";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

// gnuplot string literal (single quotes; a quote is doubled)
std::string Quote(std::string_view text) {
  std::string out = "'";
  for (const char c : text) out += c == '\'' ? std::string("''") : std::string(1, c);
  return out + "'";
}

std::string PsdData(const analysis::Psd& psd) {
  std::ostringstream out;
  for (std::size_t k = 1; k < psd.frequency_hz.size(); ++k) {
    if (psd.frequency_hz[k] > 100.0) break;
    if (psd.density[k] > 0.0) out << Num9(psd.frequency_hz[k]) << ' ' << Num9(psd.density[k]) << '\n';
  }
  return out.str();
}

// columns: 1 t, 2–4 seat a v x, 5–7 reference a v x, 8–10 e1 e2 e3, 11 demanded, 12 produced
std::string TimeData(const RunPlot& p) {
  std::ostringstream out;
  const std::vector<double>* cols[] = {&p.time_s,           &p.seat_accel_m_per_s2,     &p.seat_vel_m_per_s,
                                       &p.seat_disp_m,      &p.ref_seat_accel_m_per_s2, &p.ref_seat_vel_m_per_s,
                                       &p.ref_seat_disp_m,  &p.e1_m_s,                  &p.e2_m,
                                       &p.e3_m_per_s,       &p.demanded_force_n,        &p.produced_force_n};
  for (std::size_t i = 0; i < p.time_s.size(); ++i) {
    for (std::size_t c = 0; c < std::size(cols); ++c) out << (c ? " " : "") << Num9((*cols[c])[i]);
    out << '\n';
  }
  return out.str();
}

bool AnyFinite(const std::vector<double>& v) {
  return std::any_of(v.begin(), v.end(), [](double x) { return std::isfinite(x); });
}

// the gnuplot job: data files, one script, the figures it draws
struct PlotJob {
  std::map<std::string, std::string> files;
  std::ostringstream script;
  std::vector<FigureGroup> groups;
  std::vector<std::string> outputs;
  std::vector<std::size_t> figure_starts;  // script offset of each output's figure
};

constexpr const char* kScriptPreamble = "set encoding utf8\n";

// starts a figure: a fresh state, the PNG terminal and the output file
void BeginFigure(PlotJob& job, const std::string& file, int width, int height) {
  job.figure_starts.push_back(static_cast<std::size_t>(job.script.tellp()));
  job.script << "reset\nset terminal pngcairo size " << width << "," << height
             << " noenhanced font 'sans,10'\nset output " << Quote(file)
             << "\nset grid\nset key outside right top\n";
  job.outputs.push_back(file);
}

// one curve per run of column `col` of its time data, then optionally the reference
std::string TimeCurves(const std::vector<std::pair<std::string, std::string>>& runs,  // (file, controller)
                       const std::map<std::string, std::string>& colours, int col, int ref_col) {
  std::ostringstream out;
  out << "plot ";
  for (std::size_t i = 0; i < runs.size(); ++i) {
    out << (i ? ", " : "") << Quote(runs[i].first) << " using 1:" << col << " with lines lw 1.2 lc rgb "
        << Quote(colours.at(runs[i].second)) << " title " << Quote(runs[i].second);
  }
  if (ref_col > 0 && !runs.empty()) {
    out << ", " << Quote(runs.front().first) << " using 1:" << ref_col
        << " with lines dt 2 lw 2 lc rgb 'black' title 'reference model'";
  }
  return out.str() + "\n";
}

PlotJob MakePlotJob(const std::vector<RunPlot>& plots) {
  PlotJob job;
  std::map<std::string, std::string> colours;
  for (const RunPlot& p : plots) {
    if (!colours.contains(p.controller)) colours[p.controller] = kColours[colours.size() % std::size(kColours)];
  }
  job.script << kScriptPreamble;
  const std::vector<Group> groups = GroupsOf(plots);
  for (std::size_t gi = 0; gi < groups.size(); ++gi) {
    const Group& g = groups[gi];
    const std::string where = g.scenario + ", layer " + LayerName(g.layer);
    const std::string stem = "g" + std::to_string(gi);
    const std::string id_stem = g.scenario + "-" + LayerName(g.layer);
    FigureGroup fg{g.scenario + " — layer " + LayerName(g.layer), {}};
    std::vector<std::pair<std::string, std::string>> psd_runs, time_runs, tracking_runs;
    for (std::size_t ri = 0; ri < plots.size(); ++ri) {
      const RunPlot& p = plots[ri];
      if (p.scenario != g.scenario || p.layer != g.layer) continue;
      const std::string run_stem = stem + "_r" + std::to_string(ri);
      if (!p.seat_accel_psd.density.empty()) {
        job.files[run_stem + "_psd.dat"] = PsdData(p.seat_accel_psd);
        psd_runs.emplace_back(run_stem + "_psd.dat", p.controller);
      }
      if (!p.time_s.empty()) {
        job.files[run_stem + "_t.dat"] = TimeData(p);
        time_runs.emplace_back(run_stem + "_t.dat", p.controller);
        if (p.controller != "passive") tracking_runs.emplace_back(run_stem + "_t.dat", p.controller);
      }
    }

    // Fig. 14: PSD, log-log, with the 4–12 Hz zoom beside it
    if (!psd_runs.empty()) {
      const std::string file = stem + "_psd.png";
      BeginFigure(job, file, 1100, 440);
      job.script << "set multiplot layout 1,2 title " << Quote("Seat acceleration PSD — " + where) << "\n"
                 << "set key inside right top\nset logscale xy\nset xrange [0.5:100]\n"
                 << "set format y '%.0e'\n"
                 << "set xlabel 'frequency (Hz)'\nset ylabel 'PSD ((m/s²)²/Hz)'\n"
                 << "set object 1 rect from first 4, graph 0 to first 12, graph 1 behind "
                    "fillcolor rgb '#eeeeee' fillstyle solid noborder\n"
                 << "set title '0.5–100 Hz (grey: 4–12 Hz)'\n";
      std::ostringstream curves;
      for (std::size_t i = 0; i < psd_runs.size(); ++i) {
        curves << (i ? ", " : "") << Quote(psd_runs[i].first) << " using 1:2 with lines lw 1.2 lc rgb "
               << Quote(colours.at(psd_runs[i].second)) << " title " << Quote(psd_runs[i].second);
      }
      job.script << "plot " << curves.str() << "\n"
                 << "unset object 1\nunset logscale\nset format y '%g'\nset xrange [4:12]\n"
                 << "set title '4–12 Hz zoom (linear)'\nplot " << curves.str() << "\nunset multiplot\n";
      fg.figures.push_back({"fig14-" + id_stem, "Seat acceleration PSD per controller (Welch, Hann, 50 % overlap), "
                                                "log-log, with the 4–12 Hz zoom (cf. the paper's Fig. 14).",
                            file, {}});
    }

    // Fig. 11–13: seat acceleration, velocity, displacement against the reference model
    struct Signal {
      const char* fig;
      const char* paper_fig;
      const char* name;
      const char* unit;
      int col;
      int ref_col;
    };
    constexpr Signal kSignals[] = {{"fig11", "11", "Seat acceleration", "m/s²", 2, 5},
                                   {"fig12", "12", "Seat velocity", "m/s", 3, 6},
                                   {"fig13", "13", "Seat displacement", "m", 4, 7}};
    if (!time_runs.empty()) {
      for (const Signal& sig : kSignals) {
        const std::string file = stem + "_" + sig.fig + ".png";
        BeginFigure(job, file, 1100, 380);
        job.script << "set title " << Quote(std::string(sig.name) + " vs the reference model — " + where) << "\n"
                   << "set xlabel 'time (s)'\nset ylabel " << Quote(std::string(sig.name) + " (" + sig.unit + ")")
                   << "\n"
                   << TimeCurves(time_runs, colours, sig.col, sig.ref_col);
        fg.figures.push_back({std::string(sig.fig) + "-" + id_stem,
                              std::string(sig.name) + " of every controller against the approximate-skyhook "
                                                      "reference model (dashed), first seconds after settling "
                                                      "(cf. the paper's Fig. " + sig.paper_fig + ").",
                              file, {}});
      }
    }

    // Fig. 10: tracking errors e1, e2, e3 of the controllers
    if (!tracking_runs.empty()) {
      const std::string file = stem + "_fig10.png";
      BeginFigure(job, file, 1100, 760);
      job.script << "set multiplot layout 3,1 title " << Quote("Tracking errors — " + where) << "\n"
                 << "set format y '%.2e'\nset xlabel 'time (s)'\n"
                 << "set ylabel 'e1 (m·s)'\n" << TimeCurves(tracking_runs, colours, 8, 0)
                 << "set ylabel 'e2 (m)'\n" << TimeCurves(tracking_runs, colours, 9, 0)
                 << "set ylabel 'e3 (m/s)'\n" << TimeCurves(tracking_runs, colours, 10, 0)
                 << "unset multiplot\n";
      fg.figures.push_back({"fig10-" + id_stem,
                            "Tracking errors e1 = ∫(z_s − z_rs) dt, e2 = z_s − z_rs, e3 = ż_s − ż_rs of every "
                            "controller except passive (cf. the paper's Fig. 10).",
                            file, {}});
    }
    job.groups.push_back(std::move(fg));
  }

  // Fig. 18: demanded vs produced force, first backstepping_smc run of each scenario
  FigureGroup forces{"Demanded vs produced force", {}};
  std::vector<std::string> scenarios_done;
  for (std::size_t ri = 0; ri < plots.size(); ++ri) {
    const RunPlot& p = plots[ri];
    if (p.controller != "backstepping_smc" || !AnyFinite(p.demanded_force_n) ||
        std::find(scenarios_done.begin(), scenarios_done.end(), p.scenario) != scenarios_done.end()) {
      continue;
    }
    scenarios_done.push_back(p.scenario);
    const std::string data = "force_r" + std::to_string(ri) + "_t.dat";
    const std::string file = "force_r" + std::to_string(ri) + ".png";
    job.files[data] = TimeData(p);
    BeginFigure(job, file, 1100, 380);
    job.script << "set title " << Quote("backstepping_smc force — " + p.scenario + ", layer " + LayerName(p.layer))
               << "\nset xlabel 'time (s)'\nset ylabel 'force (N)'\n"
               << "plot " << Quote(data) << " using 1:11 with lines lw 1.2 lc rgb '#1f77b4' title 'demanded', "
               << Quote(data) << " using 1:12 with lines lw 1.2 lc rgb '#d62728' title 'produced'\n";
    forces.figures.push_back({"fig18-" + p.scenario + "-" + LayerName(p.layer),
                              "Force demanded by backstepping_smc (after the semi-active gate) against the "
                              "force the damper produced, " + p.scenario + ", layer " + LayerName(p.layer) +
                                  " (cf. the paper's Fig. 18).",
                              file, {}});
  }
  if (!forces.figures.empty()) job.groups.push_back(std::move(forces));
  return job;
}

std::string FigureHtml(const Figure& f) {
  return "<figure id=\"" + Escape(f.id) + "\"><img alt=\"" + Escape(f.id) + "\" src=\"" + f.data_uri +
         "\"><figcaption>" + Escape(f.caption) + "</figcaption></figure>\n";
}

// a string column of a gnuplot data file (double quotes; controller names have none)
std::string DataLabel(const std::string& text) { return "\"" + text + "\""; }

// per frontier: a_w against stroke RMS, the passive settings joined by the frontier and
// every controller a labelled point; a red ring marks a point with end-stop impacts
void AddFrontierFigures(PlotJob& job, const std::vector<Frontier>& frontiers) {
  if (frontiers.empty()) return;
  FigureGroup fg{"Against the passive frontier", {}, true};
  for (std::size_t fi = 0; fi < frontiers.size(); ++fi) {
    const Frontier& f = frontiers[fi];
    const std::string stem = "frontier" + std::to_string(fi);
    std::ostringstream passive, curve, laws;
    // columns: stroke RMS mm, a_w, impacts per run, label
    for (const PassiveSetting& p : f.passive) {
      passive << Num9(1e3 * p.mean.stroke_rms_m) << ' ' << Num9(p.mean.a_w_m_per_s2) << ' ' << Num9(p.impacts) << ' '
              << DataLabel(Dec(p.voltage_v, 2) + " V") << '\n';
    }
    for (const TradeOffPoint& p : f.curve) curve << Num9(1e3 * p.stroke_rms_m) << ' ' << Num9(p.a_w_m_per_s2) << '\n';
    for (const ControllerVerdict& c : f.controllers) {
      laws << Num9(1e3 * c.mean.stroke_rms_m) << ' ' << Num9(c.mean.a_w_m_per_s2) << ' ' << Num9(c.impacts) << ' '
           << DataLabel(c.controller) << '\n';
    }
    job.files[stem + "_passive.dat"] = passive.str();
    job.files[stem + "_curve.dat"] = curve.str();
    job.files[stem + "_laws.dat"] = laws.str();
    const std::string file = stem + ".png";
    BeginFigure(job, file, 1100, 560);
    const std::string where = f.scenario + ", layer " + LayerName(f.layer);
    job.script << "set title " << Quote("Comfort against working space — " + where) << "\n"
               << "set xlabel 'stroke RMS (mm)'\nset ylabel 'seat a_w (m/s²)'\nset key inside right top\n"
               << "set offsets graph 0.05, graph 0.12, graph 0.05, graph 0.05\n"
               << "plot " << Quote(stem + "_curve.dat") << " using 1:2 with lines lw 2 lc rgb 'black' title 'passive frontier', "
               << Quote(stem + "_passive.dat") << " using 1:2 with points pt 6 ps 1.4 lc rgb 'black' title 'passive 0…φ_max', "
               << Quote(stem + "_passive.dat") << " using 1:2:4 with labels offset 0,-1 font 'sans,8' tc rgb '#555555' notitle, "
               << Quote(stem + "_laws.dat") << " using 1:2 with points pt 7 ps 1.4 lc rgb '#1f77b4' title 'controllers', "
               << Quote(stem + "_laws.dat") << " using 1:2:4 with labels left offset 0.8,0.4 font 'sans,8' notitle, "
               << Quote(stem + "_passive.dat") << " using 1:($3>0?$2:1/0) with points pt 6 ps 2.6 lc rgb '#d62728' "
               << "title 'end-stop impacts', " << Quote(stem + "_laws.dat")
               << " using 1:($3>0?$2:1/0) with points pt 6 ps 2.6 lc rgb '#d62728' notitle\n";
    fg.figures.push_back({"frontier-" + f.scenario + "-" + LayerName(f.layer),
                          "Seat a_w against stroke RMS, means over " + std::to_string(f.roads) +
                              (f.roads == 1 ? " road" : " roads") +
                              ": passive at constant voltages (open circles, the frontier through the "
                              "non-dominated ones) and each controller (filled). Below the line: better "
                              "comfort than any passive setting using no more travel. Best passive: " +
                              f.best_passive + ".",
                          file,
                          {}});
  }
  job.groups.insert(job.groups.begin(), std::move(fg));
}

// draws the job with up to `jobs` gnuplot processes at once: each figure starts from
// `reset`, so the figures split into contiguous parts, each with the data files its part
// of the script names (moved, not copied, where only one part names a file); the images
// are the same as from one process
GnuplotResult Draw(const std::string& gnuplot, PlotJob& job, int jobs) {
  const std::string script = job.script.str();
  const std::size_t figures = job.outputs.size();
  const std::size_t parts = std::clamp<std::size_t>(static_cast<std::size_t>(std::max(jobs, 1)), 1, figures);
  struct Part {
    std::string script;
    std::map<std::string, std::string> files;
    std::vector<std::string> outputs;
  };
  std::vector<Part> part(parts);
  for (std::size_t k = 0; k < parts; ++k) {
    const std::size_t first = figures * k / parts;
    const std::size_t last = figures * (k + 1) / parts;
    const std::size_t end = last < figures ? job.figure_starts[last] : script.size();
    part[k].script = kScriptPreamble + script.substr(job.figure_starts[first], end - job.figure_starts[first]);
    part[k].outputs.assign(job.outputs.begin() + static_cast<std::ptrdiff_t>(first),
                           job.outputs.begin() + static_cast<std::ptrdiff_t>(last));
  }
  for (auto& [name, content] : job.files) {
    const std::string quoted = Quote(name);
    std::vector<std::size_t> users;
    for (std::size_t k = 0; k < parts; ++k) {
      if (part[k].script.find(quoted) != std::string::npos) users.push_back(k);
    }
    if (users.empty()) continue;
    for (std::size_t u = 0; u + 1 < users.size(); ++u) part[users[u]].files.emplace(name, content);
    part[users.back()].files.emplace(name, std::move(content));
  }
  job.files.clear();
  std::vector<GnuplotResult> drawn(parts);
  ParallelFor(parts, jobs, [&](std::size_t k) {
    drawn[k] = RunGnuplot(gnuplot, part[k].script, part[k].files, part[k].outputs);
    part[k].files.clear();
  });
  GnuplotResult all;
  all.found = all.ok = true;
  for (GnuplotResult& d : drawn) {
    if (!d.ok) return d;
    all.outputs.merge(d.outputs);
  }
  return all;
}

// the plots sorted as their runs stand in `records` (parallel runs finish in any order)
std::vector<RunPlot> InRecordOrder(const std::vector<RunPlot>& plots, const std::vector<RunRecord>& records) {
  const auto position = [&](const RunPlot& p) {
    const auto it = std::find_if(records.begin(), records.end(), [&](const RunRecord& r) {
      return r.scenario == p.scenario && r.layer == p.layer && r.controller == p.controller;
    });
    return static_cast<std::size_t>(it - records.begin());
  };
  std::vector<std::pair<std::size_t, const RunPlot*>> keyed;
  keyed.reserve(plots.size());
  for (const RunPlot& p : plots) keyed.emplace_back(position(p), &p);
  std::stable_sort(keyed.begin(), keyed.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<RunPlot> out;
  out.reserve(plots.size());
  for (const auto& [pos, p] : keyed) out.push_back(*p);
  return out;
}

// the job's parameters as label/value rows
std::vector<std::pair<std::string, std::string>> JobFacts(const Config& config,
                                                          const std::vector<RunRecord>& records) {
  std::vector<std::string> controllers, scenarios, layers;
  int diverged = 0;
  int max_rep = 0;
  const auto add = [](std::vector<std::string>& list, const std::string& v) {
    if (std::find(list.begin(), list.end(), v) == list.end()) list.push_back(v);
  };
  for (const RunRecord& r : records) {
    add(controllers, r.controller);
    add(scenarios, r.scenario);
    add(layers, LayerName(r.layer));
    diverged += r.status == RunStatus::kOk ? 0 : 1;
    max_rep = std::max(max_rep, r.repetition);
  }
  const auto join = [](const std::vector<std::string>& list) {
    std::string out;
    for (const auto& v : list) out += (out.empty() ? "" : ", ") + v;
    return out;
  };
  const SimulationParams& sim = config.spec.sim;
  const Json build = BuildInfo();
  return {{"controllers", join(controllers)},
          {"scenarios", join(scenarios)},
          {"actuation layers", join(layers)},
          {"runs", std::to_string(records.size()) + " (" + std::to_string(diverged) + " diverged)"},
          {"repetitions (random roads)", std::to_string(max_rep + 1)},
          {"base seed", std::to_string(config.seed)},
          {"duration / settle", Dec(sim.duration_s, 1) + " s / " + Dec(sim.settle_s, 1) + " s"},
          {"dt_plant / dt_ctrl", Num9(sim.dt_plant_s) + " s / " + Num9(sim.dt_ctrl_s) + " s"},
          {"build", build["git_revision"].get<std::string>() + (build["git_dirty"].get<bool>() ? " (dirty)" : "") +
                        ", " + build["compiler"].get<std::string>() + ", " + build["build_type"].get<std::string>()}};
}

constexpr const char* kStyle = R"(body{font-family:sans-serif;max-width:1180px;margin:1em auto;padding:0 1em;color:#222}
h1{font-size:1.6em}h2{border-bottom:1px solid #ccc;padding-bottom:.2em;margin-top:1.6em}
table{border-collapse:collapse;margin:.6em 0;font-size:.86em}
th,td{border:1px solid #ccc;padding:.25em .5em}th{background:#f3f3f3}
td:not(:first-child){text-align:right;font-variant-numeric:tabular-nums}
figure{margin:1em 0}figure img{max-width:100%;border:1px solid #eee}figcaption{font-size:.9em;color:#444}
.note{background:#fff4e5;border-left:4px solid #f0a020;padding:.6em .8em}
nav a{margin-right:1em})";

}  // namespace

HtmlReport RenderHtmlReport(const Config& config, const std::vector<RunRecord>& records,
                            const std::vector<RunPlot>& plots, const ReportOptions& options) {
  HtmlReport report;
  PlotJob job = MakePlotJob(InRecordOrder(plots, records));
  AddFrontierFigures(job, ComputeFrontiers(records));
  const std::string verdict = FrontierTables(records, config);
  if (job.outputs.empty()) {
    report.note = "No figures: the job kept no time series to plot.";
  } else {
    const GnuplotResult drawn = Draw(GnuplotCommand(options.gnuplot), job, options.jobs);
    if (drawn.ok) {
      report.has_figures = true;
      for (FigureGroup& fg : job.groups) {
        for (Figure& f : fg.figures) f.data_uri = "data:image/png;base64," + Base64(drawn.outputs.at(f.file));
      }
    } else if (!drawn.found) {
      report.note = "The figures are left out: gnuplot was not found (" + drawn.message +
                    "). Install it (Debian: apt-get install gnuplot-nox; ./dev.sh does this) or point " +
                    kGnuplotEnv + " at the binary, and run the job again.";
    } else {
      report.note = "The figures are left out: gnuplot failed (" + drawn.message + ").";
    }
  }
  if (!report.note.empty() && options.warnings != nullptr) *options.warnings << "report.html: " << report.note << "\n";

  std::ostringstream h;
  h << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>" << Escape(options.title)
    << "</title>\n<style>\n" << kStyle << "\n</style>\n</head>\n<body>\n<h1>" << Escape(options.title) << "</h1>\n";
  h << "<nav><a href=\"#summary\">Job</a>" << (verdict.empty() ? "" : "<a href=\"#verdict\">Verdict</a>")
    << "<a href=\"#comfort\">Comfort</a><a href=\"#figures\">Figures</a>";
  for (const ReportSection& s : options.sections) h << "<a href=\"#" << Escape(s.id) << "\">" << Escape(s.title) << "</a>";
  h << "<a href=\"#definitions\">Definitions</a></nav>\n";

  h << "<section id=\"summary\">\n<h2>Job</h2>\n<table>\n";
  for (const auto& [label, value] : JobFacts(config, records)) {
    h << "<tr><th>" << Escape(label) << "</th><td style=\"text-align:left\">" << Escape(value) << "</td></tr>\n";
  }
  h << "</table>\n</section>\n";

  // the verdict against the passive frontier first: its tables and figures
  if (!verdict.empty()) {
    h << "<section id=\"verdict\">\n" << MarkdownToHtml(verdict, 0);
    for (const FigureGroup& fg : job.groups) {
      if (!fg.verdict || !report.has_figures) continue;
      for (const Figure& f : fg.figures) h << FigureHtml(f);
    }
    h << "</section>\n";
  }

  h << "<section id=\"comfort\">\n<h2>Comfort, road holding and actuation</h2>\n"
    << MarkdownToHtml(ComfortTables(records, config.analysis), 1) << "</section>\n";

  h << "<section id=\"figures\">\n<h2>Figures</h2>\n";
  if (!report.note.empty()) h << "<p class=\"note\" id=\"figures-note\">" << Escape(report.note) << "</p>\n";
  if (report.has_figures) {
    h << "<p>Drawn by gnuplot from the first repetition of each scenario and layer.</p>\n";
    for (const FigureGroup& fg : job.groups) {
      if (fg.verdict) continue;
      h << "<h3>" << Escape(fg.heading) << "</h3>\n";
      for (const Figure& f : fg.figures) h << FigureHtml(f);
    }
  }
  h << "</section>\n";

  for (const ReportSection& s : options.sections) {
    h << "<section id=\"" << Escape(s.id) << "\">\n<h2>" << Escape(s.title) << "</h2>\n"
      << MarkdownToHtml(s.markdown, 1) << "</section>\n";
  }

  const analysis::Psd* any_psd = nullptr;
  for (const RunPlot& p : plots) {
    if (!p.seat_accel_psd.density.empty()) any_psd = &p.seat_accel_psd;
  }
  h << "<section id=\"definitions\">\n<h2>Definitions</h2>\n<ul>\n"
    << "<li>Every metric is taken over t ≥ settle_s; tables show means over the repetitions of a random "
       "road, reductions are against passive on the same road (positive: lower than passive). "
       "The Paper tables' \"mean abs\" column is the mean of |x| (the paper's Tables 3-5 \"Mean\").</li>\n"
    << "<li>a_w: r.m.s. of the ISO 2631-1 Wk-weighted seat acceleration; MTVV: maximum of its running "
       "r.m.s. (τ = 1 s); VDV = (∫ a_w⁴ dt)^¼, not divided by the duration; the basic method suffices "
       "while MTVV/a_w ≤ 1.5 and VDV/(a_w T^¼) ≤ 1.75.</li>\n"
    << "<li>Comfort class (ISO 2631-1 Annex C, each class from its lower bound): &lt; 0.315 not "
       "uncomfortable, 0.315 a little, 0.5 fairly, 0.8 uncomfortable, 1.25 very, ≥ 2 m/s² extremely "
       "uncomfortable.</li>\n"
    << "<li>SEAT (ISO 10326-1) = 100·a_w(seat)/a_w(body): below 100 % the seat isolates the occupant.</li>\n"
    << "<li>Band RMS: √∫PSD df over the band, from the Welch PSD of the seat acceleration (Hann window, "
       "50 % overlap, segment " << config.analysis.psd_segment_length << " samples";
  if (any_psd != nullptr) h << ", Δf = " << Escape(Num9(any_psd->df_hz)) << " Hz";
  h << "). 4–12 Hz is where human organs resonate (the paper's Fig. 14 zoom).</li>\n"
    << "<li>Working space: seat stroke z_s − z_v; tyre load: dynamic k_t(z_t − z_0); damper power: mean of "
       "F_d·ẋ (positive: dissipated); saturation: share of samples at φ_max; chattering: r.m.s. of the "
       "damper force above " << Escape(Num9(config.analysis.chattering_cutoff_hz))
    << " Hz; s sign changes: zero crossings of the sliding surface per second (switching laws).</li>\n"
    << "<li>Regenerate: <code>./dev.sh run</code> or <code>build/bench/seatbench run --out DIR</code> "
       "(<code>reproduce</code> for the paper comparison).</li>\n"
    << "</ul>\n</section>\n</body>\n</html>\n";
  report.html = h.str();
  return report;
}

std::string JobHtmlReport(const Config& config, const std::vector<RunRecord>& records,
                          const std::vector<RunPlot>& plots, const std::string& title,
                          std::vector<ReportSection> sections, int jobs) {
  ReportOptions options;
  options.title = title;
  options.jobs = jobs;
  options.sections = std::move(sections);
  options.warnings = &std::cerr;
  return RenderHtmlReport(config, records, plots, options).html;
}

MatrixReport MakeMatrixReport(const Config& config, const std::vector<RunRecord>& records,
                              const std::vector<RunPlot>& plots, const std::string& title, int jobs,
                              const std::vector<HeadlineBlock>& blocks, std::ostream* progress) {
  const auto stage = [&](const std::string& what) {
    if (progress != nullptr) *progress << what << std::endl;
  };
  stage("tables: headline, frontier, Tables 3-5, comfort");
  const std::vector<HeadlineGroup> headline = ComputeHeadline(records, config, blocks);
  const std::vector<LatencyRow> latency = ControlCycleLatency(records);
  const double period = config.spec.sim.dt_ctrl_s;
  const std::string tables = HeadlineMarkdown(headline) + FrontierTables(records, config) +
                             MatrixSummaryTable(records) + PaperTables(records) + HilTables(records) +
                             FailedRunsTable(records);
  // tables.md stays deterministic: no timing in it (the latency is in report.html)
  const std::string comfort = ComfortTables(records, config.analysis);
  MatrixReport out;
  out.text = HeadlineText(headline) + "\n" + LatencyHeadline(latency, period);
  out.files["tables.md"] = "# " + title + "\n\n" + tables + comfort;
  stage("report.html: drawing the figures (gnuplot, " + std::to_string(std::max(jobs, 1)) + " at once)");
  out.files["report.html"] = JobHtmlReport(config, records, plots, title, {{"tables", "Tables", tables}}, jobs);
  char size[32];
  std::snprintf(size, sizeof size, "%.1f", static_cast<double>(out.files["report.html"].size()) / (1024.0 * 1024.0));
  stage("report.html: " + std::string(size) + " MB");
  return out;
}

}  // namespace seatbench::bench
