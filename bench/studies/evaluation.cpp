#include "bench/studies/evaluation.hpp"

#include <limits>

#include "scenarios/rng.hpp"

namespace seatbench::bench {

namespace {

// the set's matrix: its scenarios × repetitions under its layer, no passive reference
MatrixSpec SetMatrix(const std::vector<std::string>& controllers, const EvaluationSet& set, int jobs) {
  MatrixSpec spec;
  spec.controllers = controllers;
  spec.scenarios = set.scenarios;
  spec.layers = {set.layer};
  spec.repetitions = set.repetitions;
  spec.jobs = jobs;
  spec.passive_reference = false;
  return spec;
}

Config Seeded(Config config, const EvaluationSet& set) {
  config.seed = set.seed;
  return config;
}

}  // namespace

std::vector<RunRecord> Evaluate(const Config& config, const std::vector<std::string>& controllers,
                                const EvaluationSet& set, int jobs) {
  return RunMatrix(Seeded(config, set), SetMatrix(controllers, set, jobs));
}

std::vector<std::vector<RunRecord>> EvaluateEach(const std::vector<Config>& configs, const std::string& controller,
                                                 const EvaluationSet& set, int jobs) {
  std::vector<Config> seeded;
  seeded.reserve(configs.size());
  for (const Config& c : configs) seeded.push_back(Seeded(c, set));
  std::vector<std::vector<RunRecord>> out(configs.size());
  for (RunRecord& r : RunVariants(seeded, SetMatrix({controller}, set, jobs))) {
    out[static_cast<std::size_t>(r.block)].push_back(std::move(r));
  }
  return out;
}

std::vector<std::uint64_t> RoadSeeds(const Config& config, const EvaluationSet& set) {
  std::vector<std::uint64_t> seeds;
  for (const auto& s : set.scenarios) {
    if (!IsRandom(config.Scenario(s))) continue;
    for (int rep = 0; rep < set.repetitions; ++rep) {
      seeds.push_back(scenarios::DeriveSeed(set.seed, s, static_cast<std::uint64_t>(rep)));
    }
  }
  return seeds;
}

std::vector<double> MetricValues(const std::vector<RunRecord>& records, const std::string& controller,
                                 const std::string& scenario, const std::string& metric) {
  std::vector<double> values;
  for (const auto& r : records) {
    if (r.controller != controller || r.scenario != scenario) continue;
    const auto it = r.metrics.find(metric);
    values.push_back(r.status != RunStatus::kOk || it == r.metrics.end()
                         ? std::numeric_limits<double>::quiet_NaN()
                         : it->second);
  }
  return values;
}

const std::vector<std::string>& HeadlineMetrics() {
  static const std::vector<std::string> keys{
      "seat_accel_rms_m_per_s2", "seat_vel_rms_m_per_s",   "seat_disp_rms_m",
      "seat_a_w_m_per_s2",       "seat_vdv_m_per_s1_75",   BandRmsKey(kOrganBand),
      "stroke_rms_m",            "stroke_max_abs_m"};
  return keys;
}

}  // namespace seatbench::bench
