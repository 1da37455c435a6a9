#include "bench/report/figures.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iterator>
#include <sstream>

#include "analysis/iso2631.hpp"
#include "bench/engine/parallel.hpp"
#include "bench/report/gnuplot.hpp"
#include "bench/report/html_report.hpp"
#include "bench/report/report_parts.hpp"
#include "bench/report/svg.hpp"
#include "bench/report/tables.hpp"
#include "bench/report/text_table.hpp"
#include "controllers/registry.hpp"
#include "io/format.hpp"

namespace seatbench::bench {

using controllers::ActuationLayer;
using report_parts::At;
using report_parts::Escape;
using report_parts::Group;
using report_parts::GroupsOf;
using report_parts::Num9;

std::string PlaceOf(const std::string& scenario, ActuationLayer layer) { return scenario + "/" + LayerName(layer); }
std::string FrontierPlace(const Frontier& f) { return "frontier:" + PlaceOf(f.scenario, f.layer); }

namespace {


// at most this many lines in one plot: passive and four laws (and a reference curve)
constexpr std::size_t kLawsPerPlot = 4;

// the laws of a figure in plots of at most kLawsPerPlot: the paper's laws first (in its
// order), then the others in their order
// the registry law a label is drawn as: "<law>@tuned" as its law (a figure shows one of the two)
std::string DrawnLaw(const std::string& label) {
  return label.ends_with(kTunedSuffix) ? label.substr(0, label.size() - kTunedSuffix.size()) : label;
}

std::vector<std::vector<std::string>> LineSets(const std::vector<std::string>& laws) {
  std::vector<std::string> paper, others;
  for (std::string_view c : controllers::PaperControllers()) {
    if (c == "passive") continue;
    for (const std::string& label : laws) {
      if (DrawnLaw(label) == c) paper.push_back(label);
    }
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
  const std::string reference = std::string("lc rgb '") + kFigureReference + "'";
  if (controller == "passive") return dashed ? reference + " dt 1 lw 1.6" : reference;
  std::vector<std::string_view> order;
  for (std::string_view c : controllers::PaperControllers()) {
    if (c != "passive") order.push_back(c);
  }
  for (const controllers::ControllerEntry& e : controllers::Registry()) {
    if (e.name != "passive" && std::find(order.begin(), order.end(), e.name) == order.end()) order.push_back(e.name);
  }
  const auto it = std::find(order.begin(), order.end(), DrawnLaw(controller));
  if (it == order.end()) return dashed ? "lc rgb '#aaaaaa' dt 3 lw 1.3" : "lc rgb '#aaaaaa'";
  const auto index = static_cast<std::size_t>(it - order.begin());
  const std::string colour = "lc rgb '" + std::string(kFigurePalette[index % std::size(kFigurePalette)]) + "'";
  return dashed ? colour + " dt " + std::to_string(1 + (index / std::size(kFigurePalette)) % 4) + " lw 1.3" : colour;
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
  job.script << "reset\n" << FigureStart(FigureFormat::kSvg, file, width, height)
             << "set key outside below horizontal maxrows 2 samplen 2.5\n";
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
    out << (i ? ", " : "") << GnuplotQuote(runs.at(lines[i])) << " using 1:" << col << " with " << with << " "
        << LineStyle(lines[i]) << " title " << GnuplotQuote(lines[i]);
  }
  if (ref_col > 0 && !lines.empty()) {
    out << ", " << GnuplotQuote(runs.at(lines.front())) << " using 1:" << ref_col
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
    // a law with a tuned twin is drawn once, tuned, as in the headline
    for (const std::string& twin : UntunedTwins(laws)) std::erase(laws, twin);
    const auto sets = LineSets(laws);
    const std::size_t panels = std::max<std::size_t>(1, sets.size());

    // Fig. 14: the PSD, log-log, a plot per line set, 4–12 Hz shaded
    if (!psd_runs.empty()) {
      const std::string file = stem + "_psd.svg";
      BeginFigure(job, file, 1100, 400);
      job.script << "set multiplot layout 1," << panels << " title " << GnuplotQuote("Seat acceleration PSD — " + where)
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
               << GnuplotQuote("Seat motion against the reference model — " + where) << "\nset xlabel 'time (s)'\n"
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
      job.script << "set multiplot layout 3,1 title " << GnuplotQuote("Tracking errors — " + where) << "\n"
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
      job.script << "set title " << GnuplotQuote("backstepping_smc force — " + where)
                 << "\nset xlabel 'time (s)'\nset ylabel 'force (N)'\n"
                 << "plot " << GnuplotQuote(data) << " using 1:11 with lines lw 1.3 lc rgb '#1f77b4' title 'demanded', "
                 << GnuplotQuote(data) << " using 1:12 with lines lw 1.3 lc rgb '#d62728' dt 2 title 'produced'\n";
      job.placed[place].push_back({"fig18-" + id_stem,
                                   "Force demanded by backstepping_smc (after the semi-active gate) against the force "
                                   "the damper produced (cf. the paper's Fig. 18).",
                                   f18, {}});
    }
  }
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
              << DataLabel(TableNumber(p.voltage_v, 2) + " V") << '\n';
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
    job.script << "set title " << GnuplotQuote("Comfort against working space — " + where) << "\n"
               << "set xlabel 'stroke RMS (mm)'\nset ylabel 'seat a_w (m/s²)'\n"
               << "set offsets graph 0.05, graph 0.15, graph 0.05, graph 0.05\n"
               << "plot " << GnuplotQuote(stem + "_curve.dat") << " using 1:2 with lines lw 2 lc rgb 'black' title 'passive frontier', "
               << GnuplotQuote(stem + "_passive.dat") << " using 1:2 with points pt 6 ps 1.2 lc rgb 'black' title 'passive 0…φ_max', "
               << GnuplotQuote(stem + "_passive.dat") << " using 1:2:4 with labels offset 0,-1 font 'sans,7' tc rgb '#555555' notitle, "
               << GnuplotQuote(stem + "_laws.dat") << " using 1:2 with points pt 7 ps 1.2 lc rgb '#1f77b4' title 'controllers', "
               << GnuplotQuote(stem + "_laws.dat") << " using 1:2:4 with labels left offset 0.8,0.4 font 'sans,7' notitle, "
               << GnuplotQuote(stem + "_passive.dat") << " using 1:($3>0?$2:1/0) with points pt 6 ps 2.4 lc rgb '#d62728' "
               << "title 'end-stop impacts', " << GnuplotQuote(stem + "_laws.dat")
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
    job.script << "set title " << GnuplotQuote(g.title) << " font 'sans,9'\nset xrange [-0.5:" << static_cast<double>(g.columns.size()) - 0.5
               << "]\nset xtics (";
    for (std::size_t ci = 0; ci < g.columns.size(); ++ci) {
      job.script << (ci ? ", " : "") << GnuplotQuote(g.columns[ci].label) << " " << ci;
    }
    job.script << ")\n";
    for (std::size_t k = 0; k < columns; ++k) {
      const std::vector<std::string> none;
      const std::vector<std::string>& set = k < sets[gi].size() ? sets[gi][k] : none;
      std::ostringstream plot;
      plot << "plot 0 with lines lc rgb '#000000' lw 1.6 title 'reference'";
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
        plot << ", " << GnuplotQuote(name) << " using 1:2:3 with yerrorbars pt 7 ps 0.8 " << LineStyle(set[li], false) << " title "
             << GnuplotQuote(set[li]);
      }
      job.script << plot.str() << "\n";
    }
  }
  job.script << "unset multiplot\n";
  job.placed[kPlaceHeadline].push_back(
      {"overview",
       "The headline as a figure: each law's a_w reduction, %, against the group's reference (the block's passive "
       "seat where it has a passive frontier, else 0 V passive), the mean over roads with its 95 % interval (bars); "
       "above zero is better than the reference. A row per scenario group, the paper's laws first, then the others.",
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
             << GnuplotQuote("Seat a_w on ISO 8608 roads by class and speed — layer " + LayerName(layer)) << "\n"
             << "set ylabel 'a_w (m/s²)'\nset xrange [-0.3:" << static_cast<double>(points.size()) - 0.7 << "]\nset xtics (";
  for (std::size_t i = 0; i < points.size(); ++i) {
    job.script << (i ? ", " : "") << GnuplotQuote(points[i].iso_class + " " + TableNumber(points[i].speed, 0) + " m/s") << " " << i;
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
  for (std::size_t i = 0; i < rows.size(); ++i) job.script << (i ? ", " : "") << GnuplotQuote(rows[i].controller) << " " << i;
  job.script << ")\nplot 'latency.dat' using 1:2 with points pt 7 ps 1 lc rgb '#1f77b4' title 'p50 (median run)', "
             << "'latency.dat' using 1:3 with points pt 5 ps 1 lc rgb '#ff7f0e' title 'p99 (worst run)', "
             << "'latency.dat' using 1:4 with points pt 9 ps 1.2 lc rgb '#d62728' title 'max (worst run)', "
             << Num9(1e6 * period_s) << " with lines dt 2 lw 1.6 lc rgb '#000000' title "
             << GnuplotQuote("control period " + TableNumber(1e6 * period_s, 0) + " µs") << "\n";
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
    const std::string quoted = GnuplotQuote(name);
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

}  // namespace

std::string FigureHtml(const Figure& f) {
  return "<figure id=\"" + Escape(f.id) + "\"><img alt=\"" + Escape(f.id) + "\" src=\"" + f.data_uri +
         "\"><figcaption>" + Escape(f.caption) + "</figcaption></figure>\n";
}

ReportFigures DrawReportFigures(const Config& config, const std::vector<RunRecord>& records,
                                const std::vector<RunPlot>& plots, const std::vector<Frontier>& frontiers,
                                const std::vector<HeadlineGroup>& headline, const std::vector<LatencyRow>& latency,
                                const std::string& gnuplot, int jobs) {
  ReportFigures out;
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
    out.note = "No figures: the job kept no time series to plot.";
  } else {
    const GnuplotResult drawn = Draw(GnuplotCommand(gnuplot), job, jobs);
    if (drawn.ok) {
      out.drawn = true;
      for (auto& [place, figures] : job.placed) {
        for (Figure& f : figures) f.data_uri = SvgDataUri(MinifySvg(drawn.outputs.at(f.file)));
      }
    } else if (!drawn.found) {
      out.note = "The figures are left out: gnuplot was not found (" + drawn.message +
                    "). Install it (Debian: apt-get install gnuplot-nox; ./dev.sh does this) or point " +
                    kGnuplotEnv + " at the binary, and run the job again.";
    } else {
      out.note = "The figures are left out: gnuplot failed (" + drawn.message + ").";
    }
  }
  out.placed = std::move(job.placed);
  return out;
}

}  // namespace seatbench::bench
