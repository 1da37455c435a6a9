#pragma once
// The text tables of a matrix: the paper's Tables 3–5, the side-by-side comparison with
// the paper's values (SPEC §9), the matrix summary, the HIL quantities and the failed runs.
#include <map>
#include <span>
#include <string>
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

// our Tables 3–5 for the paper road beside the paper's values with a gap column,
// per layer, and whether the paper's ranking holds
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
