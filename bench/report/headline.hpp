#pragma once
// The headline of a matrix job as text: the groups ComputeHeadline ranks
// (bench/studies/headline_ranking.hpp) as aligned plain text for the terminal and as Markdown
// for tables.md and report.html, and the control-cycle latency line and table.
#include <string>
#include <vector>

#include "bench/report/text_table.hpp"
#include "bench/studies/headline_ranking.hpp"

namespace seatbench::bench {

// "+6.0±1.5", "≈-0.5±7.2", "[+6.0±1.5]", "+1.2" (one road), "—" (absent)
std::string HeadlineCellText(const HeadlineCell& cell);

// a group's caption: its title, what its cells are against, the most roads of a column
std::string HeadlineCaption(const HeadlineGroup& g);

// a group's table: the reference rows (0 V passive a_w; where a column has a frontier, the
// passive seat's and the per-input best passive a_w with their settings), then a row per law
// in the order of g.rows; every renderer of the headline draws this one
TextTable HeadlineTable(const HeadlineGroup& g);

// aligned plain text for the terminal: a legend line, then per group its caption, its table
// and the notes (one per cause, one per column whose 0 V passive hits the end stops, the
// passive seat, the sign changes between references); 41 lines for the default matrix. `part`
// names what part of the job the runs are in the title ("shard 0/2 (partial roads)": a shard's
// headline is not the job's); empty for the whole job
std::string HeadlineText(const std::vector<HeadlineGroup>& groups, const std::string& part = {});

// the same as Markdown (tables.md, report.html)
std::string HeadlineMarkdown(const std::vector<HeadlineGroup>& groups, const std::string& part = {});

// one line: the worst p99 and the worst maximum, with their controllers, against the period
std::string LatencyHeadline(const std::vector<LatencyRow>& rows, double budget_s);

// what a matrix job prints on stdout: HeadlineText (of a shard `part` when not empty), a blank
// line, and the control-cycle latency line of `records` against `period_s` (the Python module's
// Results.headline is the same text)
std::string JobHeadlineText(const std::vector<HeadlineGroup>& groups, const std::vector<RunRecord>& records,
                            double period_s, const std::string& part = {});

// "## Control-cycle latency" Markdown table
std::string LatencyMarkdown(const std::vector<LatencyRow>& rows, double budget_s);

}  // namespace seatbench::bench
