#include "bench/engine/run_record.hpp"

namespace seatbench::bench {

void RunRecord::Take(const RunOutput& out, const RunSpec& spec, const AnalysisParams& analysis) {
  status = out.status;
  message = out.message;
  failure = out.failure;
  metrics = ComputeRunMetrics(out, spec.sim, spec.damper.phi_max_v, analysis, spec.end_stops);
  timing = out.timing;
}

std::map<GroupKey, Metrics> MeanOverRepetitions(const std::vector<RunRecord>& records) {
  std::map<GroupKey, Metrics> sums;
  std::map<GroupKey, std::map<std::string, int>> counts;
  for (const auto& r : records) {
    const GroupKey key{r.scenario, r.layer, r.controller};
    for (const auto& [name, value] : r.metrics) {
      sums[key][name] += value;
      counts[key][name] += 1;
    }
  }
  for (auto& [key, metrics] : sums) {
    for (auto& [name, value] : metrics) value /= counts[key][name];
  }
  return sums;
}

std::string RunLabel(std::string_view scenario, std::string_view controller, std::string_view layer,
                     int repetition) {
  std::string label;
  label.append(scenario).append("/").append(controller).append("/").append(layer);
  return label.append("/rep").append(std::to_string(repetition));
}

std::string RunLabel(const RunRecord& r) {
  return RunLabel(r.scenario, r.controller, plant::EnumToString(r.layer), r.repetition);
}

}  // namespace seatbench::bench
