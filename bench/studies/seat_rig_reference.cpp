#include "bench/studies/seat_rig_reference.hpp"

#include <array>
#include <cmath>
#include <stdexcept>

namespace seatbench::bench {

std::span<const SeatRigFigure> SeatRigFigures() {
  // their random-input results (docs/model.md §12.8): rig and simulation, passive → skyhook
  static const std::array<SeatRigFigure, 3> figures{{
      {"FW-RMS (Wk-weighted a_w, m/s²)", "seat_a_w_m_per_s2", 1.0, 1.19, 0.99, 1.07, 1.04},
      {"VDV (m/s^1.75)", "seat_vdv_m_per_s1_75", 1.0, 3.72, 3.22, 3.82, 2.72},
      {"RMS relative displacement (mm)", "stroke_rms_m", 1e3, 4.96, 3.71, 5.01, 3.49},
  }};
  return figures;
}

double RelativeChangePct(double passive, double skyhook) { return 100.0 * (skyhook - passive) / passive; }

namespace {

double MeanOf(const std::vector<RunRecord>& records, const std::string& scenario, const std::string& controller,
              const char* metric) {
  double sum = 0.0;
  int n = 0;
  for (const RunRecord& r : records) {
    if (r.scenario != scenario || r.controller != controller || r.status != RunStatus::kOk) continue;
    const auto it = r.metrics.find(metric);
    if (it == r.metrics.end()) continue;
    sum += it->second;
    ++n;
  }
  if (n == 0) {
    throw std::invalid_argument("seat rig: no completed run of " + controller + " on " + scenario + " with " + metric);
  }
  return sum / n;
}

}  // namespace

std::vector<SeatRigScore> ScoreSeatRig(const std::vector<RunRecord>& records, const std::string& scenario) {
  std::vector<SeatRigScore> out;
  for (const SeatRigFigure& f : SeatRigFigures()) {
    SeatRigScore s;
    s.figure = &f;
    s.passive = f.scale * MeanOf(records, scenario, "passive", f.metric);
    s.skyhook = f.scale * MeanOf(records, scenario, "skyhook_onoff", f.metric);
    s.change_pct = RelativeChangePct(s.passive, s.skyhook);
    s.rig_change_pct = RelativeChangePct(f.rig_passive, f.rig_skyhook);
    s.sim_change_pct = RelativeChangePct(f.sim_passive, f.sim_skyhook);
    s.meets_rig = std::abs(s.change_pct - s.rig_change_pct) <= kSeatRigTolerancePts;
    s.meets_sim = std::abs(s.change_pct - s.sim_change_pct) <= kSeatRigTolerancePts;
    out.push_back(s);
  }
  return out;
}

}  // namespace seatbench::bench
