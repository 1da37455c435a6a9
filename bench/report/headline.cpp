#include "bench/report/headline.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "bench/report/tables.hpp"
#include "bench/report/text_table.hpp"
#include "io/format.hpp"

namespace seatbench::bench {

std::string HeadlineCellText(const HeadlineCell& cell) {
  if (!cell.present || !std::isfinite(cell.figure.mean)) return "—";
  std::string text = io::FormatWith("%+.1f", cell.figure.mean);
  if (text == "-0.0") text = "+0.0";
  if (std::isfinite(cell.figure.half_width)) text += "±" + io::FormatWith("%.1f", cell.figure.half_width);
  if (cell.best) text = "[" + text + "]";
  if (cell.indistinguishable) text = "≈" + text;
  return text;
}

TextTable HeadlineTable(const HeadlineGroup& g) {
  TextTable t;
  bool any_frontier = false;
  t.header = {"controller"};
  for (const HeadlineColumn& c : g.columns) {
    t.header.push_back(c.label);
    any_frontier = any_frontier || c.frontier;
  }
  // a setting as its voltage: "0V", "1.2V"
  const auto volts = [](const std::string& label) {
    return label == "passive" ? std::string("0V") : label.substr(label.find('@') + 1);
  };
  std::vector<std::string> passive{"0 V passive a_w m/s²"};
  std::vector<std::string> seat{"passive seat a_w m/s² (one setting)"};
  std::vector<std::string> best{"per-input best passive a_w m/s²"};
  for (const HeadlineColumn& c : g.columns) {
    if (c.block_mean) {
      passive.emplace_back("");
      seat.push_back(volts(c.seat) + " for all");
      best.emplace_back("");
      continue;
    }
    passive.push_back(io::FormatWith("%.3f", c.passive_a_w_m_per_s2));
    if (!c.frontier) {
      seat.emplace_back("—");
      best.emplace_back("—");
      continue;
    }
    seat.push_back(c.seat.empty() ? "—" : io::FormatWith("%.3f", c.seat_a_w_m_per_s2) + " " + volts(c.seat));
    best.push_back(io::FormatWith("%.3f", c.best_passive_a_w_m_per_s2) + " " + volts(c.best_passive));
  }
  t.rows.push_back(passive);
  if (any_frontier) {
    t.rows.push_back(seat);
    t.rows.push_back(best);
  }
  for (const HeadlineRow& row : g.rows) {
    std::vector<std::string> cells{row.controller};
    for (const HeadlineCell& cell : row.cells) cells.push_back(HeadlineCellText(cell));
    t.rows.push_back(cells);
  }
  return t;
}

std::string HeadlineCaption(const HeadlineGroup& g) {
  bool frontier = false;
  bool plain = false;
  int roads = 0;
  for (const HeadlineColumn& c : g.columns) {
    (c.frontier ? frontier : plain) = true;
    roads = std::max(roads, c.roads);
  }
  std::string what =
      frontier && plain ? "a_w reduction vs the block's passive seat % where the scenario has a frontier, else vs 0 V passive %"
      : frontier        ? "a_w reduction % vs the block's passive seat (one setting for every input)"
                        : "a_w reduction vs 0 V passive %";
  return g.title + ": " + what + ", up to " + std::to_string(roads) + (roads == 1 ? " road" : " roads");
}

namespace {

// "Headline", or "Headline of shard 0/2 (partial roads)" when the runs are a part of the job
std::string HeadlineHeading(const std::string& part) { return part.empty() ? "Headline" : "Headline of " + part; }

}  // namespace

std::string HeadlineText(const std::vector<HeadlineGroup>& groups, const std::string& part) {
  std::ostringstream out;
  out << HeadlineHeading(part) << (part.empty() ? " (" : "; ")
      << "positive: better than passive; mean ± 95 % interval over roads; [best]; ≈ "
         "indistinguishable from passive" << (part.empty() ? "):\n" : ":\n");
  for (const HeadlineGroup& g : groups) {
    out << "\n" << HeadlineCaption(g) << "\n" << HeadlineTable(g).Plain(false);
    for (const std::string& n : g.notes) out << n << "\n";
  }
  return out.str();
}

std::string HeadlineMarkdown(const std::vector<HeadlineGroup>& groups, const std::string& part) {
  std::ostringstream out;
  out << "## " << HeadlineHeading(part) << "\n\nPer scenario group, each controller's a_w reduction against the block's passive seat "
         "(one constant voltage chosen once for every input of the block: the least block-mean a_w without end-stop "
         "impacts) where the scenario has a passive frontier, with the block mean; else its a_w reduction against "
         "0 V passive; % (positive: better), the mean over roads ± the 95 % interval, paired by road. The 0 V "
         "passive seat and the per-input best passive setting (the frontier's oracle) are the rows above; "
         "\"Against the three passive references\" below gives every law against each. [best] is the best of its "
         "column; ≈ marks an interval that includes zero (indistinguishable from the reference). Rows are ranked by "
         "their mean over the inputs.\n\n";
  for (const HeadlineGroup& g : groups) {
    out << "### " << HeadlineCaption(g) << "\n\n" << HeadlineTable(g).Markdown() << "\n";
    for (const std::string& n : g.notes) out << "- " << n << "\n";
    if (!g.notes.empty()) out << "\n";
  }
  return out.str();
}

std::string LatencyHeadline(const std::vector<LatencyRow>& rows, double budget_s) {
  if (rows.empty()) return "";
  const auto worst = [&](double LatencyRow::*field) {
    return *std::max_element(rows.begin(), rows.end(), [&](const LatencyRow& a, const LatencyRow& b) { return a.*field < b.*field; });
  };
  const LatencyRow& p50 = worst(&LatencyRow::p50_us);
  const LatencyRow& p99 = worst(&LatencyRow::p99_us);
  // a simulated run waits for no clock: its cycles' cost, with no verdict on deadlines (host
  // stalls are counted in the latency section)
  return "Control cycle (in-run, simulated time): p50 ≤ " + io::FormatWith("%.2f", p50.p50_us) + " µs (" + p50.controller +
         "), p99 ≤ " + io::FormatWith("%.2f", p99.p99_us) + " µs (" + p99.controller + ") against the " +
         io::FormatWith("%.0f", 1e6 * budget_s) + " µs control period.\n";
}

std::string LatencyMarkdown(const std::vector<LatencyRow>& rows, double budget_s) {
  if (rows.empty()) return "";
  TextTable t;
  t.header = {"controller", "runs", "p50 µs (median of runs)", "p99 µs (worst run)", "max µs (worst run)",
              "max / period", "runs with a host stall"};
  for (const LatencyRow& r : rows) {
    t.rows.push_back({r.controller, std::to_string(r.runs), io::FormatWith("%.3f", r.p50_us), io::FormatWith("%.3f", r.p99_us),
                      io::FormatWith("%.1f", r.max_us), io::FormatWith("%.4f", r.max_us / (1e6 * budget_s)),
                      std::to_string(r.stalled_runs)});
  }
  return "## Control-cycle latency\n\nObservation → controller → gate and inverse model → command, timed in every "
         "run with steady_clock (the cost of a cycle inside a simulation, not a paced real-time loop), against "
         "the control period dt_ctrl_s = " + io::FormatWith("%.0f", 1e6 * budget_s) + " µs. A simulated run waits "
         "for no clock, so it misses no deadline: a cycle longer than the period is a stall of the host (the "
         "process descheduled or paged), counted per run in the last column. `seatbench realtime` measures "
         "deadlines.\n\n" + t.Markdown() + "\n";
}

std::string JobHeadlineText(const std::vector<HeadlineGroup>& groups, const std::vector<RunRecord>& records,
                            double period_s, const std::string& part) {
  return HeadlineText(groups, part) + "\n" + LatencyHeadline(ControlCycleLatency(records, period_s), period_s);
}

}  // namespace seatbench::bench
