#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "bench/regression/compare.hpp"
#include "bench/report/headline.hpp"
#include "bench/report/html_report.hpp"
#include "bench/report/text_table.hpp"
#include "bench/jobs/shard.hpp"
#include "io/format.hpp"

namespace seatbench::bench {

namespace {

std::vector<HeadlineGroup> HeadlineOf(const ResultsDoc& doc) {
  const Config settings = ReportSettings(doc.parameters);
  const std::vector<RunRecord> records = ReportRecords(doc);
  return ComputeHeadline(records, settings, ReportBlocks(settings, doc, records));
}

const HeadlineCell* CellAt(const HeadlineGroup& g, const std::string& controller, const std::string& column) {
  for (std::size_t ci = 0; ci < g.columns.size(); ++ci) {
    if (g.columns[ci].label != column) continue;
    for (const HeadlineRow& r : g.rows) {
      if (r.controller == controller) return &r.cells[ci];
    }
  }
  return nullptr;
}

bool Shown(const HeadlineCell* c) { return c != nullptr && c->present && std::isfinite(c->figure.mean); }

// one group of both sides: controllers of either (current's order first), columns of either
std::string SideBySide(const HeadlineGroup* base, const HeadlineGroup* cur) {
  const HeadlineGroup& shape = cur != nullptr ? *cur : *base;
  std::vector<std::string> columns, laws;
  for (const HeadlineGroup* g : {cur, base}) {
    if (g == nullptr) continue;
    for (const HeadlineColumn& c : g->columns) {
      if (std::find(columns.begin(), columns.end(), c.label) == columns.end()) columns.push_back(c.label);
    }
    for (const HeadlineRow& r : g->rows) {
      if (std::find(laws.begin(), laws.end(), r.controller) == laws.end()) laws.push_back(r.controller);
    }
  }
  std::ostringstream h;
  h << "<h3>" << HtmlEscape(shape.title) << "</h3>\n<table>\n<thead><tr><th>controller</th>";
  for (const auto& c : columns) h << "<th>" << HtmlEscape(c) << "</th>";
  h << "</tr></thead>\n<tbody>\n";
  for (const auto& law : laws) {
    h << "<tr><td>" << HtmlEscape(law) << "</td>";
    for (const auto& column : columns) {
      const HeadlineCell* b = base != nullptr ? CellAt(*base, law, column) : nullptr;
      const HeadlineCell* c = cur != nullptr ? CellAt(*cur, law, column) : nullptr;
      if (!Shown(b) && !Shown(c)) {
        h << "<td>—</td>";
        continue;
      }
      if (!Shown(b) || !Shown(c)) {
        h << "<td>" << (Shown(b) ? HtmlEscape(HeadlineCellText(*b)) + " → removed" : "new: " + HtmlEscape(HeadlineCellText(*c)))
          << "</td>";
        continue;
      }
      const double delta = c->figure.mean - b->figure.mean;
      const auto hw = [](const HeadlineCell* x) { return std::isfinite(x->figure.half_width) ? x->figure.half_width : 0.0; };
      // beyond the intervals, and beyond the 0.1 the cells show (one run: no interval)
      const bool moved = std::abs(delta) > std::max(std::hypot(hw(b), hw(c)), 0.05);
      h << "<td" << (moved ? " class=\"moved\"" : "") << ">" << io::FormatWith("%+.1f", b->figure.mean) << " → "
        << io::FormatWith("%+.1f", c->figure.mean) << "<br><small>(" << io::FormatWith("%+.1f", delta) << ")</small></td>";
    }
    h << "</tr>\n";
  }
  h << "</tbody></table>\n";
  return h.str();
}

}  // namespace

std::string ComparisonHtml(const ResultSet& baseline, const ResultSet& current, const Comparison& c) {
  std::ostringstream body;
  body << "<p><b>" << HtmlEscape(c.Verdict()) << "</b></p>\n<p class=\"notes\">baseline: "
       << HtmlEscape(c.baseline_label) << "<br>current: " << HtmlEscape(c.current_label)
       << "<br>Each cell: the headline figure (frontier gain or a_w reduction vs 0 V passive, %, positive is "
          "better) of the baseline → the current results (the change); bold where the change exceeds both "
          "95 % intervals together (and the 0.1 shown). Groups are matched by their blocks' names (by index for "
          "results written before schema 1.5, which keep no names).</p>\n";
  for (const auto& [job, cur_doc] : current) {
    const auto base_doc = baseline.find(job);
    if (base_doc == baseline.end()) continue;
    const auto base = HeadlineOf(base_doc->second);
    const auto cur = HeadlineOf(cur_doc);
    body << "<section>\n<h2>" << HtmlEscape(job.empty() ? std::string("Headline") : "Job " + job) << "</h2>\n";
    for (const HeadlineGroup& g : cur) {
      const HeadlineGroup* match = nullptr;
      for (const HeadlineGroup& b : base) {
        if (b.title == g.title) match = &b;
      }
      body << SideBySide(match, &g);
      if (match == nullptr) body << "<p class=\"notes\">" << HtmlEscape(g.title) << ": only in the current results</p>\n";
    }
    for (const HeadlineGroup& b : base) {
      if (std::none_of(cur.begin(), cur.end(), [&](const HeadlineGroup& g) { return g.title == b.title; })) {
        body << SideBySide(&b, nullptr);
        body << "<p class=\"notes\">" << HtmlEscape(b.title) << ": only in the baseline</p>\n";
      }
    }
    body << "<details><summary>the baseline's headline</summary>\n" << HeadlineHtml(base) << "</details>\n"
         << "<details><summary>the current headline</summary>\n" << HeadlineHtml(cur) << "</details>\n</section>\n";
  }
  return HtmlPage("seatbench compare", body.str());
}

}  // namespace seatbench::bench
