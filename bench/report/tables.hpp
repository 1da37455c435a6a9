#pragma once
// The text tables of a matrix: the paper's Tables 3–5, the side-by-side comparison with
// the paper's values (SPEC §9), the matrix summary, the HIL quantities and the failed runs.
#include <map>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "bench/engine/config.hpp"
#include "bench/engine/frontier.hpp"
#include "bench/engine/run_record.hpp"

namespace seatbench::bench {

// "mr", "hil": a layer as tables and headings name it
std::string LayerName(controllers::ActuationLayer layer);

// Tables 3 (acceleration), 4 (velocity), 5 (displacement) per scenario and layer
std::string PaperTables(const std::vector<RunRecord>& records);

// SPEC §9 (Paper): Table 4 (seat velocity) and the acceleration and displacement RMS
// reductions (%), in the paper's controller order
struct PaperRow {
  const char* controller;
  double vel_max, vel_min, vel_mean, vel_rms, vel_red;
  double acc_red, disp_red;
};
std::span<const PaperRow> PaperRows();

// one of the paper's reported values a reproduction is judged on (SPEC §9)
struct PaperValue {
  std::string controller;
  std::string metric;  // "seat_vel_rms_m_per_s", "seat_accel_rms_m_per_s2_reduction_pct", ...
  double value = 0.0;
};
// Table 4's velocity RMS per controller, then per law the acceleration, velocity and
// displacement RMS reductions: 17 values
std::vector<PaperValue> PaperValues();

// the tolerance of the verdicts (reproduce, calibrate): an RMS within ±10 % of the paper's,
// a reduction within ±5 points
inline constexpr double kPaperRmsTolerancePct = 10.0;
inline constexpr double kPaperReductionTolerancePts = 5.0;
bool IsReductionMetric(std::string_view metric);
// points for a reduction, % of the paper's value otherwise
double PaperGap(std::string_view metric, double paper, double ours);
bool WithinPaperTolerance(std::string_view metric, double paper, double ours);

// how close one layer of a job comes to the paper on `scenario`: the values within
// tolerance, and the paper's ranking per signal (acceleration, velocity, displacement RMS)
struct ReproduceScore {
  controllers::ActuationLayer layer = controllers::ActuationLayer::kMr;
  int within = 0;
  int values = 0;         // of PaperValues() (fewer when a controller did not run)
  int rankings_held = 0;  // of 3
  double objective = 0.0;  // Σ (gap / tolerance)², to break ties
};
std::vector<ReproduceScore> ScoreReproduction(const std::vector<RunRecord>& records, const std::string& scenario);

// the verdict's first lines: REPRODUCED or NOT REPRODUCED, the values within tolerance per
// layer, the rankings, and which of the `presets` (name → its scores) comes closest
std::string ReproduceVerdict(const std::vector<ReproduceScore>& ours, const std::string& parameters,
                             const std::vector<std::pair<std::string, std::vector<ReproduceScore>>>& presets);

// our Tables 3–5 for the paper road in full beside the paper's values with a gap column
// (the paper gives Table 4 in full, of Tables 3 and 5 only the RMS reductions), per layer,
// and whether the paper's ranking holds
std::string ReproduceTables(const std::vector<RunRecord>& records, const std::string& scenario);

// per scenario and layer: each controller's seat-acceleration RMS (mean ± sample
// standard deviation over seeds) and its reduction vs passive
std::string MatrixSummaryTable(const std::vector<RunRecord>& records);

// the paper's HIL quantities for every scenario run on the hil layer: demanded vs
// produced force, cylinder vs model stroke, passive − backstepping_smc seat RMS
std::string HilTables(const std::vector<RunRecord>& records);

// "## Against the passive frontier" (SPEC §12.4): per block, scenario and layer with a
// frontier, every controller's a_w and working space, its a_w reduction against 0 V
// passive and the best passive setting, and its frontier gain, each the mean over roads
// ± the 95 % half-width (paired by road; * where the interval excludes zero), best gain
// first; then the passive settings. SEAT beside a_w, with the input's SEAT limit where it
// has one (`config` names the scenarios). Empty when no block has a frontier.
std::string FrontierTables(const std::vector<RunRecord>& records, const Config& config);
// its parts: the "## Against the passive frontier" heading with the legend; one
// frontier's heading text ("em1 — layer mr (5 roads; best passive passive@2V)") and tables
std::string FrontierIntro();
std::string FrontierHeading(const Frontier& f);
std::string FrontierSection(const Frontier& f, const Config& config);

// "## Failed runs": every diverged run with its message (time and state at failure);
// empty when none failed
std::string FailedRunsTable(const std::vector<RunRecord>& records);

}  // namespace seatbench::bench
