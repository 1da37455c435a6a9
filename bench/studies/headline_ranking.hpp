#pragma once
// The headline of a matrix job, computed: per scenario group (a matrix block under one layer), one
// compact table that says which controller is best and whether any beats doing nothing.
// The report renders it (bench/report/headline.hpp): what the terminal prints after the
// progress lines, what tables.md and report.html open with.
//
// A group holds the blocks that run under the same parameters (the paper's blocks on the
// mr and the hil layers together). Rows are the controllers (the passive settings of a
// frontier excepted), ranked by the mean of their figures over the columns every law of the
// group ran on;
// columns are the (scenario, layer) pairs. A cell is
//   gain over the passive seat (%) on a scenario with a passive frontier: the a_w reduction
//                  against the block's one passive setting for every input (docs/model.md §12.6),
//                  with a block-mean column; the frontier (§12.4) and 0 V passive are the
//                  references beside it (tables.md has all three per law);
//   a_w reduction vs 0 V passive (%) on the others;
// each the mean over roads ± its 95 % half-width, paired by road (positive: better). The
// best mean of a column (of at least two laws) is in [brackets]; "≈" marks a cell whose interval includes zero:
// indistinguishable from passive. Each group's notes say why for the ≈ cells, from the
// runs' own metrics:
//   locked   0 V passive's damper force RMS below half the 0 V yield force f_y(0) of the
//            block's model damper (the force exceeds f_y(0) only at rare peaks: the damper
//            stays in its pre-yield branch): no voltage makes it softer than 0 V passive,
//            so no law can do better than passive (noted on every such column);
//   idle     the law's mean command is below 2.5 % of φ_max (it acts as 0 V passive);
//   spread   otherwise: the difference is within the spread over the roads.
// A scenario run once (a deterministic input) has no interval, and no ≈.
#include <string>
#include <vector>

#include "bench/engine/config.hpp"
#include "bench/engine/run_record.hpp"
#include "bench/studies/frontier.hpp"
#include "bench/studies/passive_seat.hpp"

namespace seatbench::bench {

// what the headline knows of a matrix block beyond its runs
struct HeadlineBlock {
  std::string name;               // "paper", "seat"; empty: "block <index>"
  std::string detail;             // e.g. "preset seat"; may be empty
  double yield_force_0v_n = 0.0;  // f_y(0) of the block's model damper
  std::string parameters;         // blocks with equal text share a group (JSON of preset and parameters)
};

struct HeadlineCell {
  bool present = false;
  PairedFigure figure;         // % (positive: better)
  double a_w_m_per_s2 = 0.0;   // mean over roads
  double stroke_rms_m = 0.0;   // mean over roads
  bool best = false;           // the best mean of its column (when it has two laws or more)
  bool indistinguishable = false;
};

struct HeadlineColumn {
  std::string label;  // the scenario, "/layer" added where the group has more than one layer
  std::string scenario;
  controllers::ActuationLayer layer = controllers::ActuationLayer::kMr;
  int roads = 0;
  bool frontier = false;
  double passive_a_w_m_per_s2 = 0.0;  // 0 V passive, mean over roads
  std::string best_passive;           // frontier columns: the best passive setting
  double best_passive_a_w_m_per_s2 = 0.0;
  std::string locked;  // "stroke RMS …, damper force RMS …" of a locked damper, empty when it moves
  std::string impacts;  // why the best passive setting is not 0 V passive when that has less a_w
  // frontier columns: the block's passive seat (passive_seat.hpp), its a_w on this input
  std::string seat;
  double seat_a_w_m_per_s2 = 0.0;
  // the block mean over a seat's inputs (its cells: each law's block-mean gain over the seat);
  // not part of a row's score
  bool block_mean = false;
};

struct HeadlineRow {
  std::string controller;
  std::vector<HeadlineCell> cells;  // one per column
  double score = 0.0;               // the mean of the cells' means over the columns every row has
};

struct HeadlineGroup {
  std::vector<int> blocks;
  std::vector<std::string> block_names;  // one per block ("block <index>" where it has none)
  std::string title;  // "seat (preset seat) — layer mr"
  std::vector<HeadlineColumn> columns;
  std::vector<HeadlineRow> rows;    // ranked, best first
  std::vector<std::string> notes;   // the causes of the ≈ cells, one line each
};

// per group of blocks in record order; `blocks` by block index (missing entries: no name,
// the yield force of `config`'s model damper, one group)
std::vector<HeadlineGroup> ComputeHeadline(const std::vector<RunRecord>& records, const Config& config,
                                           const std::vector<HeadlineBlock>& blocks);

// the references of every group, as the headline's reference rows give them: {"title", "blocks"
// (names), "columns": per (scenario, layer) its roads, 0 V passive's a_w and, on a frontier, the
// passive seat (setting, voltage, a_w) and the per-input best passive setting (the frontier's
// best, its a_w)}, each a_w the mean over roads
Json HeadlineReferencesJson(const std::vector<HeadlineGroup>& groups);

// the control-cycle latency per controller over every run: the median of the runs' p50,
// the largest p99 and the largest maximum, in µs, against the 1 ms control period
struct LatencyRow {
  std::string controller;
  double p50_us = 0.0;
  double p99_us = 0.0;
  double max_us = 0.0;
  int runs = 0;
  int stalled_runs = 0;  // runs with a cycle longer than the period: the host stalled them
};
// per law, over its runs that completed; `period_s`: the control period the stalls are counted against
std::vector<LatencyRow> ControlCycleLatency(const std::vector<RunRecord>& records, double period_s);

}  // namespace seatbench::bench
