#pragma once
// Regression comparison of two result sets (docs/model.md §11): runs are matched by (job,
// scenario, controller, layer, repetition, seed) and every metric is checked against a
// per-metric relative and absolute tolerance read from a tolerance file
// (results/tolerances.json, README "Regression tracking").
//
// A metric is within tolerance when |current − baseline| ≤ max(abs, rel·|baseline|);
// two NaNs are equal. A metric beyond tolerance, a diverged run, and a run or metric of
// the baseline missing from the current set are regressions; added runs and metrics are
// reported but are not.
#include <string>
#include <vector>

#include "bench/results/results_io.hpp"

namespace seatbench::bench {

// shell-style glob ("*_rms_*", "seat_?"), as in fnmatch(3)
bool GlobMatch(const std::string& pattern, const std::string& text);

enum class Better { kUnknown, kLower, kHigher };

// the first rule whose globs all match a (run, metric) decides its tolerance
struct ToleranceRule {
  std::string metric = "*";  // fnmatch globs
  std::string controller = "*";
  std::string scenario = "*";
  std::string layer = "*";
  double rel = 0.0;
  double abs = 0.0;
  bool ignore = false;  // not compared at all (timings)
  std::string why;
  std::string name;  // "default" or "rules[2]", for the report
};

struct DirectionRule {
  std::string metric;
  Better better = Better::kUnknown;
};

struct Tolerances {
  std::string source;  // the file, or "exact"
  ToleranceRule fallback;
  std::vector<ToleranceRule> rules;
  std::vector<DirectionRule> directions;

  const ToleranceRule& For(const RunKey& run, const std::string& metric) const;
  Better BetterOf(const std::string& metric) const;
};

// strict reader of a tolerance file; messages name `source` and the JSON path
Tolerances ParseTolerances(const Json& j, const std::string& source);
Tolerances LoadTolerancesFile(const std::string& path);

// zero tolerance: only bitwise-identical metrics pass
Tolerances ExactTolerances();

bool WithinTolerance(double baseline, double current, const ToleranceRule& rule);

struct MetricChange {
  std::string run;  // "ci: paper_road/smc/mr/rep0"
  std::string metric;
  double baseline = 0.0;
  double current = 0.0;
  ToleranceRule rule;
  Better better = Better::kUnknown;

  // "worse", "better" or "moved" (direction unknown)
  std::string Direction() const;
};

struct RunChange {
  std::string run;
  std::string what;  // "removed (seed …)", "diverged: …", …
};

struct Comparison {
  std::string baseline_label;  // path and build of each side
  std::string current_label;
  std::string tolerances_source;
  std::vector<MetricChange> moved;  // beyond tolerance
  std::vector<RunChange> status;    // diverged runs (either side)
  std::vector<RunChange> removed_runs;
  std::vector<RunChange> added_runs;
  std::vector<RunChange> removed_metrics;  // what = metric name
  std::vector<RunChange> added_metrics;
  std::vector<std::string> notes;  // parameter and build differences
  // --only-common: the runs of one side only (labels), left out instead of removed or added
  bool only_common = false;
  std::vector<std::string> only_in_baseline, only_in_current;
  std::size_t runs_matched = 0;
  std::size_t metrics_checked = 0;
  std::size_t metrics_ignored = 0;
  // the largest relative change that stayed within tolerance (0 when all are identical)
  double largest_rel_within = 0.0;
  std::string largest_within;  // "run metric"

  bool Regressed() const;
  // one line: "within tolerance: …" or "REGRESSION: …"
  std::string Verdict() const;
};

// `only_common`: only the runs on both sides are compared, the others listed as left out (a
// subset of the jobs against the full baseline); throws std::invalid_argument when no run is
// on both sides
Comparison Compare(const ResultSet& baseline, const ResultSet& current, const Tolerances& tolerances,
                   bool only_common = false);

// the shape of a result set as a user gave it: "a jobs folder (2 jobs: ci, reproduce)" or "one
// results folder" (a summary.json named directly: "one results file"); `path` is what was given
std::string ResultSetShape(const ResultSet& set, const std::string& path);
// whether the set is a folder of jobs (its jobs named), not one results folder or file
bool IsJobsFolder(const ResultSet& set);

// terminal table, GitHub Markdown for a pull-request comment, machine JSON. Beyond
// kListMovedUpTo moved metrics the text and the Markdown group them by scenario, controller and
// layer (runs, metrics moved, the largest move); `all` lists every one in the text.
inline constexpr std::size_t kListMovedUpTo = 20;
std::string ComparisonText(const Comparison& c, bool all = false);
std::string ComparisonMarkdown(const Comparison& c);
Json ComparisonJson(const Comparison& c);

// `compare --html`: one page with the verdict, then per job and scenario group the
// headline of both sides side by side — each cell baseline → current with the change, bold
// where the change exceeds the two 95 % intervals together (√(h_b² + h_c²)) and the 0.1
// the cells show — and both
// headlines in full, folded
std::string ComparisonHtml(const ResultSet& baseline, const ResultSet& current, const Comparison& c);

}  // namespace seatbench::bench
