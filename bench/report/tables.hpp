#pragma once
// The text tables of a matrix: the paper's Tables 3–5, the side-by-side comparison with
// the paper's values (docs/model.md §9), the matrix summary, the HIL quantities and the failed runs.
#include <map>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "bench/engine/config.hpp"
#include "bench/studies/frontier.hpp"
#include "bench/studies/headline_ranking.hpp"
#include "bench/studies/paper_reference.hpp"
#include "bench/studies/seat_rig_reference.hpp"
#include "bench/engine/run_record.hpp"

namespace seatbench::bench {

// "mr", "hil": a layer as tables and headings name it
std::string LayerName(controllers::ActuationLayer layer);

// Tables 3 (acceleration), 4 (velocity), 5 (displacement) per scenario and layer
std::string PaperTables(const std::vector<RunRecord>& records);

// the verdict's first lines: REPRODUCED or NOT REPRODUCED, the values within tolerance per
// layer, the rankings, and which of the `presets` (name → its scores) comes closest
std::string ReproduceVerdict(const std::vector<ReproduceScore>& ours, const std::string& parameters,
                             const std::vector<std::pair<std::string, std::vector<ReproduceScore>>>& presets);

// Feng et al. 2025's seat rig beside ours (`scores` of ScoreSeatRig): per figure our passive →
// skyhook and relative change, the rig's and their simulation's, and a verdict line each
// (REPRODUCED with which of the two it meets within ±5 points, or NOT REPRODUCED with the gaps);
// `parameters` says what ran
std::string SeatRigSection(const std::vector<SeatRigScore>& scores, const std::string& parameters);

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

// "## Against the passive frontier" (docs/model.md §12.4): per block, scenario and layer with a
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

// "## Against the three passive references" (docs/model.md §12.6): per block and layer with a
// frontier, how its passive seat was chosen (every setting's block-mean a_w ratio and
// impacts), then every law per input and as the block mean against 0 V passive, the passive
// seat and the per-input frontier, and where they disagree in sign. Empty without a frontier.
// `blocks` by block index (a missing or unnamed one: "block <i>").
std::string PassiveSeatTables(const std::vector<RunRecord>& records, const std::vector<HeadlineBlock>& blocks);

// "## Failed runs": every diverged run with its message (time and state at failure);
// empty when none failed
std::string FailedRunsTable(const std::vector<RunRecord>& records);

}  // namespace seatbench::bench
