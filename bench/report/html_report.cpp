#include "bench/report/html_report.hpp"
#include "io/format.hpp"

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
#include "bench/studies/frontier.hpp"
#include "bench/report/figures.hpp"
#include "bench/report/gnuplot.hpp"
#include "bench/report/report_parts.hpp"
#include "bench/engine/parallel.hpp"
#include "bench/report/tables.hpp"
#include "bench/report/text_table.hpp"
#include "controllers/registry.hpp"

namespace seatbench::bench {

using controllers::ActuationLayer;
using report_parts::At;
using report_parts::BandLabel;
using report_parts::ControllersOf;
using report_parts::Escape;
using report_parts::Group;
using report_parts::GroupsOf;
using report_parts::Num9;
using report_parts::PassiveRuns;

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
      const auto flag = [](double ratio, double limit) { return TableNumber(ratio, 2) + (ratio > limit ? " *" : ""); };
      comfort.rows.push_back({c, TableNumber(a_w, 4), TableNumber(At(m, "seat_vdv_m_per_s1_75"), 4),
                              TableNumber(At(m, "seat_mtvv_m_per_s2"), 4), flag(mtvv_ratio, 1.5),
                              flag(vdv_ratio, 1.75), TableNumber(At(m, "seat_crest_factor_ratio"), 2),
                              TableNumber(At(m, "seat_seat_pct"), 1), TableNumber(At(m, organ), 4),
                              TableNumber(At(m, organ + "_reduction_pct"), 1),
                              TableNumber(At(m, "seat_a_w_m_per_s2_reduction_pct"), 1),
                              std::isfinite(a_w) ? std::string(analysis::ComfortClass(a_w)) : "n/a"});
      std::vector<std::string> band_row{c};
      for (const Band& b : bands) {
        const std::string key = BandRmsKey(b);
        band_row.push_back(TableNumber(At(m, key), 4) + " / " + TableNumber(At(m, key + "_reduction_pct"), 1));
      }
      band_table.rows.push_back(band_row);
      road.rows.push_back({c, TableNumber(1e3 * At(m, "stroke_rms_m"), 2), TableNumber(1e3 * At(m, "stroke_max_abs_m"), 2),
                           TableNumber(At(m, "tyre_load_rms_n"), 1), TableNumber(At(m, "body_a_w_m_per_s2"), 4),
                           TableNumber(At(m, "damper_force_rms_n"), 1), TableNumber(At(m, "damper_force_chattering_n"), 2),
                           TableNumber(At(m, "damper_power_mean_w"), 2), TableNumber(At(m, "voltage_mean_v"), 3),
                           TableNumber(100.0 * At(m, "voltage_saturation_ratio"), 1),
                           TableNumber(At(m, "s_sign_change_rate_hz"), 1), TableNumber(At(m, "force_error_rms_n"), 2)});
    }
    out << "### ISO 2631-1 comfort (seat, Wk weighting)\n\n" << comfort.Markdown() << "\n";
    out << "\\* MTVV/a_w > 1.5 or VDV/(a_w T^1/4) > 1.75: ISO 2631-1 asks for the additional methods.\n\n";
    out << "### Seat-acceleration band RMS and reduction vs passive\n\n" << band_table.Markdown() << "\n";
    out << "### Working space, road holding and actuation\n\n" << road.Markdown() << "\n";
  }
  return out.str();
}

namespace {

// escaped text with its **strong** spans (an unpaired ** stays as written)
std::string InlineHtml(std::string_view text) {
  const std::string escaped = Escape(text);
  std::string out;
  bool open = false;
  std::size_t from = 0;
  for (std::size_t at = escaped.find("**"); at != std::string::npos; at = escaped.find("**", from)) {
    out += escaped.substr(from, at - from);
    out += open ? "</strong>" : "<strong>";
    open = !open;
    from = at + 2;
  }
  return open ? escaped : out + escaped.substr(from);
}

}  // namespace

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
        for (const auto& c : cells) out << "<th>" << InlineHtml(c) << "</th>";
        out << "</tr></thead>\n";
        continue;
      }
      if (!in_body) {
        out << "<tbody>\n";
        in_body = true;
      }
      out << "<tr>";
      for (const auto& c : cells) out << "<td>" << InlineHtml(c) << "</td>";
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
      out << "<li>" << InlineHtml(line.substr(2)) << "</li>\n";
    } else if (line.empty()) {
      close();
    } else {
      close();
      out << "<p>" << InlineHtml(line.starts_with("\\") ? line.substr(1) : line) << "</p>\n";
    }
  }
  close();
  return out.str();
}

namespace {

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
          {"duration / settle", TableNumber(sim.duration_s, 1) + " s / " + TableNumber(sim.settle_s, 1) + " s"},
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
    const TextTable t = HeadlineTable(g);
    const std::size_t references = t.rows.size() - g.rows.size();
    h << "<h3>" << Escape(HeadlineCaption(g)) << "</h3>\n<table class=\"headline\">\n<thead><tr>";
    for (const std::string& c : t.header) h << "<th>" << Escape(c) << "</th>";
    h << "</tr></thead>\n<tbody>\n";
    for (std::size_t r = 0; r < t.rows.size(); ++r) {
      h << (r < references ? "<tr class=\"ref\">" : "<tr>");
      for (std::size_t c = 0; c < t.rows[r].size(); ++c) {
        const HeadlineCell* cell = r >= references && c > 0 ? &g.rows[r - references].cells[c - 1] : nullptr;
        const char* cls = cell == nullptr ? "" : cell->best ? " class=\"best\"" : cell->indistinguishable ? " class=\"same\"" : "";
        h << "<td" << cls << ">" << Escape(t.rows[r][c]) << "</td>";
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
  const std::vector<LatencyRow> latency = ControlCycleLatency(records, config.spec.sim.dt_ctrl_s);
  const double period = config.spec.sim.dt_ctrl_s;
  const ReportFigures drawn =
      DrawReportFigures(config, records, plots, frontiers, headline, latency, options.gnuplot, options.jobs);
  report.has_figures = drawn.drawn;
  report.note = drawn.note;
  if (!report.note.empty() && options.warnings != nullptr) *options.warnings << "report.html: " << report.note << "\n";
  const auto figures_at = [&](const std::string& place) {
    std::string out;
    const auto it = drawn.placed.find(place);
    if (!report.has_figures || it == drawn.placed.end()) return out;
    for (const Figure& f : it->second) out += FigureHtml(f);
    return out;
  };

  std::ostringstream h;
  h << "<nav><a href=\"#headline\">Headline</a>" << (frontiers.empty() ? "" : "<a href=\"#verdict\">Frontier</a>")
    << "<a href=\"#comfort\">Scenarios</a><a href=\"#figures\">Figures</a><a href=\"#latency\">Latency</a>";
  for (const ReportSection& s : options.sections) h << "<a href=\"#" << Escape(s.id) << "\">" << Escape(s.title) << "</a>";
  h << "<a href=\"#summary\">Job</a><a href=\"#definitions\">Definitions</a></nav>\n";

  // the first screen: the headline and its figure
  h << "<section id=\"headline\">\n<h2>Headline</h2>\n<p class=\"notes\">Per scenario group: each law's a_w "
       "reduction against the block's passive seat (one voltage for every input) where the scenario has a passive "
       "frontier, with its block mean, else against 0 V passive; %, positive is better, the mean over roads ± the "
       "95 % interval paired by road. Bold: the best of its column; grey ≈: indistinguishable from the reference. "
    << Escape(LatencyHeadline(latency, period)) << "</p>\n"
    << HeadlineHtml(headline) << figures_at(kPlaceHeadline) << "</section>\n";

  // the three passive references of every block with a frontier
  const std::string references = PassiveSeatTables(records, options.blocks);
  if (!references.empty()) h << "<section id=\"references\">\n" << MarkdownToHtml(references, 0) << "</section>\n";

  // the frontier: one fold per scenario
  if (!frontiers.empty()) {
    h << "<section id=\"verdict\">\n" << MarkdownToHtml(FrontierIntro(), 0);
    for (const Frontier& f : frontiers) {
      h << Details(FrontierHeading(f), MarkdownToHtml(FrontierSection(f, config), 1) + figures_at(FrontierPlace(f)));
    }
    h << "</section>\n";
  }

  // per scenario and layer: its comfort tables and figures, folded; a law with a tuned twin in
  // its block only tuned, as in the headline (tables.md has both)
  std::map<int, std::vector<std::string>> block_laws;
  for (const RunRecord& r : records) {
    auto& laws = block_laws[r.block];
    if (std::find(laws.begin(), laws.end(), r.controller) == laws.end()) laws.push_back(r.controller);
  }
  std::map<int, std::vector<std::string>> twins;
  for (const auto& [block, laws] : block_laws) twins[block] = UntunedTwins(laws);
  std::vector<RunRecord> shown;
  for (const RunRecord& r : records) {
    const auto& t = twins[r.block];
    if (std::find(t.begin(), t.end(), r.controller) == t.end()) shown.push_back(r);
  }
  const bool any_twin = shown.size() < records.size();
  h << "<section id=\"comfort\">\n<h2>Scenarios: comfort, road holding, actuation and figures</h2>\n";
  if (any_twin) {
    h << "<p class=\"notes\">A law run at its own and at tuned gains shows here as &lt;law&gt;@tuned only, as in "
         "the headline; tables.md has both.</p>\n";
  }
  for (const Group& g : GroupsOf(records)) {
    const int reps = PassiveRuns(records, g);
    h << Details(g.scenario + " — layer " + LayerName(g.layer) +
                     (reps > 1 ? " (mean of " + std::to_string(reps) + " seeds)" : ""),
                 MarkdownToHtml(ComfortTables(shown, config.analysis, g.scenario, g.layer), 0) +
                     figures_at(PlaceOf(g.scenario, g.layer)));
  }
  h << "</section>\n";

  h << "<section id=\"figures\">\n<h2>Figures across scenarios</h2>\n";
  if (!report.note.empty()) h << "<p class=\"note\" id=\"figures-note\">" << Escape(report.note) << "</p>\n";
  if (report.has_figures) {
    h << "<p class=\"notes\">Drawn by gnuplot; the scenario figures (in each scenario's fold) from the first "
         "repetition, time histories over " << TableNumber(kDrawWindow_s, 1) << " s from at most "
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
                              const std::vector<HeadlineBlock>& blocks, std::ostream* progress,
                              const std::string& part) {
  const auto stage = [&](const std::string& what) {
    if (progress != nullptr) *progress << what << std::endl;
  };
  stage("tables: headline, frontier, Tables 3-5, comfort");
  const std::vector<HeadlineGroup> headline = ComputeHeadline(records, config, blocks);
  const std::string tables = HeadlineMarkdown(headline, part) + PassiveSeatTables(records, blocks) +
                             FrontierTables(records, config) +
                             MatrixSummaryTable(records) + PaperTables(records) + HilTables(records) +
                             FailedRunsTable(records);
  // tables.md stays deterministic: no timing in it (the latency is in report.html)
  const std::string comfort = ComfortTables(records, config.analysis);
  MatrixReport out;
  out.text = JobHeadlineText(headline, records, config.spec.sim.dt_ctrl_s, part);
  const std::string page_title = part.empty() ? title : title + ", " + part;
  out.files["tables.md"] = "# " + page_title + "\n\n" + tables + comfort;
  stage("report.html: drawing the figures (gnuplot, " + std::to_string(std::max(jobs, 1)) + " at once)");
  // the page shows the headline and the frontier itself, and the comfort tables per scenario
  const std::string page_tables =
      MatrixSummaryTable(records) + PaperTables(records) + HilTables(records) + FailedRunsTable(records);
  out.files["report.html"] =
      JobHtmlReport(config, records, plots, page_title, {{"tables", "Tables 3-5 and the matrix summary", page_tables}}, jobs,
                    blocks);
  char size[32];
  std::snprintf(size, sizeof size, "%.1f", static_cast<double>(out.files["report.html"].size()) / (1024.0 * 1024.0));
  stage("report.html: " + std::string(size) + " MB");
  return out;
}

}  // namespace seatbench::bench
