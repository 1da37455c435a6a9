#pragma once
// Evaluating controllers on a fixed set of road instances: the one helper behind
// `seatbench tune` (training and held-out seeds) and `seatbench robust` (one run per
// sampled parameter set), built on RunMatrix.
#include <cstdint>
#include <string>
#include <vector>

#include "bench/engine/config.hpp"
#include "bench/studies/matrix.hpp"

namespace seatbench::bench {

// scenarios × repetitions under one layer; the road of (scenario, repetition) is seeded by
// DeriveSeed(seed, scenario, repetition), as in a matrix whose base seed is `seed`
struct EvaluationSet {
  std::vector<std::string> scenarios;
  controllers::ActuationLayer layer = controllers::ActuationLayer::kMr;
  int repetitions = 1;
  std::uint64_t seed = 1;
};

// the listed controllers of `config` on every road of the set (passive only when listed,
// so no reductions otherwise); road instances run on `jobs` threads, results independent
// of it; throws std::invalid_argument on an unknown name
std::vector<RunRecord> Evaluate(const Config& config, const std::vector<std::string>& controllers,
                                const EvaluationSet& set, int jobs = 1);

// Evaluate(configs[i], {controller}, set) for every configuration (a swarm's particles), in one
// pool of `jobs` threads whose batches take the runs of one road from several configurations
// (RunVariants): out[i] is configs[i]'s, bitwise as Evaluate gives it, for any `jobs`
std::vector<std::vector<RunRecord>> EvaluateEach(const std::vector<Config>& configs, const std::string& controller,
                                                 const EvaluationSet& set, int jobs = 1);

// the seeds of the set's random roads, in run order (deterministic roads have none)
std::vector<std::uint64_t> RoadSeeds(const Config& config, const EvaluationSet& set);

// `metric` of one controller's runs on one scenario, by repetition (NaN where the metric
// is missing or the run diverged)
std::vector<double> MetricValues(const std::vector<RunRecord>& records, const std::string& controller,
                                 const std::string& scenario, const std::string& metric);

// the metrics compared by tune and robust: seat acceleration, velocity and displacement
// RMS, a_w, VDV, 4-12 Hz band RMS and the working space (stroke RMS and max)
const std::vector<std::string>& HeadlineMetrics();

}  // namespace seatbench::bench
