#pragma once
// Monte Carlo robustness (`seatbench robust`): plant and damper parameters are drawn from
// stated distributions, every selected controller runs on the same road with each drawn
// parameter set, and each metric's distribution over the samples is reported (median,
// 5-95 %, worst case with the sample's parameters). The controllers and the inverse model
// are built on the sampled parameters, so this measures how each law fares across
// occupants and parts, not how it copes with a wrong model (the hil layer does that).
#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "bench/studies/evaluation.hpp"

namespace seatbench::bench {

// one sampled parameter: uniform on [lo, hi] (absolute), or its nominal value scaled by
// 1 + U(−fraction, fraction) (relative); `lo`/`hi` are the resolved bounds either way
struct ParameterDistribution {
  std::string section;  // "plant" or "damper"
  std::string key;      // the field's JSON name
  bool relative = false;
  double fraction = 0.0;  // relative only
  double lo = 0.0;
  double hi = 0.0;
};

// the defaults (Assumed): m_s_kg uniform 55–110 kg; k_s, k_v, k_t ±15 %; c_s, c_v ±10 %;
// the 15 Table 1 coefficients of the MR damper ±10 %; bounds resolved against `config`
std::vector<ParameterDistribution> DefaultDistributions(const Config& config);

// a strict distribution file over the defaults: {"plant": {"m_s_kg": {"uniform": [60, 100]},
// "k_s_n_per_m": {"relative": 0.2}}, "damper": {...}}; a key given replaces its default
// (relative 0 fixes it); errors name `source`, the JSON path and the allowed values
std::vector<ParameterDistribution> ParseDistributions(const Json& j, const std::string& source,
                                                      const Config& config);
std::vector<ParameterDistribution> LoadDistributionFile(const std::string& path, const Config& config);

struct RobustSpec {
  std::vector<std::string> controllers;  // empty: every registered controller
  std::string scenario = "paper_road";
  controllers::ActuationLayer layer = controllers::ActuationLayer::kMr;
  int samples = 32;
  std::uint64_t seed = 1;  // sample i draws from DeriveSeed(seed, "robust_sample", i)
  int jobs = 1;            // samples in parallel; results do not depend on it
};

struct RobustSample {
  int index = 0;
  Json parameters = Json::object();  // {"plant": {key: value}, "damper": {...}}
  bool failed = false;               // the parameter set was rejected (message says why)
  std::string message;
  std::vector<RunRecord> runs;       // one per controller
};

// the parameter values of sample `index` (section → key → value), in distribution order
Json DrawSample(const std::vector<ParameterDistribution>& distributions, std::uint64_t seed, int index);

struct MetricSpread {
  double median = 0.0, p05 = 0.0, p95 = 0.0, worst = 0.0;  // worst: the largest value
  int worst_sample = -1;
  int n = 0;  // samples with a finished run
};

struct RobustResult {
  std::vector<std::string> controllers;
  std::vector<ParameterDistribution> distributions;
  std::vector<RobustSample> samples;
  // per controller: every headline metric's spread, diverged runs and failed samples
  std::map<std::string, std::map<std::string, MetricSpread>> spread;
  std::map<std::string, int> diverged;
  int failed_samples = 0;
};

using RobustProgressFn = std::function<void(const std::string& line)>;

// checks the spec (throws std::invalid_argument before any run) and runs every sample
RobustResult RunRobust(const Config& config, const RobustSpec& spec,
                       const std::vector<ParameterDistribution>& distributions,
                       const RobustProgressFn& progress = {});

// the whole result as one JSON document (robust.json); the tables are the report's
// (bench/report/study_tables.hpp)
Json RobustJson(const RobustResult& result, const RobustSpec& spec);

}  // namespace seatbench::bench
