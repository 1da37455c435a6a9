// report.html: its sections, the note when gnuplot is missing or fails, and — only
// where gnuplot is installed — the embedded figures and their determinism.
#include "bench/report/html_report.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/wait.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>

#include "bench/report/gnuplot.hpp"
#include "bench/report/tables.hpp"
#include "bench/studies/matrix.hpp"
#include "tests/bench/cli_runner.hpp"
#include "tests/sanitizer.hpp"

using namespace seatbench::bench;
using Catch::Matchers::Contains;
using Catch::Matchers::WithinAbs;

namespace {

constexpr const char* kMissingGnuplot = "/nonexistent/seatbench-test/gnuplot";

Config ShortConfig() {
  Config c;
  c.spec.sim.duration_s = 4.0;
  return c;
}

// passive and backstepping_smc on paper_road (2 seeds) and hil_sine, layer mr
struct SmallJob {
  Config config = ShortConfig();
  std::vector<RunPlot> plots;
  std::vector<RunRecord> records;
  SmallJob() {
    MatrixSpec m = DefaultMatrix();
    m.controllers = {"passive", "backstepping_smc"};
    m.scenarios = {"paper_road", "hil_sine"};
    m.repetitions = 2;
    records = RunMatrix(config, m, CollectRunPlots(config, plots));
  }
};

const SmallJob& Job() {
  static const SmallJob job;
  return job;
}

HtmlReport Render(const std::string& gnuplot, std::ostream* warnings = nullptr,
                  const std::vector<RunPlot>& plots = Job().plots, int jobs = 1) {
  ReportOptions o;
  o.title = "test report";
  o.gnuplot = gnuplot;
  o.jobs = jobs;
  o.sections = {{"tables", "Tables 3-5", PaperTables(Job().records)}};
  o.warnings = warnings;
  return RenderHtmlReport(Job().config, Job().records, plots, o);
}

bool GnuplotInstalled() { return RunGnuplot(GnuplotCommand(), "", {}, {}).ok; }

// sets an environment variable for the scope, then restores it
class ScopedEnv {
 public:
  ScopedEnv(const char* name, const char* value) : name_(name) {
    if (const char* old = std::getenv(name)) old_ = old;
    ::setenv(name, value, 1);
  }
  ~ScopedEnv() {
    if (old_) {
      ::setenv(name_, old_->c_str(), 1);
    } else {
      ::unsetenv(name_);
    }
  }
  ScopedEnv(const ScopedEnv&) = delete;
  ScopedEnv& operator=(const ScopedEnv&) = delete;

 private:
  const char* name_;
  std::optional<std::string> old_;
};

std::string ReadText(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream out;
  out << in.rdbuf();
  return out.str();
}

}  // namespace

TEST_CASE("plot data is collected for the first repetition only, without keeping series", "[report]") {
  const SmallJob& job = Job();
  REQUIRE(job.records.size() == 6);
  for (const RunRecord& r : job.records) CHECK(r.series.size() == 0);
  REQUIRE(job.plots.size() == 4);
  for (const RunPlot& p : job.plots) {
    INFO(p.scenario << " " << p.controller);
    CHECK(p.time_s.size() == 3000);  // 3 s after the 1 s settle, at 1 kHz
    CHECK_THAT(p.time_s.front(), WithinAbs(1.0, 1e-9));
    CHECK(p.seat_accel_psd.segment_length == 3000);
    CHECK(p.seat_vel_m_per_s.size() == p.time_s.size());
    CHECK(p.produced_force_n.size() == p.time_s.size());
  }
}

TEST_CASE("without gnuplot the report has every section and a note", "[report]") {
  std::ostringstream warnings;
  const HtmlReport r = Render(kMissingGnuplot, &warnings);
  CHECK_FALSE(r.has_figures);
  CHECK_THAT(r.note, Contains("gnuplot-nox") && Contains(kMissingGnuplot));
  CHECK_THAT(warnings.str(), Contains("report.html") && Contains("gnuplot-nox"));
  for (const char* id : {"headline", "summary", "comfort", "figures", "latency", "tables", "definitions", "figures-note"}) {
    INFO(id);
    CHECK_THAT(r.html, Contains(std::string("id=\"") + id + "\""));
  }
  CHECK_THAT(r.html, Contains("<!DOCTYPE html>") && Contains("</html>"));
  CHECK_THAT(r.html, Contains("<th>a_w (m/s^2)</th>") && Contains("<th>SEAT (%)</th>") &&
                         Contains("<td>backstepping_smc</td>") && Contains("Table 4"));
  CHECK_THAT(r.html, !Contains("<img"));
}

TEST_CASE("a text reaches a gnuplot script as one string literal, whatever it holds", "[report][gnuplot]") {
  CHECK(GnuplotQuote("em1, layer mr") == "'em1, layer mr'");
  CHECK(GnuplotQuote("it's") == "'it''s'");
  // a line break would end the command and start another (system(...)): a blank instead
  CHECK(GnuplotQuote("a\nsystem('touch x')\r\tb") == "'a system(''touch x'')  b'");
  CHECK(GnuplotQuote(std::string("nul\0x", 5)) == "'nul x'");
}

TEST_CASE("the gnuplot binary can be named by SEATBENCH_GNUPLOT", "[report]") {
  const ScopedEnv env(kGnuplotEnv, kMissingGnuplot);
  CHECK(GnuplotCommand() == kMissingGnuplot);
  CHECK(GnuplotCommand("/usr/local/bin/gnuplot") == "/usr/local/bin/gnuplot");
  const HtmlReport r = Render("");
  CHECK_FALSE(r.has_figures);
  CHECK_THAT(r.note, Contains(kMissingGnuplot));
}

TEST_CASE("drawing removes the scratch folders of seatbench processes that were killed, and nothing else",
          "[report][gnuplot]") {
  namespace fs = std::filesystem;
  const fs::path tmp = fs::temp_directory_path();
  // the pid of a process that has ended
  const pid_t gone = ::fork();
  if (gone == 0) ::_exit(0);
  int status = 0;
  ::waitpid(gone, &status, 0);
  const std::string dead = "seatbench-gnuplot-" + std::to_string(gone) + "-";
  const auto make = [&](const std::string& name, bool with_subfolder) {
    fs::create_directories(tmp / name);
    std::ofstream(tmp / name / "script.gp") << "plot x\n";
    if (with_subfolder) fs::create_directories(tmp / name / "kept");
    return tmp / name;
  };
  const fs::path stale = make(dead + "aB3xYz", false);
  const fs::path deeper = make(dead + "q1w2e3", true);           // holds a folder: not seatbench's
  const fs::path live = make("seatbench-gnuplot-1-r4t5y6", false);  // pid 1 runs
  const fs::path other = make(dead + "toolong1", false);         // not the pattern seatbench makes
  // its owner holds the lock (a live process of another pid namespace or host)
  const fs::path locked = make(dead + "L0cked", false);
  const int lock = ::open(locked.c_str(), O_RDONLY | O_DIRECTORY);
  REQUIRE(lock >= 0);
  REQUIRE(::flock(lock, LOCK_EX) == 0);
  // a link named like a dead folder, to a folder of the user's: neither is touched
  const fs::path users = make("users-folder-" + std::to_string(gone), false);
  const fs::path link = tmp / (dead + "l1nk00");
  fs::create_directory_symlink(users, link);
  // a dead folder holding a link to a file outside: kept, and so is the file
  const fs::path outside = tmp / ("users-file-" + std::to_string(gone));
  std::ofstream(outside) << "mine\n";
  const fs::path with_link = make(dead + "w1thLk", false);
  fs::create_symlink(outside, with_link / "data.dat");
  RunGnuplot(GnuplotCommand(), "", {}, {});
  CHECK_FALSE(fs::exists(stale));
  CHECK(fs::exists(deeper / "kept"));
  CHECK(fs::exists(live / "script.gp"));
  CHECK(fs::exists(other / "script.gp"));
  CHECK(fs::exists(locked / "script.gp"));
  CHECK(fs::is_symlink(link));
  CHECK(fs::exists(users / "script.gp"));
  CHECK(fs::is_symlink(with_link / "data.dat"));
  CHECK(fs::exists(outside));
  ::close(lock);
  for (const fs::path& p : {deeper, live, other, locked, link, users, with_link, outside}) fs::remove_all(p);
}

TEST_CASE("a failing gnuplot gives a note, not an error", "[report]") {
  const HtmlReport r = Render("false");  // exits 1 without writing anything
  CHECK_FALSE(r.has_figures);
  CHECK_THAT(r.note, Contains("gnuplot failed"));
  CHECK_THAT(r.html, Contains("id=\"comfort\""));
}

TEST_CASE("with gnuplot the figures are embedded and deterministic", "[report][gnuplot]") {
  if (!GnuplotInstalled()) {
    WARN("gnuplot is not installed: figure checks skipped");
    return;
  }
  const HtmlReport r = Render("");
  REQUIRE(r.has_figures);
  CHECK(r.note.empty());
  for (const char* id : {"fig14-paper_road-mr", "fig11-paper_road-mr", "fig11-hil_sine-mr", "fig10-paper_road-mr",
                         "fig18-paper_road-mr", "fig18-hil_sine-mr", "overview", "latency"}) {
    INFO(id);
    CHECK_THAT(r.html, Contains(std::string("<figure id=\"") + id + "\"><img"));
  }
  // SVG data URIs, minified: the style groups are classes
  CHECK_THAT(r.html, Contains("src=\"data:image/svg+xml;charset=utf-8,%3C?xml"));
  CHECK_THAT(r.html, Contains("%3Cstyle%3E.c") && !Contains("stroke-linecap=%22butt%22"));
  // the overview figure is in the headline section, before any fold
  const auto headline = r.html.find("<section id=\"headline\">");
  const auto overview = r.html.find("<figure id=\"overview\">");
  CHECK(headline < overview);
  CHECK(overview < r.html.find("<details"));
  CHECK_THAT(r.html, !Contains("id=\"figures-note\""));
  CHECK(Render("").html == r.html);
  // parallel runs finish in any order: the page does not depend on it
  const std::vector<RunPlot> reversed(Job().plots.rbegin(), Job().plots.rend());
  CHECK(Render("", nullptr, reversed).html == r.html);
  // drawn by 2 or 3 gnuplot processes (parts of the script): the same page
  CHECK(Render("", nullptr, Job().plots, 2).html == r.html);
  CHECK(Render("", nullptr, Job().plots, 3).html == r.html);
}

TEST_CASE("comfort tables name every controller with its class", "[report]") {
  const std::string md = ComfortTables(Job().records, Job().config.analysis);
  CHECK_THAT(md, Contains("## Comfort: paper_road — layer mr (mean of 2 seeds)") &&
                     Contains("## Comfort: hil_sine — layer mr"));
  CHECK_THAT(md, Contains("| passive |") && Contains("| backstepping_smc |") && Contains("uncomfortable"));
  CHECK_THAT(md, Contains("4-12 Hz RMS (m/s^2)") && Contains("0.5-80 Hz RMS") && Contains("stroke RMS (mm)"));
}

TEST_CASE("Markdown subset to HTML", "[report]") {
  const std::string html = MarkdownToHtml("## A & B\n\n| x | y |\n|---|---|\n| 1 | <2> |\n\n- one\n- two\ntext\n", 1);
  CHECK(html ==
        "<h3>A &amp; B</h3>\n"
        "<table>\n<thead><tr><th>x</th><th>y</th></tr></thead>\n<tbody>\n<tr><td>1</td><td>&lt;2&gt;</td></tr>\n"
        "</tbody></table>\n"
        "<ul>\n<li>one</li>\n<li>two</li>\n</ul>\n"
        "<p>text</p>\n");
  // **strong** spans in text, items and cells; an unpaired ** stays as written
  CHECK(MarkdownToHtml("a **b** c\n\n- **x** & y\n\n| **h** |\n|---|\n| 2 ** 3 |\n", 0) ==
        "<p>a <strong>b</strong> c</p>\n<ul>\n<li><strong>x</strong> &amp; y</li>\n</ul>\n"
        "<table>\n<thead><tr><th><strong>h</strong></th></tr></thead>\n<tbody>\n<tr><td>2 ** 3</td></tr>\n"
        "</tbody></table>\n");
}

TEST_CASE("base64 (RFC 4648 test vectors)", "[report]") {
  CHECK(Base64("").empty());
  CHECK(Base64("f") == "Zg==");
  CHECK(Base64("fo") == "Zm8=");
  CHECK(Base64("foo") == "Zm9v");
  CHECK(Base64("foobar") == "Zm9vYmFy");
  CHECK(Base64(std::string("\xff\x00\x10", 3)) == "/wAQ");
}

TEST_CASE("run and reproduce write report.html next to summary.json", "[report][cli]") {
  using seatbench::testing::RunCli;
  const auto dir = seatbench::testing::Scratch("report");
  {
    const ScopedEnv env(kGnuplotEnv, kMissingGnuplot);
    const auto r = RunCli("run --controllers passive,smc --scenarios hil_sine --duration 3 --out " +
                          (dir / "no_gnuplot").string());
    INFO(r.output);
    REQUIRE(r.exit_code == 0);
    CHECK_THAT(r.output, Contains("report.html: ") && Contains("gnuplot-nox"));
    const std::string html = ReadText(dir / "no_gnuplot" / "report.html");
    CHECK_THAT(html, Contains("id=\"figures-note\"") && Contains("gnuplot-nox") && Contains("<td>smc</td>"));
  }
  const auto r = RunCli("reproduce --duration 2 --out " + (dir / "reproduce").string());
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  CHECK(std::filesystem::exists(dir / "reproduce" / "summary.json"));
  // the verdict first (after the progress lines), 3 seeds by default, every preset tried
  const auto verdict = r.output.find("REPRODUCED (default parameters, 3 seeds × 2 s)");
  CHECK(verdict != std::string::npos);
  CHECK(verdict < r.output.find("## paper_road — layer ideal_active vs the paper"));
  CHECK_THAT(r.output, Contains("Closest preset: ") && Contains("| paper_calibrated |") && Contains("[45/45]"));
  const std::string html = ReadText(dir / "reproduce" / "report.html");
  CHECK_THAT(html, Contains("id=\"reproduce\"") && Contains("ideal_semiactive"));
  if (GnuplotInstalled()) CHECK_THAT(html, Contains("<figure id=\"fig14-paper_road-ideal_active\"><img"));
}

namespace {

// the number of pages of a PDF (its page objects)
int PdfPages(const std::string& pdf) {
  int pages = 0;
  for (std::size_t pos = pdf.find("/Type"); pos != std::string::npos; pos = pdf.find("/Type", pos + 5)) {
    std::size_t k = pos + 5;
    while (k < pdf.size() && (pdf[k] == ' ' || pdf[k] == '/')) ++k;
    if (pdf.compare(k, 4, "Page") == 0 && (k + 4 >= pdf.size() || pdf[k + 4] != 's')) ++pages;
  }
  return pages;
}

}  // namespace

// the sanitizer build (./dev.sh asan) runs the default matrix 10 times slower: it runs it for
// 1.5 s there (the same pages, figures and code; fewer PSD points), 5.2 s (one full PSD
// segment) in the Release suite
constexpr const char* kReportDuration = seatbench::testing::kSanitized ? "1.5" : "5.2";

TEST_CASE("the default matrix's report fits: headline first, at most 2 MB, at most 20 printed pages",
          "[report][cli][browser]") {
  using seatbench::testing::RunCli;
  const auto dir = seatbench::testing::Scratch("report_fits");
  const auto r = RunCli(std::string("run --duration ") + kReportDuration + " --jobs 2 --out " + (dir / "out").string());
  INFO(r.output.substr(r.output.size() > 4000 ? r.output.size() - 4000 : 0));
  REQUIRE(r.exit_code == 0);
  // the terminal: the headline after the progress, at most 45 lines, then the stages
  const auto first = r.output.find("Headline (");
  const auto last = r.output.find("Control cycle (", first);
  REQUIRE(first != std::string::npos);
  REQUIRE(last != std::string::npos);
  CHECK(std::count(r.output.begin() + static_cast<std::ptrdiff_t>(first),
                   r.output.begin() + static_cast<std::ptrdiff_t>(last), '\n') <= 45);
  CHECK_THAT(r.output, Contains("report.html: drawing the figures") && Contains("tables: headline"));

  const std::filesystem::path html = dir / "out" / "report.html";
  const std::string page = ReadText(html);
  CHECK(page.size() <= 2'000'000);
  // the first screen: the headline section, before any folded detail
  const auto headline = page.find("<section id=\"headline\">");
  REQUIRE(headline != std::string::npos);
  CHECK(headline < page.find("<section id=\"verdict\">"));
  CHECK(headline < page.find("<details"));
  // the terminal's table, reference rows included (the passive seat's voltage depends on the
  // duration), with the best cells marked
  CHECK_THAT(page, Contains("<h3>seat (preset seat) — layer mr: a_w reduction % vs the block") &&
                       Contains("<tr class=\"ref\"><td>passive seat a_w m/s² (one setting)</td>") &&
                       Contains("V for all</td>") && Contains("class=\"best\""));
  if (GnuplotInstalled()) CHECK(page.find("<figure id=\"overview\">") < page.find("<details"));

  // in a real browser, where one is installed
  if (std::system("command -v chromium >/dev/null 2>&1") != 0) {
    WARN("chromium is not installed: the printed-page and screenshot checks are skipped (./dev.sh report-check)");
    return;
  }
  const std::string flags = "chromium --headless --no-sandbox --disable-gpu --no-first-run --user-data-dir=" +
                            (dir / "profile").string() + " ";
  const std::filesystem::path pdf = dir / "report.pdf";
  const std::filesystem::path png = dir / "first_screen.png";
  CHECK(std::system((flags + "--print-to-pdf=" + pdf.string() + " file://" + html.string() + " >/dev/null 2>&1").c_str()) == 0);
  CHECK(std::system((flags + "--window-size=1280,1000 --screenshot=" + png.string() + " file://" + html.string() +
                     " >/dev/null 2>&1").c_str()) == 0);
  const int pages = PdfPages(ReadText(pdf));
  INFO("printed pages: " << pages);
  CHECK(pages >= 1);
  CHECK(pages <= 20);
  CHECK(std::filesystem::file_size(png) > 10'000);  // a drawn screen, not a blank one
}
