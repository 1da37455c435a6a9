#include "bench/report/html_report.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <initializer_list>
#include <iostream>
#include <map>
#include <ostream>
#include <sstream>
#include <stdexcept>
#include <tuple>

#include "analysis/iso2631.hpp"
#include "bench/engine/build_info.hpp"
#include "bench/engine/frontier.hpp"
#include "bench/report/gnuplot.hpp"
#include "bench/engine/parallel.hpp"
#include "bench/report/tables.hpp"
#include "bench/report/text_table.hpp"
#include "controllers/registry.hpp"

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

// `text` with each character of `table` replaced by its text
std::string Substitute(std::string_view text, std::initializer_list<std::pair<char, std::string_view>> table) {
  std::string out;
  out.reserve(text.size() + text.size() / 8);
  for (const char c : text) {
    const auto it = std::find_if(table.begin(), table.end(), [c](const auto& e) { return e.first == c; });
    if (it == table.end()) {
      out += c;
    } else {
      out += it->second;
    }
  }
  return out;
}

std::string Escape(std::string_view text) {
  return Substitute(text, {{'&', "&amp;"}, {'<', "&lt;"}, {'>', "&gt;"}, {'"', "&quot;"}});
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

std::string ComfortTables(const std::vector<RunRecord>& records, const AnalysisParams& analysis,
                          const std::string& scenario, std::optional<ActuationLayer> layer) {
  const auto means = MeanOverRepetitions(records);
  std::vector<Band> bands{kOrganBand};
  for (const Band& b : analysis.bands_hz) {
    if (std::find(bands.begin(), bands.end(), b) == bands.end()) bands.push_back(b);
  }
  const std::string organ = BandRmsKey(kOrganBand);
  std::ostringstream out;
  for (const Group& g : GroupsOf(records)) {
    if (!scenario.empty() && (g.scenario != scenario || g.layer != *layer)) continue;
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
  std::string file;  // the SVG gnuplot writes
  std::string data_uri;
};

// where a figure goes on the page
std::string PlaceOf(const std::string& scenario, ActuationLayer layer) { return scenario + "/" + LayerName(layer); }
constexpr const char* kPlaceHeadline = "#headline";
constexpr const char* kPlaceFigures = "#figures";
constexpr const char* kPlaceLatency = "#latency";
std::string FrontierPlace(const Frontier& f) { return "frontier:" + PlaceOf(f.scenario, f.layer); }

// at most this many lines in one plot: passive and four laws (and a reference curve)
constexpr std::size_t kLawsPerPlot = 4;

// the laws of a figure in plots of at most kLawsPerPlot: the paper's laws first (in its
// order), then the others in their order
std::vector<std::vector<std::string>> LineSets(const std::vector<std::string>& laws) {
  std::vector<std::string> paper, others;
  for (std::string_view c : controllers::PaperControllers()) {
    if (c != "passive" && std::find(laws.begin(), laws.end(), c) != laws.end()) paper.emplace_back(c);
  }
  for (const std::string& c : laws) {
    if (std::find(paper.begin(), paper.end(), c) == paper.end()) others.push_back(c);
  }
  std::vector<std::vector<std::string>> sets;
  for (const auto* list : {&paper, &others}) {
    for (std::size_t i = 0; i < list->size(); i += kLawsPerPlot) {
      sets.emplace_back(list->begin() + static_cast<std::ptrdiff_t>(i),
                        list->begin() + static_cast<std::ptrdiff_t>(std::min(list->size(), i + kLawsPerPlot)));
    }
  }
  return sets;
}

// the law's line in every figure: a colour and a dash fixed by its place in the paper's
// order, then in the registry (passive black and solid); other labels grey. Without the dash
// (`dashed` false) for points.
std::string LineStyle(const std::string& controller, bool dashed = true) {
  constexpr const char* kPalette[] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd",
                                      "#8c564b", "#e377c2", "#bcbd22", "#17becf", "#7f7f7f"};
  if (controller == "passive") return dashed ? "lc rgb '#000000' dt 1 lw 1.6" : "lc rgb '#000000'";
  std::vector<std::string_view> order;
  for (std::string_view c : controllers::PaperControllers()) {
    if (c != "passive") order.push_back(c);
  }
  for (const controllers::ControllerEntry& e : controllers::Registry()) {
    if (e.name != "passive" && std::find(order.begin(), order.end(), e.name) == order.end()) order.push_back(e.name);
  }
  const auto it = std::find(order.begin(), order.end(), controller);
  if (it == order.end()) return dashed ? "lc rgb '#aaaaaa' dt 3 lw 1.3" : "lc rgb '#aaaaaa'";
  const auto index = static_cast<std::size_t>(it - order.begin());
  const std::string colour = "lc rgb '" + std::string(kPalette[index % std::size(kPalette)]) + "'";
  return dashed ? colour + " dt " + std::to_string(1 + (index / std::size(kPalette)) % 4) + " lw 1.3" : colour;
}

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

// the PSD up to 100 Hz, thinned to at most 60 points per decade (log spacing)
std::string PsdData(const analysis::Psd& psd) {
  std::ostringstream out;
  double last = 0.0;
  for (std::size_t k = 1; k < psd.frequency_hz.size(); ++k) {
    const double f = psd.frequency_hz[k];
    if (f > 100.0) break;
    if (psd.density[k] <= 0.0 || (last > 0.0 && std::log10(f / last) < 1.0 / 60.0)) continue;
    out << Num9(f) << ' ' << Num9(psd.density[k]) << '\n';
    last = f;
  }
  return out.str();
}

// time histories are drawn over the first kDrawWindow_s of the plot window, from at most
// kMaxTimeSamples samples (every k-th sample)
constexpr double kDrawWindow_s = 2.0;
constexpr std::size_t kMaxTimeSamples = 300;

// the coordinates of a path's d='…' to 0.1 px (gnuplot writes 0.01 px)
std::string RoundPathData(const std::string& line) {
  const auto d = line.find(" d='");
  if (d == std::string::npos) return line;
  const auto end = line.find('\'', d + 4);
  if (end == std::string::npos) return line;
  std::string out = line.substr(0, d + 4);
  std::size_t i = d + 4;
  while (i < end) {
    if (std::isdigit(static_cast<unsigned char>(line[i]))) {
      std::size_t j = i;
      while (j < end && (std::isdigit(static_cast<unsigned char>(line[j])) || line[j] == '.')) ++j;
      char buf[32];
      std::snprintf(buf, sizeof buf, "%.1f", std::strtod(line.substr(i, j - i).c_str(), nullptr));
      out += buf;
      i = j;
    } else {
      out += line[i++];
    }
  }
  return out + line.substr(end);
}

// gnuplot's SVG, smaller and drawn the same: no indentation, titles or empty groups, and
// each distinct attribute set of its style groups (<g fill=… stroke-linecap=…>) one CSS class
std::string MinifySvg(const std::string& svg) {
  std::vector<std::string> lines;
  std::map<std::string, std::string> classes;  // attributes → class
  std::istringstream in(svg);
  std::string line;
  while (std::getline(in, line)) {
    const auto b = line.find_first_not_of(" \t\r");
    if (b == std::string::npos) continue;
    line = line.substr(b, line.find_last_not_of(" \t\r") - b + 1);
    if (line.starts_with("<title>") || line.starts_with("<desc>")) continue;
    const auto opening_group = [](const std::string& l) {
      return l.starts_with("<g ") && l.ends_with(">") && !l.ends_with("/>") && l.find('<', 1) == std::string::npos;
    };
    const bool opening = opening_group(line);
    if (line == "</g>" && !lines.empty() && opening_group(lines.back())) {
      lines.pop_back();  // an empty group
      continue;
    }
    if (line.starts_with("<path ")) line = RoundPathData(line);
    if (opening && line.find("stroke-linecap=") != std::string::npos && line.find('\'') == std::string::npos) {
      const std::string attributes = line.substr(3, line.size() - 4);
      const auto [it, added] = classes.emplace(attributes, "c" + std::to_string(classes.size()));
      line = "<g class=\"" + it->second + "\">";
    }
    lines.push_back(std::move(line));
  }
  if (std::find(lines.begin(), lines.end(), "<defs>") == lines.end()) return svg;  // nowhere for the rules
  // the classes' rules: name="value" pairs as name:value
  std::string css = "<style>";
  for (const auto& [attributes, name] : classes) {
    css += "." + name + "{";
    std::size_t pos = 0;
    while (true) {
      const auto eq = attributes.find("=\"", pos);
      if (eq == std::string::npos) break;
      const auto end = attributes.find('"', eq + 2);
      const auto start = attributes.find_first_not_of(' ', pos);
      css += attributes.substr(start, eq - start) + ":" + attributes.substr(eq + 2, end - eq - 2) + ";";
      pos = end + 1;
    }
    css += "}";
  }
  css += "</style>";
  std::string out;
  out.reserve(svg.size() / 2);
  bool styled = false;
  for (const std::string& l : lines) {
    if (!styled && l == "<defs>") {
      out += css + "\n";
      styled = true;
    }
    out += l + "\n";
  }
  return out;
}

// an SVG as a data URI: percent-encoded where a URI or the HTML attribute needs it
std::string SvgDataUri(const std::string& svg) {
  // '&' as the HTML attribute needs it, the others as the URI does
  return "data:image/svg+xml;charset=utf-8," +
         Substitute(svg, {{'%', "%25"}, {'#', "%23"}, {'"', "%22"}, {'<', "%3C"}, {'>', "%3E"}, {'\n', "%0A"},
                          {'\t', "%09"}, {'&', "&amp;"}});
}

// columns: 1 t, 2–4 seat a v x, 5–7 reference a v x, 8–10 e1 e2 e3, 11 demanded, 12 produced
std::string TimeData(const RunPlot& p) {
  std::ostringstream out;
  const std::vector<double>* cols[] = {&p.time_s,           &p.seat_accel_m_per_s2,     &p.seat_vel_m_per_s,
                                       &p.seat_disp_m,      &p.ref_seat_accel_m_per_s2, &p.ref_seat_vel_m_per_s,
                                       &p.ref_seat_disp_m,  &p.e1_m_s,                  &p.e2_m,
                                       &p.e3_m_per_s,       &p.demanded_force_n,        &p.produced_force_n};
  std::size_t n = 0;
  while (n < p.time_s.size() && p.time_s[n] < p.time_s.front() + kDrawWindow_s) ++n;
  const std::size_t stride = std::max<std::size_t>(1, (n + kMaxTimeSamples - 1) / kMaxTimeSamples);
  for (std::size_t i = 0; i < n; i += stride) {
    for (std::size_t c = 0; c < std::size(cols); ++c) out << (c ? " " : "") << Num9((*cols[c])[i]);
    out << '\n';
  }
  return out.str();
}

bool AnyFinite(const std::vector<double>& v) {
  return std::any_of(v.begin(), v.end(), [](double x) { return std::isfinite(x); });
}

// the gnuplot job: data files, one script, the figures it draws and where they go
struct PlotJob {
  std::map<std::string, std::string> files;
  std::ostringstream script;
  std::map<std::string, std::vector<Figure>> placed;  // place → figures in drawing order
  std::vector<std::string> outputs;
  std::vector<std::size_t> figure_starts;  // script offset of each output's figure
};

// gnuplot's SVG terminal writes its first page of a process a little differently (a
// group's stroke colour), so every process draws a page to /dev/null first: the figures
// are then the same text however they are split among processes
constexpr const char* kScriptPreamble =
    "set encoding utf8\nset terminal svg\nset output '/dev/null'\nplot 0 notitle\nset output\n";

// starts a figure: a fresh state, the SVG terminal and the output file; the key outside
// the plot area, below it
void BeginFigure(PlotJob& job, const std::string& file, int width, int height) {
  job.figure_starts.push_back(static_cast<std::size_t>(job.script.tellp()));
  job.script << "reset\nset terminal svg size " << width << "," << height
             << " noenhanced font 'sans,9'\nset output " << Quote(file)
             << "\nset grid\nset key outside below horizontal maxrows 2 samplen 2.5\n";
  job.outputs.push_back(file);
}

// the runs of one (scenario, layer): (data file, controller) by controller
using RunFiles = std::map<std::string, std::string>;

// one curve per law of `laws` (passive first when it ran) of column `col` of its data file,
// drawn `with` (gnuplot's style: "lines", "linespoints pt 7 ps 0.7"), then the reference
// of the first run when `ref_col` > 0
std::string Curves(const RunFiles& runs, const std::vector<std::string>& laws, int col, int ref_col,
                   bool with_passive, const std::string& with = "lines") {
  std::vector<std::string> lines;
  if (with_passive && runs.contains("passive")) lines.emplace_back("passive");
  for (const auto& l : laws) {
    if (runs.contains(l)) lines.push_back(l);
  }
  std::ostringstream out;
  out << "plot ";
  for (std::size_t i = 0; i < lines.size(); ++i) {
    out << (i ? ", " : "") << Quote(runs.at(lines[i])) << " using 1:" << col << " with " << with << " "
        << LineStyle(lines[i]) << " title " << Quote(lines[i]);
  }
  if (ref_col > 0 && !lines.empty()) {
    out << ", " << Quote(runs.at(lines.front())) << " using 1:" << ref_col
        << " with lines dt 2 lw 1.6 lc rgb '#555555' title 'reference model'";
  }
  if (lines.empty()) out << "NaN notitle";
  return out.str() + "\n";
}

std::string LawList(const std::vector<std::string>& laws) {
  std::string out;
  for (const auto& l : laws) out += (out.empty() ? "" : ", ") + l;
  return out;
}

// per (scenario, layer): the PSD, one plot per line set; where the scenario has no
// frontier, the time histories and tracking errors of the first line set and the force
// of backstepping_smc (the paper's Figs. 10–14 and 18)
void AddScenarioFigures(PlotJob& job, const std::vector<RunPlot>& plots, const std::vector<Frontier>& frontiers) {
  job.script << kScriptPreamble;
  const std::vector<Group> groups = GroupsOf(plots);
  for (std::size_t gi = 0; gi < groups.size(); ++gi) {
    const Group& g = groups[gi];
    const std::string where = g.scenario + ", layer " + LayerName(g.layer);
    const std::string stem = "g" + std::to_string(gi);
    const std::string id_stem = g.scenario + "-" + LayerName(g.layer);
    const std::string place = PlaceOf(g.scenario, g.layer);
    const bool frontier = std::any_of(frontiers.begin(), frontiers.end(), [&](const Frontier& f) {
      return f.scenario == g.scenario && f.layer == g.layer;
    });
    RunFiles psd_runs, time_runs;
    std::vector<std::string> laws;
    const RunPlot* force_run = nullptr;
    for (std::size_t ri = 0; ri < plots.size(); ++ri) {
      const RunPlot& p = plots[ri];
      double v = 0.0;
      if (p.scenario != g.scenario || p.layer != g.layer || (p.controller != "passive" && PassiveVoltage(p.controller, &v))) {
        continue;
      }
      if (p.controller != "passive") laws.push_back(p.controller);
      const std::string run_stem = stem + "_r" + std::to_string(ri);
      if (!p.seat_accel_psd.density.empty()) {
        job.files[run_stem + "_psd.dat"] = PsdData(p.seat_accel_psd);
        psd_runs[p.controller] = run_stem + "_psd.dat";
      }
      if (!p.time_s.empty() && !frontier) {
        job.files[run_stem + "_t.dat"] = TimeData(p);
        time_runs[p.controller] = run_stem + "_t.dat";
        if (p.controller == "backstepping_smc" && AnyFinite(p.demanded_force_n)) force_run = &p;
      }
    }
    const auto sets = LineSets(laws);
    const std::size_t panels = std::max<std::size_t>(1, sets.size());

    // Fig. 14: the PSD, log-log, a plot per line set, 4–12 Hz shaded
    if (!psd_runs.empty()) {
      const std::string file = stem + "_psd.svg";
      BeginFigure(job, file, 1100, 400);
      job.script << "set multiplot layout 1," << panels << " title " << Quote("Seat acceleration PSD — " + where)
                 << "\nset logscale xy\nset xrange [0.5:100]\nset format y '%.0e'\n"
                 << "set xlabel 'frequency (Hz)'\nset ylabel 'PSD ((m/s²)²/Hz)'\n"
                 << "set object 1 rect from first 4, graph 0 to first 12, graph 1 behind "
                    "fillcolor rgb '#eeeeee' fillstyle solid noborder\n";
      for (std::size_t k = 0; k < panels; ++k) {
        job.script << Curves(psd_runs, sets.empty() ? std::vector<std::string>{} : sets[k], 2, 0, true);
      }
      job.script << "unset multiplot\n";
      job.placed[place].push_back({"fig14-" + id_stem,
                                   "Seat acceleration PSD (Welch, Hann, 50 % overlap), log-log, grey: 4–12 Hz where "
                                   "organs resonate; passive (black) in every plot (cf. the paper's Fig. 14).",
                                   file, {}});
    }
    if (time_runs.empty()) continue;
    const std::vector<std::string> first = sets.empty() ? std::vector<std::string>{} : sets.front();

    // Fig. 11–13: seat acceleration, velocity, displacement against the reference model
    const std::string file = stem + "_fig11.svg";
    BeginFigure(job, file, 1100, 760);
    job.script << "set multiplot layout 3,1 title "
               << Quote("Seat motion against the reference model — " + where) << "\nset xlabel 'time (s)'\n"
               << "set ylabel 'acceleration (m/s²)'\n" << Curves(time_runs, first, 2, 5, true)
               << "set ylabel 'velocity (m/s)'\n" << Curves(time_runs, first, 3, 6, true)
               << "set ylabel 'displacement (m)'\n" << Curves(time_runs, first, 4, 7, true)
               << "unset multiplot\n";
    job.placed[place].push_back({"fig11-" + id_stem,
                                 "Seat acceleration, velocity and displacement of passive and " + LawList(first) +
                                     " against the approximate-skyhook reference model (grey, dashed), the first "
                                     "seconds after settling (cf. the paper's Figs. 11–13).",
                                 file, {}});

    // Fig. 10: tracking errors e1, e2, e3
    if (!first.empty()) {
      const std::string f10 = stem + "_fig10.svg";
      BeginFigure(job, f10, 1100, 700);
      job.script << "set multiplot layout 3,1 title " << Quote("Tracking errors — " + where) << "\n"
                 << "set format y '%.1e'\nset xlabel 'time (s)'\n"
                 << "set ylabel 'e1 (m·s)'\n" << Curves(time_runs, first, 8, 0, false)
                 << "set ylabel 'e2 (m)'\n" << Curves(time_runs, first, 9, 0, false)
                 << "set ylabel 'e3 (m/s)'\n" << Curves(time_runs, first, 10, 0, false)
                 << "unset multiplot\n";
      job.placed[place].push_back({"fig10-" + id_stem,
                                   "Tracking errors e1 = ∫(z_s − z_rs) dt, e2 = z_s − z_rs, e3 = ż_s − ż_rs of " +
                                       LawList(first) + " (cf. the paper's Fig. 10).",
                                   f10, {}});
    }

    // Fig. 18: demanded against produced force of backstepping_smc
    if (force_run != nullptr) {
      const std::string data = time_runs.at("backstepping_smc");
      const std::string f18 = stem + "_fig18.svg";
      BeginFigure(job, f18, 1100, 340);
      job.script << "set title " << Quote("backstepping_smc force — " + where)
                 << "\nset xlabel 'time (s)'\nset ylabel 'force (N)'\n"
                 << "plot " << Quote(data) << " using 1:11 with lines lw 1.3 lc rgb '#1f77b4' title 'demanded', "
                 << Quote(data) << " using 1:12 with lines lw 1.3 lc rgb '#d62728' dt 2 title 'produced'\n";
      job.placed[place].push_back({"fig18-" + id_stem,
                                   "Force demanded by backstepping_smc (after the semi-active gate) against the force "
                                   "the damper produced (cf. the paper's Fig. 18).",
                                   f18, {}});
    }
  }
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
    const std::string file = stem + ".svg";
    BeginFigure(job, file, 1000, 480);
    const std::string where = f.scenario + ", layer " + LayerName(f.layer);
    job.script << "set title " << Quote("Comfort against working space — " + where) << "\n"
               << "set xlabel 'stroke RMS (mm)'\nset ylabel 'seat a_w (m/s²)'\n"
               << "set offsets graph 0.05, graph 0.15, graph 0.05, graph 0.05\n"
               << "plot " << Quote(stem + "_curve.dat") << " using 1:2 with lines lw 2 lc rgb 'black' title 'passive frontier', "
               << Quote(stem + "_passive.dat") << " using 1:2 with points pt 6 ps 1.2 lc rgb 'black' title 'passive 0…φ_max', "
               << Quote(stem + "_passive.dat") << " using 1:2:4 with labels offset 0,-1 font 'sans,7' tc rgb '#555555' notitle, "
               << Quote(stem + "_laws.dat") << " using 1:2 with points pt 7 ps 1.2 lc rgb '#1f77b4' title 'controllers', "
               << Quote(stem + "_laws.dat") << " using 1:2:4 with labels left offset 0.8,0.4 font 'sans,7' notitle, "
               << Quote(stem + "_passive.dat") << " using 1:($3>0?$2:1/0) with points pt 6 ps 2.4 lc rgb '#d62728' "
               << "title 'end-stop impacts', " << Quote(stem + "_laws.dat")
               << " using 1:($3>0?$2:1/0) with points pt 6 ps 2.4 lc rgb '#d62728' notitle\n";
    job.placed[FrontierPlace(f)].push_back(
        {"frontier-" + f.scenario + "-" + LayerName(f.layer),
         "Seat a_w against stroke RMS, means over " + std::to_string(f.roads) + (f.roads == 1 ? " road" : " roads") +
             ": passive at constant voltages (open circles, the frontier through the non-dominated ones) and each "
             "controller (filled). Below the line: better comfort than any passive setting using no more travel. "
             "Best passive: " + f.best_passive + ".",
         file, {}});
  }
}

// the headline as one figure: a row of plots per group, a plot per line set; each law's
// figure per column with its 95 % interval, zero (passive) drawn
void AddOverviewFigure(PlotJob& job, const std::vector<HeadlineGroup>& groups) {
  std::size_t columns = 1;
  std::vector<std::vector<std::vector<std::string>>> sets;
  for (const HeadlineGroup& g : groups) {
    std::vector<std::string> laws;
    for (const HeadlineRow& r : g.rows) laws.push_back(r.controller);
    sets.push_back(LineSets(laws));
    columns = std::max(columns, sets.back().size());
  }
  if (groups.empty()) return;
  const std::string file = "overview.svg";
  BeginFigure(job, file, 1100, static_cast<int>(60 + 250 * groups.size()));
  job.script << "set multiplot layout " << groups.size() << "," << columns << "\n"
             << "set bars 0.5\nset ylabel '%'\nset xtics rotate by 30 right font 'sans,8'\n";
  for (std::size_t gi = 0; gi < groups.size(); ++gi) {
    const HeadlineGroup& g = groups[gi];
    job.script << "set title " << Quote(g.title) << " font 'sans,9'\nset xrange [-0.5:" << static_cast<double>(g.columns.size()) - 0.5
               << "]\nset xtics (";
    for (std::size_t ci = 0; ci < g.columns.size(); ++ci) {
      job.script << (ci ? ", " : "") << Quote(g.columns[ci].label) << " " << ci;
    }
    job.script << ")\n";
    for (std::size_t k = 0; k < columns; ++k) {
      const std::vector<std::string> none;
      const std::vector<std::string>& set = k < sets[gi].size() ? sets[gi][k] : none;
      std::ostringstream plot;
      plot << "plot 0 with lines lc rgb '#000000' lw 1.6 title 'passive'";
      for (std::size_t li = 0; li < set.size(); ++li) {
        const auto row = std::find_if(g.rows.begin(), g.rows.end(),
                                      [&](const HeadlineRow& r) { return r.controller == set[li]; });
        std::ostringstream data;
        for (std::size_t ci = 0; ci < g.columns.size(); ++ci) {
          const HeadlineCell& cell = row->cells[ci];
          if (!cell.present || !std::isfinite(cell.figure.mean)) continue;
          const double x = static_cast<double>(ci) + 0.12 * (static_cast<double>(li) - 0.5 * static_cast<double>(set.size() - 1));
          data << Num9(x) << ' ' << Num9(cell.figure.mean) << ' '
               << Num9(std::isfinite(cell.figure.half_width) ? cell.figure.half_width : 0.0) << '\n';
        }
        const std::string name = "overview_g" + std::to_string(gi) + "_" + std::to_string(k) + "_" + std::to_string(li) + ".dat";
        job.files[name] = data.str();
        plot << ", " << Quote(name) << " using 1:2:3 with yerrorbars pt 7 ps 0.8 " << LineStyle(set[li], false) << " title "
             << Quote(set[li]);
      }
      job.script << plot.str() << "\n";
    }
  }
  job.script << "unset multiplot\n";
  job.placed[kPlaceHeadline].push_back(
      {"overview",
       "The headline as a figure: each law's frontier gain (where the scenario has a passive frontier) or a_w "
       "reduction against 0 V passive, %, the mean over roads with its 95 % interval (bars); above zero is better "
       "than passive. A row per scenario group, the paper's laws first, then the others.",
       file, {}});
}

// ISO 8608 roads (generator iso_filtered): each controller's a_w against the class and the
// speed, a line per controller, a plot per line set
void AddSpeedClassFigure(PlotJob& job, const Config& config, const std::vector<RunRecord>& records) {
  struct Point {
    std::string iso_class;
    double speed = 0.0;
    std::string scenario;
  };
  std::vector<Point> points;
  for (const ScenarioDef& s : config.scenarios) {
    if (s.generator != "iso_filtered" || !s.params.contains("iso_class") || !s.params.contains("speed_m_per_s")) continue;
    if (std::none_of(records.begin(), records.end(), [&](const RunRecord& r) { return r.scenario == s.name; })) continue;
    points.push_back({s.params["iso_class"].get<std::string>(), s.params["speed_m_per_s"].get<double>(), s.name});
  }
  if (points.size() < 2) return;
  std::sort(points.begin(), points.end(), [](const Point& a, const Point& b) {
    return std::tie(a.iso_class, a.speed) < std::tie(b.iso_class, b.speed);
  });
  // the first layer they ran on
  ActuationLayer layer = ActuationLayer::kMr;
  for (const RunRecord& r : records) {
    if (r.scenario == points.front().scenario) {
      layer = r.layer;
      break;
    }
  }
  const auto means = MeanOverRepetitions(records);
  std::vector<std::string> laws;
  for (const RunRecord& r : records) {
    double v = 0.0;
    if (r.scenario == points.front().scenario && r.layer == layer && r.controller != "passive" &&
        !PassiveVoltage(r.controller, &v) && std::find(laws.begin(), laws.end(), r.controller) == laws.end()) {
      laws.push_back(r.controller);
    }
  }
  const auto sets = LineSets(laws);
  const std::size_t panels = std::max<std::size_t>(1, sets.size());
  RunFiles files;
  for (const std::string& c : [&] {
         std::vector<std::string> all{"passive"};
         all.insert(all.end(), laws.begin(), laws.end());
         return all;
       }()) {
    std::ostringstream data;
    for (std::size_t i = 0; i < points.size(); ++i) {
      const auto it = means.find(GroupKey{points[i].scenario, layer, c});
      data << i << ' ' << Num9(it == means.end() ? std::nan("") : At(it->second, "seat_a_w_m_per_s2")) << '\n';
    }
    const std::string name = "speed_" + c + ".dat";
    job.files[name] = data.str();
    files[c] = name;
  }
  const std::string file = "speed_class.svg";
  BeginFigure(job, file, 1100, 380);
  job.script << "set multiplot layout 1," << panels << " title "
             << Quote("Seat a_w on ISO 8608 roads by class and speed — layer " + LayerName(layer)) << "\n"
             << "set ylabel 'a_w (m/s²)'\nset xrange [-0.3:" << static_cast<double>(points.size()) - 0.7 << "]\nset xtics (";
  for (std::size_t i = 0; i < points.size(); ++i) {
    job.script << (i ? ", " : "") << Quote(points[i].iso_class + " " + Dec(points[i].speed, 0) + " m/s") << " " << i;
  }
  job.script << ")\n";
  for (std::size_t k = 0; k < panels; ++k) {
    job.script << Curves(files, sets.empty() ? std::vector<std::string>{} : sets[k], 2, 0, true,
                         "linespoints pt 7 ps 0.7");
  }
  job.script << "unset multiplot\n";
  job.placed[kPlaceFigures].push_back({"speed-class",
                                       "Seat a_w (mean over roads) on the ISO 8608 roads of the job, by road class "
                                       "and speed, a line per controller; passive in every plot.",
                                       file, {}});
}

// the control-cycle latency per controller: p50, p99 and maximum, log scale, the period drawn
void AddLatencyFigure(PlotJob& job, const std::vector<LatencyRow>& rows, double period_s) {
  if (rows.empty()) return;
  std::ostringstream data;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    data << i << ' ' << Num9(rows[i].p50_us) << ' ' << Num9(rows[i].p99_us) << ' ' << Num9(rows[i].max_us) << '\n';
  }
  job.files["latency.dat"] = data.str();
  const std::string file = "latency.svg";
  BeginFigure(job, file, 1100, 380);
  double top = 3e6 * period_s;
  for (const LatencyRow& r : rows) top = std::max(top, 2.0 * r.max_us);
  job.script << "set title 'Control-cycle latency per controller (every run, in-simulation)'\n"
             << "set logscale y\nset ylabel 'µs'\nset yrange [*:" << Num9(top) << "]\nset xrange [-0.5:" << static_cast<double>(rows.size()) - 0.5
             << "]\nset xtics rotate by 30 right font 'sans,8' (";
  for (std::size_t i = 0; i < rows.size(); ++i) job.script << (i ? ", " : "") << Quote(rows[i].controller) << " " << i;
  job.script << ")\nplot 'latency.dat' using 1:2 with points pt 7 ps 1 lc rgb '#1f77b4' title 'p50 (median run)', "
             << "'latency.dat' using 1:3 with points pt 5 ps 1 lc rgb '#ff7f0e' title 'p99 (worst run)', "
             << "'latency.dat' using 1:4 with points pt 9 ps 1.2 lc rgb '#d62728' title 'max (worst run)', "
             << Num9(1e6 * period_s) << " with lines dt 2 lw 1.6 lc rgb '#000000' title "
             << Quote("control period " + Dec(1e6 * period_s, 0) + " µs") << "\n";
  job.placed[kPlaceLatency].push_back({"latency",
                                       "Control-cycle latency (observation → controller → gate and inverse model → "
                                       "command) of every controller over all its runs, against the control period.",
                                       file, {}});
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
h1{font-size:1.5em;margin:.3em 0}h2{border-bottom:1px solid #ccc;padding-bottom:.2em;margin-top:1.4em}
h3{margin:.8em 0 .3em}
table{border-collapse:collapse;margin:.5em 0;font-size:.84em}
th,td{border:1px solid #ccc;padding:.2em .45em}th{background:#f3f3f3}
td:not(:first-child){text-align:right;font-variant-numeric:tabular-nums;white-space:nowrap}
td.best{font-weight:bold;background:#e8f4e8}td.moved{font-weight:bold;background:#fdecc8}td.same{color:#888}tr.ref td{background:#fafafa;font-style:italic}
figure{margin:.8em 0}figure img{max-width:100%;border:1px solid #eee}figcaption{font-size:.85em;color:#444}
details{border:1px solid #ddd;border-radius:3px;margin:.4em 0;padding:.2em .6em}
details>summary{cursor:pointer;font-weight:bold;padding:.2em 0}
.note{background:#fff4e5;border-left:4px solid #f0a020;padding:.6em .8em}
.notes{font-size:.85em;color:#444;margin:.2em 0 .8em}
nav a{margin-right:1em}
@media print{details:not([open]){page-break-inside:avoid}nav{display:none}})";

std::string Details(const std::string& summary, const std::string& body, bool open = false) {
  return std::string("<details") + (open ? " open" : "") + "><summary>" + Escape(summary) + "</summary>\n" + body +
         "</details>\n";
}

}  // namespace

std::string HeadlineHtml(const std::vector<HeadlineGroup>& groups) {
  std::ostringstream h;
  for (const HeadlineGroup& g : groups) {
    bool frontier = false;
    for (const HeadlineColumn& c : g.columns) frontier = frontier || c.frontier;
    h << "<h3>" << Escape(g.title) << "</h3>\n<table class=\"headline\">\n<thead><tr><th>controller</th>";
    for (const HeadlineColumn& c : g.columns) h << "<th>" << Escape(c.label) << "</th>";
    h << "</tr></thead>\n<tbody>\n<tr class=\"ref\"><td>0 V passive a_w m/s²</td>";
    for (const HeadlineColumn& c : g.columns) h << "<td>" << Dec(c.passive_a_w_m_per_s2, 3) << "</td>";
    h << "</tr>\n";
    if (frontier) {
      h << "<tr class=\"ref\"><td>best passive a_w m/s²</td>";
      for (const HeadlineColumn& c : g.columns) {
        h << "<td>" << (c.frontier ? Dec(c.best_passive_a_w_m_per_s2, 3) + " (" + Escape(c.best_passive) + ")" : "—")
          << "</td>";
      }
      h << "</tr>\n";
    }
    for (const HeadlineRow& row : g.rows) {
      h << "<tr><td>" << Escape(row.controller) << "</td>";
      for (const HeadlineCell& cell : row.cells) {
        const char* cls = cell.best ? " class=\"best\"" : cell.indistinguishable ? " class=\"same\"" : "";
        h << "<td" << cls << ">" << Escape(HeadlineCellText(cell)) << "</td>";
      }
      h << "</tr>\n";
    }
    h << "</tbody></table>\n";
    if (!g.notes.empty()) {
      h << "<ul class=\"notes\">";
      for (const std::string& n : g.notes) h << "<li>" << Escape(n) << "</li>";
      h << "</ul>\n";
    }
  }
  return h.str();
}

std::string HtmlEscape(std::string_view text) { return Escape(text); }

std::string HtmlPage(const std::string& title, const std::string& body) {
  return "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>" + Escape(title) +
         "</title>\n<style>\n" + kStyle + "\n</style>\n</head>\n<body>\n<h1>" + Escape(title) + "</h1>\n" + body +
         "</body>\n</html>\n";
}

HtmlReport RenderHtmlReport(const Config& config, const std::vector<RunRecord>& records,
                            const std::vector<RunPlot>& plots, const ReportOptions& options) {
  HtmlReport report;
  const std::vector<Frontier> frontiers = ComputeFrontiers(records);
  const std::vector<HeadlineGroup> headline = ComputeHeadline(records, config, options.blocks);
  const std::vector<LatencyRow> latency = ControlCycleLatency(records);
  const double period = config.spec.sim.dt_ctrl_s;
  PlotJob job;
  AddScenarioFigures(job, InRecordOrder(plots, records), frontiers);
  if (!plots.empty()) {
    // figures of the metrics need no series, but a job without series draws none
    AddOverviewFigure(job, headline);
    AddFrontierFigures(job, frontiers);
    AddSpeedClassFigure(job, config, records);
    AddLatencyFigure(job, latency, period);
  }
  if (job.outputs.empty()) {
    report.note = "No figures: the job kept no time series to plot.";
  } else {
    const GnuplotResult drawn = Draw(GnuplotCommand(options.gnuplot), job, options.jobs);
    if (drawn.ok) {
      report.has_figures = true;
      for (auto& [place, figures] : job.placed) {
        for (Figure& f : figures) f.data_uri = SvgDataUri(MinifySvg(drawn.outputs.at(f.file)));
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
  const auto figures_at = [&](const std::string& place) {
    std::string out;
    const auto it = job.placed.find(place);
    if (!report.has_figures || it == job.placed.end()) return out;
    for (const Figure& f : it->second) out += FigureHtml(f);
    return out;
  };

  std::ostringstream h;
  h << "<nav><a href=\"#headline\">Headline</a>" << (frontiers.empty() ? "" : "<a href=\"#verdict\">Frontier</a>")
    << "<a href=\"#comfort\">Scenarios</a><a href=\"#figures\">Figures</a><a href=\"#latency\">Latency</a>";
  for (const ReportSection& s : options.sections) h << "<a href=\"#" << Escape(s.id) << "\">" << Escape(s.title) << "</a>";
  h << "<a href=\"#summary\">Job</a><a href=\"#definitions\">Definitions</a></nav>\n";

  // the first screen: the headline and its figure
  h << "<section id=\"headline\">\n<h2>Headline</h2>\n<p class=\"notes\">Per scenario group: each law's frontier "
       "gain (a_w below the passive frontier at the same stroke RMS) where the scenario has one, else its a_w "
       "reduction against 0 V passive; %, positive is better, the mean over roads ± the 95 % interval paired by "
       "road. Bold: the best of its column; grey ≈: indistinguishable from passive. "
    << Escape(LatencyHeadline(latency, period)) << "</p>\n"
    << HeadlineHtml(headline) << figures_at(kPlaceHeadline) << "</section>\n";

  // the frontier: one fold per scenario
  if (!frontiers.empty()) {
    h << "<section id=\"verdict\">\n" << MarkdownToHtml(FrontierIntro(), 0);
    for (const Frontier& f : frontiers) {
      h << Details(FrontierHeading(f), MarkdownToHtml(FrontierSection(f, config), 1) + figures_at(FrontierPlace(f)));
    }
    h << "</section>\n";
  }

  // per scenario and layer: its comfort tables and figures, folded
  h << "<section id=\"comfort\">\n<h2>Scenarios: comfort, road holding, actuation and figures</h2>\n";
  for (const Group& g : GroupsOf(records)) {
    const int reps = PassiveRuns(records, g);
    h << Details(g.scenario + " — layer " + LayerName(g.layer) +
                     (reps > 1 ? " (mean of " + std::to_string(reps) + " seeds)" : ""),
                 MarkdownToHtml(ComfortTables(records, config.analysis, g.scenario, g.layer), 0) +
                     figures_at(PlaceOf(g.scenario, g.layer)));
  }
  h << "</section>\n";

  h << "<section id=\"figures\">\n<h2>Figures across scenarios</h2>\n";
  if (!report.note.empty()) h << "<p class=\"note\" id=\"figures-note\">" << Escape(report.note) << "</p>\n";
  if (report.has_figures) {
    h << "<p class=\"notes\">Drawn by gnuplot; the scenario figures (in each scenario's fold) from the first "
         "repetition, time histories over " << Dec(kDrawWindow_s, 1) << " s from at most "
      << kMaxTimeSamples << " samples. One colour and dash per controller in every figure.</p>\n"
      << figures_at(kPlaceFigures);
  }
  h << "</section>\n";

  h << "<section id=\"latency\">\n"
    << Details("Control-cycle latency per controller",
               MarkdownToHtml(LatencyMarkdown(latency, period), 0) + figures_at(kPlaceLatency))
    << "</section>\n";

  for (const ReportSection& s : options.sections) {
    h << "<section id=\"" << Escape(s.id) << "\">\n<h2>" << Escape(s.title) << "</h2>\n"
      << Details(s.title, MarkdownToHtml(s.markdown, 1), s.open) << "</section>\n";
  }

  h << "<section id=\"summary\">\n<h2>Job</h2>\n<table>\n";
  for (const auto& [label, value] : JobFacts(config, records)) {
    h << "<tr><th>" << Escape(label) << "</th><td style=\"text-align:left;white-space:normal\">" << Escape(value)
      << "</td></tr>\n";
  }
  h << "</table>\n</section>\n";

  const analysis::Psd* any_psd = nullptr;
  for (const RunPlot& p : plots) {
    if (!p.seat_accel_psd.density.empty()) any_psd = &p.seat_accel_psd;
  }
  h << "<section id=\"definitions\">\n<h2>Definitions</h2>\n<ul>\n"
    << "<li>Every metric is taken over t ≥ settle_s; tables show means over the repetitions of a random "
       "road, reductions are against passive on the same road (positive: lower than passive). "
       "The Paper tables' \"mean abs\" column is the mean of |x| (the paper's Tables 3-5 \"Mean\").</li>\n"
    << "<li>Headline ≈ causes: locked — 0 V passive's damper force RMS under half the 0 V yield force of the "
       "model damper (no voltage makes the damper softer); idle — the law's mean command under 2.5 % of φ_max; "
       "otherwise the difference is within the spread over the roads.</li>\n"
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
    << "</ul>\n</section>\n";
  report.html = HtmlPage(options.title, h.str());
  return report;
}

std::string JobHtmlReport(const Config& config, const std::vector<RunRecord>& records,
                          const std::vector<RunPlot>& plots, const std::string& title,
                          std::vector<ReportSection> sections, int jobs, std::vector<HeadlineBlock> blocks) {
  ReportOptions options;
  options.blocks = std::move(blocks);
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
  // the page shows the headline and the frontier itself, and the comfort tables per scenario
  const std::string page_tables =
      MatrixSummaryTable(records) + PaperTables(records) + HilTables(records) + FailedRunsTable(records);
  out.files["report.html"] =
      JobHtmlReport(config, records, plots, title, {{"tables", "Tables 3-5 and the matrix summary", page_tables}}, jobs, blocks);
  char size[32];
  std::snprintf(size, sizeof size, "%.1f", static_cast<double>(out.files["report.html"].size()) / (1024.0 * 1024.0));
  stage("report.html: " + std::string(size) + " MB");
  return out;
}

}  // namespace seatbench::bench
