#include "bench/studies/paper_reference.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace seatbench::bench {

namespace {

constexpr PaperRow kPaperRows[] = {
    {"passive", 0.4705, -0.3863, 0.1333, 0.1642, 0.0, 0.0, 0.0},
    {"smc", 0.3253, -0.3208, 0.0857, 0.1126, 31.4, 31.0, 26.3},
    {"fuzzy_smc", 0.2498, -0.2539, 0.0756, 0.0973, 40.7, 44.7, 28.2},
    {"skyhook_backstepping", 0.2356, -0.2053, 0.0755, 0.0946, 42.4, 51.0, 30.0},
    {"backstepping_smc", 0.2176, -0.2064, 0.0727, 0.0913, 44.4, 52.6, 30.3},
};

// the paper's signals, ranked passive > smc > fuzzy_smc > skyhook_backstepping > backstepping_smc
constexpr std::pair<const char*, const char*> kRankedSignals[] = {{"acceleration", "seat_accel_rms_m_per_s2"},
                                                                  {"velocity", "seat_vel_rms_m_per_s"},
                                                                  {"displacement", "seat_disp_rms_m"}};

double Get(const Metrics& m, const std::string& key) {
  const auto it = m.find(key);
  return it == m.end() ? std::nan("") : it->second;
}

// `a` comes closer than `b` (or there is no `b`): more values within tolerance, then the
// least objective
bool Closer(const ReproduceScore& a, const ReproduceScore* b) {
  return b == nullptr || a.within > b->within || (a.within == b->within && a.objective < b->objective);
}

}  // namespace

std::span<const PaperRow> PaperRows() { return kPaperRows; }

std::span<const std::pair<const char*, const char*>> RankedSignals() { return kRankedSignals; }

std::vector<PaperValue> PaperValues() {
  std::vector<PaperValue> out;
  for (const PaperRow& row : kPaperRows) out.push_back({row.controller, "seat_vel_rms_m_per_s", row.vel_rms});
  for (const PaperRow& row : kPaperRows) {
    if (std::string_view(row.controller) == "passive") continue;
    out.push_back({row.controller, "seat_accel_rms_m_per_s2_reduction_pct", row.acc_red});
    out.push_back({row.controller, "seat_vel_rms_m_per_s_reduction_pct", row.vel_red});
    out.push_back({row.controller, "seat_disp_rms_m_reduction_pct", row.disp_red});
  }
  return out;
}

bool IsReductionMetric(std::string_view metric) { return metric.ends_with("_reduction_pct"); }

double PaperGap(std::string_view metric, double paper, double ours) {
  return IsReductionMetric(metric) ? ours - paper : 100.0 * (ours - paper) / std::abs(paper);
}

bool WithinPaperTolerance(std::string_view metric, double paper, double ours) {
  return std::isfinite(ours) && std::abs(PaperGap(metric, paper, ours)) <=
                                    (IsReductionMetric(metric) ? kPaperReductionTolerancePts : kPaperRmsTolerancePct);
}

std::vector<ReproduceScore> ScoreReproduction(const std::vector<RunRecord>& records, const std::string& scenario) {
  const auto groups = MeanOverRepetitions(records);
  std::vector<ReproduceScore> out;
  for (const auto layer : LayersOf(groups, scenario)) {
    ReproduceScore s;
    s.layer = layer;
    for (const PaperValue& v : PaperValues()) {
      const auto it = groups.find(GroupKey{scenario, layer, v.controller});
      if (it == groups.end()) continue;
      ++s.values;
      const double ours = Get(it->second, v.metric);
      if (WithinPaperTolerance(v.metric, v.value, ours)) ++s.within;
      const double tolerance = IsReductionMetric(v.metric) ? kPaperReductionTolerancePts : kPaperRmsTolerancePct;
      const double gap = std::isfinite(ours) ? PaperGap(v.metric, v.value, ours) / tolerance : 1e3;
      s.objective += gap * gap;
    }
    for (const auto& [signal, key] : kRankedSignals) {
      std::string missing;
      if (RankingHolds(groups, scenario, layer, key, &missing)) ++s.rankings_held;
    }
    out.push_back(s);
  }
  return out;
}

bool RankingHolds(const std::map<GroupKey, Metrics>& groups, const std::string& scenario,
                  controllers::ActuationLayer layer, const std::string& key, std::string* missing) {
  bool holds = true;
  double previous = std::numeric_limits<double>::infinity();
  for (const PaperRow& row : kPaperRows) {
    const auto it = groups.find(GroupKey{scenario, layer, row.controller});
    if (it == groups.end()) {
      *missing = row.controller;
      return false;
    }
    const double v = Get(it->second, key);
    if (!(v < previous)) holds = false;
    previous = v;
  }
  return holds;
}

std::vector<controllers::ActuationLayer> LayersOf(const std::map<GroupKey, Metrics>& groups,
                                                  const std::string& scenario) {
  std::vector<controllers::ActuationLayer> layers;
  for (const auto& [key, m] : groups) {
    if (key.scenario == scenario && std::find(layers.begin(), layers.end(), key.layer) == layers.end()) {
      layers.push_back(key.layer);
    }
  }
  return layers;
}

bool Reproduced(const std::vector<ReproduceScore>& scores) {
  return std::any_of(scores.begin(), scores.end(), [](const ReproduceScore& s) {
    return s.values > 0 && s.within == s.values && s.rankings_held == 3;
  });
}

const ReproduceScore* ClosestLayer(const std::vector<ReproduceScore>& scores) {
  const ReproduceScore* best = nullptr;
  for (const ReproduceScore& s : scores) {
    if (Closer(s, best)) best = &s;
  }
  return best;
}

const std::pair<std::string, std::vector<ReproduceScore>>* ClosestPreset(
    const std::vector<std::pair<std::string, std::vector<ReproduceScore>>>& presets) {
  const std::pair<std::string, std::vector<ReproduceScore>>* closest = nullptr;
  for (const auto& p : presets) {
    const ReproduceScore* s = ClosestLayer(p.second);
    if (s != nullptr && Closer(*s, closest == nullptr ? nullptr : ClosestLayer(closest->second))) closest = &p;
  }
  return closest;
}

}  // namespace seatbench::bench
