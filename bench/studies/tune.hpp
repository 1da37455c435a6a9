#pragma once
// Gain tuning on equal terms (`seatbench tune`): every controller's tunable gains
// (the registry entry's gains, controllers/registry.hpp) are searched by the same particle swarm (damper/pso.hpp)
// with the same evaluation budget on training seeds, and defaults and tuned gains are then
// compared on held-out seeds disjoint from the training seeds.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <limits>

#include "analysis/inference.hpp"
#include "bench/studies/evaluation.hpp"
#include "bench/studies/frontier.hpp"
#include "bench/studies/matrix_file.hpp"
#include "bench/engine/preset.hpp"
#include "controllers/registry.hpp"

namespace seatbench::bench {

// what the search minimises: the mean of `metric` over the training runs (with
// `relative_to_passive`: the mean of metric / 0 V passive's metric on the same road, the
// block-mean ratio of docs/model.md §12.7), times
// 1 + penalty_weight · (Σ max(0, worst/limit − 1) over the two constraints (worst = the
// largest value over the training runs) + the mean end-stop impacts per run); a diverged run
// makes it +inf
struct TuneObjective {
  std::string metric = "seat_a_w_m_per_s2";
  bool relative_to_passive = false;
  double max_stroke_m = 0.05;           // on stroke_max_abs_m (seat suspension travel ±5 cm)
  double max_saturation_ratio = 0.6;    // on voltage_saturation_ratio (time at φ_max; the
                                        // two-state laws sit there about half the time)
  double penalty_weight = 10.0;
};

// the objective of a set of training runs (all runs of one controller); `passive`: 0 V
// passive's runs on the same roads (needed when objective.relative_to_passive)
double ObjectiveValue(const std::vector<RunRecord>& runs, const TuneObjective& objective,
                      const std::vector<RunRecord>& passive = {});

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
  // the passive seat of the held-out roads (the reference row beside 0 V passive) is chosen among
  // passive at this many voltages from 0 to φ_max, as a matrix block's frontier (the default
  // matrix's seat block: 11); 0: no references (run --tune, which keeps only the gains)
  int reference_points = 11;
  int jobs = 1;            // threads: controllers tuned in parallel, then each swarm's particles (results do not depend on it)
  std::string command;     // the command that regenerates the tuned gains, every setting given (empty: "seatbench tune")
  std::string command_line;  // the command line as typed (empty: not recorded)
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
  std::vector<RunRecord> training_passive;  // 0 V passive on the training roads (relative objective only)
  // the references on the held-out roads: 0 V passive ("passive") and passive at every
  // reference voltage; the passive seat among them, chosen as a block's (docs/model.md §12.6)
  std::vector<RunRecord> reference_holdout;
  std::string passive_seat;  // its label ("passive@0.25V", or "passive" for 0 V)
  double passive_seat_voltage_v = 0.0;
  Config tuned_config;  // `config` with the tuned gains (labelled Calibrated, TunedPreset)
  double duration_s = 0.0;  // of the training and held-out runs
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
// {"tuned": {name: tuned gains}} for the laws with gains (passive excepted): a parameter file
// under which "<law>@tuned" runs beside "<law>" (a block's preset keeps it: tuned gains merge)
Json TunedSectionJson(const TuneResult& result);

// the tuned gains over `base` (what the study's --preset and --params set, so that the plant is
// the one tuned on) as a preset named `tuned`: every tuned gain labelled Calibrated, the search
// recorded under "fit" (`seatbench run --preset tuned_preset.json`)
Preset TunedPreset(const TuneResult& result, const TuneSpec& spec, Preset base = {});

// `base` (the preset the study ran on) with a `tuned` section holding the tuned gains, every
// one labelled Calibrated, and the search recorded under fit.tuning: a block on that preset
// runs "<law>@tuned" beside "<law>" (gains of laws not tuned now are kept from `base`)
Preset WithTunedSection(Preset base, const TuneResult& result, const TuneSpec& spec);

// where a value sits in its search box: "lower" or "upper" within kAtBoundTolerance of the
// box's extent (in the box's own coordinates: log for a log box) from that edge, else "" (the
// search may have stopped at the box rather than at an optimum)
inline constexpr double kAtBoundTolerance = 1e-3;
std::string AtBound(const controllers::GainBox& box, double value);

// a paired t-test over the same held-out roads, Holm-adjusted within its family (one metric
// on one scenario); NaN where a run diverged or fewer than two roads ran
struct PairComparison {
  std::string a, b;  // controller names (or "default"/"tuned" of one controller)
  analysis::PairedTest test{};
  double holm_p = std::numeric_limits<double>::quiet_NaN();
  // the effect size: 100 (a − b) / b per road, its mean and 95 % interval over the roads
  PairedFigure relative_pct;
};

// every pair of tuned controllers on `metric` and `scenario`
std::vector<PairComparison> BetweenControllers(const TuneResult& r, const std::string& scenario,
                                               const std::string& metric);
// tuned vs default gains of each controller with tunable gains
std::vector<PairComparison> TunedVsDefault(const TuneResult& r, const std::string& scenario,
                                           const std::string& metric);
// mean and 95 % Student-t interval of `metric` over the held-out runs of one controller
analysis::MeanInterval HoldoutInterval(const std::vector<RunRecord>& records, const std::string& controller,
                                       const std::string& scenario, const std::string& metric);

// `run --tune BUDGET` (docs/model.md §12.7): in each block with a passive frontier, every law with
// gains (passive excepted) whose block parameters hold no tuned gains is tuned there and runs as
// "<law>@tuned" beside "<law>". The swarm, the training roads, the duration and the objective are
// those the block preset's fit.tuning records for its committed tuned laws (else: 12 particles,
// 2 training roads per input, 30 s, the block-mean ratio with the end-stop penalty), so a new law
// meets them on equal terms; only the budget is the caller's. The gains go into the block's
// parameters (Calibrated). Returns a line per block that tuned something, and a warning when
// `budget` is not the committed laws'.
std::vector<std::string> TuneMatrixBlocks(const Config& job, MatrixDefinition& matrix, int budget, int jobs,
                                          const TuneProgressFn& progress = {});

// everything above as one JSON document
Json TuneJson(const TuneResult& result, const TuneSpec& spec);

}  // namespace seatbench::bench
