#pragma once
// report.html of a `run` or `reproduce` job: one self-contained page. First the headline
// (headline.hpp) and its overview figure; then, folded (<details>), the frontier per
// scenario, per scenario and layer the comfort tables (ISO 2631-1 a_w, VDV, MTVV, SEAT, the
// 4–12 Hz and configured bands, working space, road holding and actuation) with its
// figures, a_w against ISO 8608 class and speed, the control-cycle latency, Tables 3–5 and
// the paper comparison, the job's facts and definitions. Figures are drawn by gnuplot as
// SVG, minified and embedded as data URIs, passive and at most four laws per plot, one
// colour and dash per law in every figure:
//   Fig. 14     seat-acceleration PSD (log-log, 4–12 Hz shaded), a plot per set of laws
//   Fig. 11–13  seat acceleration, velocity and displacement against the reference model
//   Fig. 10     tracking errors e1, e2, e3
//   Fig. 18     demanded against produced force of backstepping_smc
// (Figs. 10–13 and 18 on scenarios without a passive frontier). Figures use the first
// repetition of each (scenario, layer), collected while the job runs (CollectRunPlots).
// Without gnuplot the page is written all the same, with a note saying how to install it.
#include <iosfwd>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "analysis/welch_psd.hpp"
#include "bench/engine/config.hpp"
#include "bench/engine/run_record.hpp"
#include "bench/report/headline.hpp"
#include "bench/report/run_plot.hpp"

namespace seatbench::bench {

// Markdown, per (scenario, layer): ISO 2631-1 comfort (a_w, VDV, MTVV, the
// additional-methods ratios, crest factor, SEAT, 4–12 Hz band RMS, reductions, comfort
// class), band RMS in every configured band with the reduction vs passive, and working
// space, road holding and actuation. Means over repetitions. Only the group of `scenario`
// and `layer` when a scenario is given.
std::string ComfortTables(const std::vector<RunRecord>& records, const AnalysisParams& analysis,
                          const std::string& scenario = "",
                          std::optional<controllers::ActuationLayer> layer = std::nullopt);

// the subset of Markdown that PaperTables, ReproduceTables and ComfortTables write
// (## and ### headings, | tables |, - bullets, paragraphs) as HTML; headings move down
// `heading_shift` levels
std::string MarkdownToHtml(const std::string& markdown, int heading_shift = 1);

// a section of Markdown text, e.g. Tables 3–5 or the paper comparison
struct ReportSection {
  std::string id;  // HTML id of the <section>
  std::string title;
  std::string markdown;
  bool open = false;  // unfolded (a section is a <details> fold)
};

struct ReportOptions {
  std::string title = "seatbench run";
  std::string gnuplot;  // binary; empty: GnuplotCommand() ($SEATBENCH_GNUPLOT, else gnuplot)
  std::vector<ReportSection> sections;  // after the figures
  std::ostream* warnings = nullptr;     // gets one line when the figures are left out
  int jobs = 1;                         // gnuplot processes at once (the same images for any number)
  std::vector<HeadlineBlock> blocks;    // the matrix blocks, for the headline (ComputeHeadline)
};

struct HtmlReport {
  std::string html;
  bool has_figures = false;
  std::string note;  // why the figures are missing (empty when they are there)
};

// the page from the records' metrics and the plot data (drawn in record order)
HtmlReport RenderHtmlReport(const Config& config, const std::vector<RunRecord>& records,
                            const std::vector<RunPlot>& plots, const ReportOptions& options);

// the headline tables as HTML (the best cell bold, a ≈ cell grey, the notes below each)
std::string HeadlineHtml(const std::vector<HeadlineGroup>& groups);

// a self-contained page in the report's style around `body` (HTML)
std::string HtmlPage(const std::string& title, const std::string& body);

// `text` with &, <, > and " as HTML entities
std::string HtmlEscape(std::string_view text);

// the page of a `run` or `reproduce` job: RenderHtmlReport with the default options and
// `jobs` gnuplot processes, the note (if any) on stderr
std::string JobHtmlReport(const Config& config, const std::vector<RunRecord>& records,
                          const std::vector<RunPlot>& plots, const std::string& title,
                          std::vector<ReportSection> sections, int jobs = 1,
                          std::vector<HeadlineBlock> blocks = {});

// what a matrix job (`run`, and `merge` of its shards) prints and writes besides the run
// files: the headline (stdout and first in tables.md and report.html), then in tables.md the
// frontier tables, the matrix summary, Tables 3-5, the HIL tables, failed runs, the comfort
// tables (the same for the same runs: no timing). `blocks` by block index (ComputeHeadline); a line per
// stage on `progress` when given; `part`, when the runs are a part of the job ("shard 0/2 (partial
// roads)"), is named in the headline's title and the page's.
struct MatrixReport {
  std::string text;                            // for stdout: the headline
  std::map<std::string, std::string> files;    // tables.md, report.html
};
MatrixReport MakeMatrixReport(const Config& config, const std::vector<RunRecord>& records,
                              const std::vector<RunPlot>& plots, const std::string& title, int jobs,
                              const std::vector<HeadlineBlock>& blocks = {}, std::ostream* progress = nullptr,
                              const std::string& part = {});

}  // namespace seatbench::bench
