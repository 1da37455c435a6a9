#pragma once
// A matrix of runs: controllers × scenarios × actuation layers × repetitions. Each
// (scenario, repetition) road is generated once, seeded by DeriveSeed(seed, scenario,
// repetition), and shared by every controller and layer, so all laws see the same road
// and adding a controller never shifts another's noise.
#include <atomic>
#include <functional>
#include <string>
#include <vector>

#include "bench/engine/config.hpp"
#include "bench/engine/preset.hpp"
#include "bench/engine/metrics.hpp"
#include "bench/engine/run_record.hpp"

namespace seatbench::bench {

// the largest frontier a block may ask for: 10 mV steps on a 2 V damper, far finer than a
// seat can be built to; a job's memory grows linearly with it (README "Output")
inline constexpr int kMaxFrontierPoints = 201;

struct MatrixSpec {
  std::vector<std::string> controllers;
  std::vector<std::string> scenarios;
  std::vector<controllers::ActuationLayer> layers;
  int repetitions = 1;  // seeds per random scenario (deterministic ones run once)
  bool keep_series = false;
  int jobs = 1;  // runs in parallel; results do not depend on it
  // run only the road instances (scenario, repetition) whose index i in this block has
  // i % shard_count == shard_index (complete passive-referenced groups)
  int shard_index = 0;
  int shard_count = 1;
  // add passive when missing, as the reference of every reduction; false runs only the
  // listed controllers (no reductions unless passive is among them)
  bool passive_reference = true;
  // the passive trade-off frontier (docs/model.md §12.4): with N >= 2, passive also runs at the
  // constant voltages i·φ_max/(N−1), i = 1 … N−1, labelled passive@<voltage>V (0 V is
  // passive itself); 0: no frontier; at most kMaxFrontierPoints
  int frontier_points = 0;
  // this block's own parameters over the job's: a preset (name or file), then a parameter
  // JSON in the --params format. Two blocks with different parameters may not share a
  // scenario name (results are keyed by scenario, controller and layer).
  std::string preset;
  Json parameters = Json::object();

  // the block sets parameters of its own
  bool HasOwnParameters() const { return !preset.empty() || !parameters.empty(); }
};

// the job's configuration with the block's preset and parameters applied (the job's own
// when the block has none), except a duration set on the command line (--duration), which
// holds for every block; errors name the block's preset or parameter path
Config BlockConfig(const Config& job, const MatrixSpec& block);

// the labels of the frontier's passive settings beyond 0 V for N points up to φ_max
std::vector<std::string> FrontierLabels(int points, double phi_max_v);

// the embedded default job: the paper's five controllers on paper_road and hil_sine, mr
MatrixSpec DefaultMatrix();

// the `reproduce` job: the paper's five controllers on paper_road under ideal_active,
// ideal_semiactive and mr
MatrixSpec ReproduceMatrix();

// interruption and resumption of a matrix (seatbench run, README "Interruption")
struct RunControl {
  // non-zero: start no new run, and stop the runs in progress at their next control period;
  // they come back with RunRecord::missing set. InstallInterruptHandler's flag.
  const std::atomic<int>* stop = nullptr;
  // runs of an interrupted job, kept instead of rerun: matched by (scenario, controller,
  // layer, repetition, seed), with their metrics, status and timing
  const std::vector<RunRecord>* done = nullptr;
  // runs in a child process each (SimulateIsolated): none, the runs of plug-in and Python
  // laws (the laws from outside the tree), or every run
  enum class Isolate { kNone, kOutsideLaws, kAll } isolate = Isolate::kNone;
};

// the number of runs RunMatrix would do (checks every name; throws like RunMatrix)
std::size_t CountRuns(const Config& config, const MatrixSpec& spec);

// checks every name first (throws std::invalid_argument before any run); passive is
// added when missing (MatrixSpec::passive_reference), as the reference of every reduction
std::vector<RunRecord> RunMatrix(const Config& config, MatrixSpec spec,
                                 const ProgressFn& progress = {}, const RunControl& control = {});

// several blocks as one job, each as RunMatrix would run it, with every run of every block
// in one pool of max(jobs) threads (one run per work item: no block waits for another's
// last road). A run an earlier block has (same controller, scenario, layer, repetition:
// the same inputs) runs once and is returned with the earlier block only. Records come in
// block order with RunRecord::block set; progress counts the job's distinct runs, starting
// after the runs kept from an interrupted job.
std::vector<RunRecord> RunBlocks(const Config& config, std::vector<MatrixSpec> blocks,
                                 const ProgressFn& progress = {}, const RunControl& control = {});

// the one matrix `spec` (no block parameters of its own) under each configuration of
// `configs` (a swarm's particles: the gains of each), as RunMatrix would run it under each, in
// one pool: no run is shared between configurations, and the runs of one scenario batch across
// them. Records in configuration order, RunRecord::block the configuration's index. The
// configurations share one road per (scenario, repetition): they must have the same seed and time
// grid, and `spec` no parameters of its own (else std::invalid_argument). Each record equals
// RunMatrix's under its configuration, bitwise.
std::vector<RunRecord> RunVariants(const std::vector<Config>& configs, const MatrixSpec& spec,
                                   const ProgressFn& progress = {}, const RunControl& control = {});

}  // namespace seatbench::bench
