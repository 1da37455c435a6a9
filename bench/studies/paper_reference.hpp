#pragma once
// The paper's reported values (docs/model.md §9, Paper) and how close a job comes to them:
// Table 4 and the RMS reductions, the tolerance of a verdict, the paper's ranking per signal,
// and the score of each layer that `reproduce` and `calibrate` judge on. Rendering them is
// the report's (bench/report/tables.hpp).
#include <map>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "bench/engine/run_record.hpp"

namespace seatbench::bench {

// Table 4 (seat velocity) and the acceleration and displacement RMS reductions (%), in the
// paper's controller order
struct PaperRow {
  const char* controller;
  double vel_max, vel_min, vel_mean, vel_rms, vel_red;
  double acc_red, disp_red;
};
std::span<const PaperRow> PaperRows();

// one of the paper's reported values a reproduction is judged on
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

// the signals the paper ranks passive > smc > fuzzy_smc > skyhook_backstepping >
// backstepping_smc on: (signal name, RMS metric)
std::span<const std::pair<const char*, const char*>> RankedSignals();

// whether each controller's RMS `key` lies below the previous one's in the paper's order on
// (scenario, layer); false with *missing set when a controller did not run
bool RankingHolds(const std::map<GroupKey, Metrics>& groups, const std::string& scenario,
                  controllers::ActuationLayer layer, const std::string& key, std::string* missing);

// the layers `scenario` ran under, in the groups' order
std::vector<controllers::ActuationLayer> LayersOf(const std::map<GroupKey, Metrics>& groups,
                                                  const std::string& scenario);

// how close one layer of a job comes to the paper on `scenario`: the values within
// tolerance, and the paper's ranking per signal (acceleration, velocity, displacement RMS)
struct ReproduceScore {
  controllers::ActuationLayer layer = controllers::ActuationLayer::kMr;
  int within = 0;
  int values = 0;          // of PaperValues() (fewer when a controller did not run)
  int rankings_held = 0;   // of 3
  double objective = 0.0;  // Σ (gap / tolerance)², to break ties
};
std::vector<ReproduceScore> ScoreReproduction(const std::vector<RunRecord>& records, const std::string& scenario);

// REPRODUCED: some layer has every value within tolerance and all three rankings
bool Reproduced(const std::vector<ReproduceScore>& scores);

// the layer that comes closest: most values within tolerance, then the least objective;
// nullptr when there is none
const ReproduceScore* ClosestLayer(const std::vector<ReproduceScore>& scores);

// of named sets of scores (a preset each), the one whose closest layer comes closest;
// nullptr when there is none
const std::pair<std::string, std::vector<ReproduceScore>>* ClosestPreset(
    const std::vector<std::pair<std::string, std::vector<ReproduceScore>>>& presets);

}  // namespace seatbench::bench
