#pragma once
// Gain tuning on equal terms (`seatbench tune`): every controller's tunable gains
// (the registry entry's gains, controllers/registry.hpp) are searched by the same particle swarm (damper/pso.hpp)
// with the same evaluation budget on training seeds, and defaults and tuned gains are then
// compared on held-out seeds disjoint from the training seeds.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "bench/studies/evaluation.hpp"
#include "bench/engine/preset.hpp"
#include "controllers/registry.hpp"

namespace seatbench::bench {

// what the search minimises: the mean of `metric` over the training runs, times
// 1 + penalty_weight · Σ max(0, worst/limit − 1) over the two constraints (worst = the
// largest value over the training runs); a diverged run makes it +inf
struct TuneObjective {
  std::string metric = "seat_a_w_m_per_s2";
  double max_stroke_m = 0.05;           // on stroke_max_abs_m (seat suspension travel ±5 cm)
  double max_saturation_ratio = 0.6;    // on voltage_saturation_ratio (time at φ_max; the
                                        // two-state laws sit there about half the time)
  double penalty_weight = 10.0;
};

// the objective of a set of training runs (all runs of one controller)
double ObjectiveValue(const std::vector<RunRecord>& runs, const TuneObjective& objective);

struct TuneSpec {
  std::vector<std::string> controllers;  // empty: every registered controller
  std::vector<std::string> scenarios{"paper_road", "iso_C_20"};
  controllers::ActuationLayer layer = controllers::ActuationLayer::kMr;
  int training_seeds = 3;  // repetitions per scenario
  int holdout_seeds = 5;
  std::uint64_t seed = 1;  // training and held-out base seeds are derived from it
  int budget = 64;         // objective evaluations per controller (particles × iterations)
  int swarm_size = 8;      // particles (capped at the budget)
  TuneObjective objective;
  int jobs = 1;            // threads: controllers tuned in parallel, then each swarm's particles (results do not depend on it)
};

struct TunedController {
  std::string name;
  std::vector<controllers::GainBox> boxes;
  Json default_gains = Json::object();  // the configured values of the tunable gains
  Json tuned_gains = Json::object();    // the defaults unless the search beat them
  double default_objective = 0.0;       // on the training seeds
  double tuned_objective = 0.0;
  std::int64_t evaluations = 0;
};

struct TuneResult {
  std::vector<TunedController> controllers;
  EvaluationSet training, holdout;
  std::vector<std::uint64_t> training_road_seeds, holdout_road_seeds;
  std::vector<RunRecord> default_holdout, tuned_holdout;  // the same held-out roads
  Config tuned_config;  // `config` with the tuned gains (labelled Calibrated, TunedPreset)
};

// one progress line (a controller's swarm iteration, or a held-out evaluation)
using TuneProgressFn = std::function<void(const std::string& line)>;

// checks the spec (throws std::invalid_argument naming the problem before any run), tunes,
// and evaluates defaults and tuned gains on the held-out seeds
TuneResult Tune(const Config& config, const TuneSpec& spec, const TuneProgressFn& progress = {});

// the training and held-out sets of a spec (base seeds DeriveSeed(seed, "tune_training"|
// "tune_holdout", 0)); throws std::logic_error if any road seed is in both
std::pair<EvaluationSet, EvaluationSet> TuneSets(const Config& config, const TuneSpec& spec);

// {"controllers": {name: tuned gains}}: a parameter file for `seatbench run --params`
Json TunedParamsJson(const TuneResult& result);

// the tuned gains as a preset named `tuned`: every gain labelled Calibrated, the search
// recorded under "fit" (`seatbench run --preset tuned_preset.json`)
Preset TunedPreset(const TuneResult& result, const TuneSpec& spec);

// tables: tuned gains; mean ± 95 % CI of every headline metric over the held-out seeds,
// default and tuned, per scenario; paired t-tests between the tuned controllers (Holm)
std::string TuneTables(const TuneResult& result, const TuneSpec& spec);

// everything above as one JSON document
Json TuneJson(const TuneResult& result, const TuneSpec& spec);

}  // namespace seatbench::bench
