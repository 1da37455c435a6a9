#pragma once
// Per-run metrics over t ≥ settle_s (SPEC §8). Every metric name carries its unit
// suffix; dimensionless ones end in _ratio, _pct or _count.
#include <map>
#include <string>

#include "bench/simulation.hpp"

namespace seatbench::bench {

using Metrics = std::map<std::string, double>;

// seat acceleration / velocity / displacement Max, Min, Mean (of |x|), RMS; body
// acceleration; working space; tyre load; e1–e3 and s RMS/max; damper force and voltage
// statistics; inverse-model force-tracking error; ISO 2631-1 a_w, VDV, MTVV; 4–12 Hz band
Metrics ComputeRunMetrics(const RunOutput& run, const SimulationParams& sim,
                          double phi_max_v);

// adds "<key>_reduction_pct" = 100 (passive − value)/passive for the headline RMS values
void AddReductions(Metrics& run, const Metrics& passive);

// the metrics that get a reduction against passive (Tables 3–5 and comfort)
const std::vector<std::string>& ReductionKeys();

}  // namespace seatbench::bench
