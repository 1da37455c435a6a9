#pragma once
// Feng et al. 2025's seat rig (docs/model.md §12.8, Paper): 0 A passive against on-off skyhook
// under their random input, on the rig and in their simulation, and how close a job's runs of
// the `seat` preset come to the relative changes. Rendering is the report's
// (bench/report/tables.hpp).
#include <span>
#include <string>
#include <vector>

#include "bench/engine/run_record.hpp"

namespace seatbench::bench {

// one published figure: passive (0 A) and skyhook on the rig and in their simulation
struct SeatRigFigure {
  const char* quantity;  // "FW-RMS (Wk-weighted a_w, m/s²)"
  const char* metric;    // the run metric it is compared with
  double scale;          // metric × scale = the figure's unit (stroke m → mm)
  double rig_passive, rig_skyhook, sim_passive, sim_skyhook;
};
std::span<const SeatRigFigure> SeatRigFigures();

// the input that matches their description (ISO 7096 random input, dominant at 2 Hz): EM1,
// the class whose band (1.5-2.5 Hz) is centred on 2 Hz
inline constexpr const char* kSeatRigScenario = "em1";
// a relative change is met within ±5 points
inline constexpr double kSeatRigTolerancePts = 5.0;

// 100 (skyhook − passive) / passive
double RelativeChangePct(double passive, double skyhook);

struct SeatRigScore {
  const SeatRigFigure* figure = nullptr;
  double passive = 0.0, skyhook = 0.0;  // ours, mean over roads, in the figure's unit
  double change_pct = 0.0;              // ours
  double rig_change_pct = 0.0, sim_change_pct = 0.0;
  bool meets_rig = false, meets_sim = false;  // within kSeatRigTolerancePts
};
// every figure on `scenario` from the runs of "passive" and "skyhook_onoff"; throws
// std::invalid_argument when either has no completed run there
std::vector<SeatRigScore> ScoreSeatRig(const std::vector<RunRecord>& records, const std::string& scenario);

}  // namespace seatbench::bench
