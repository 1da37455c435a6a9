#include "bench/studies/matrix.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <tuple>

#include "bench/engine/batch_kernel.hpp"
#include "bench/engine/isolated_run.hpp"
#include "bench/studies/frontier.hpp"
#include "bench/engine/parallel.hpp"
#include "controllers/registry.hpp"
#include "scenarios/rng.hpp"

namespace seatbench::bench {

MatrixSpec DefaultMatrix() {
  MatrixSpec m;
  for (std::string_view c : controllers::PaperControllers()) m.controllers.emplace_back(c);
  m.scenarios = {"paper_road", "hil_sine"};
  m.layers = {controllers::ActuationLayer::kMr};
  return m;
}

MatrixSpec ReproduceMatrix() {
  MatrixSpec m = DefaultMatrix();
  m.scenarios = {"paper_road"};
  m.layers = {controllers::ActuationLayer::kIdealActive, controllers::ActuationLayer::kIdealSemiactive,
              controllers::ActuationLayer::kMr};
  return m;
}

Config BlockConfig(const Config& job, const MatrixSpec& block) {
  if (!block.HasOwnParameters()) return job;
  Config c = block.preset.empty() ? job : ApplyPreset(FindPreset(block.preset), job);
  if (!block.parameters.empty()) {
    c = ParseConfig(block.parameters, std::move(c), {plant::Provenance::kAssumed, "matrix block parameters"},
                    "$.parameters");
  }
  // a duration given on the command line holds for every block
  const auto duration = job.origins.find("simulation.duration_s");
  if (duration != job.origins.end() && duration->second.source.rfind("command line", 0) == 0) {
    c.spec.sim.duration_s = job.spec.sim.duration_s;
    c.origins["simulation.duration_s"] = duration->second;
    c.spec.Validate();
  }
  return c;
}

std::vector<std::string> FrontierLabels(int points, double phi_max_v) {
  std::vector<std::string> labels;
  // the last point is phi_max itself, not phi_max·(N−1)/(N−1), which may round one ulp above it
  for (int i = 1; i < points; ++i) labels.push_back(PassiveLabel(i == points - 1 ? phi_max_v : phi_max_v * i / (points - 1)));
  return labels;
}

namespace {

// checks every name (throws before anything runs) and adds passive when missing (unless
// the spec opts out) and the frontier's passive settings
MatrixSpec Checked(const Config& config, MatrixSpec spec) {
  if (spec.controllers.empty()) throw std::invalid_argument("no controller selected");
  if (spec.scenarios.empty()) throw std::invalid_argument("no scenario selected");
  if (spec.layers.empty()) throw std::invalid_argument("no actuation layer selected");
  if (spec.repetitions < 1) throw std::invalid_argument("repetitions must be >= 1");
  if (spec.shard_count < 1 || spec.shard_index < 0 || spec.shard_index >= spec.shard_count) {
    throw std::invalid_argument("shard " + std::to_string(spec.shard_index) + "/" +
                                std::to_string(spec.shard_count) + " is not K/N with 0 <= K < N");
  }
  if (spec.frontier_points == 1 || spec.frontier_points < 0 || spec.frontier_points > kMaxFrontierPoints) {
    throw std::invalid_argument("frontier: " + std::to_string(spec.frontier_points) + " points; use 0 (none) or 2 to " +
                                std::to_string(kMaxFrontierPoints) + " voltages from 0 to phi_max");
  }
  if (spec.frontier_points >= 2 && !spec.passive_reference) {
    throw std::invalid_argument("a frontier needs passive (0 V) as its first point");
  }
  if (spec.passive_reference &&
      std::find(spec.controllers.begin(), spec.controllers.end(), "passive") == spec.controllers.end()) {
    spec.controllers.insert(spec.controllers.begin(), "passive");
  }
  // right after passive, in voltage order
  auto at = std::find(spec.controllers.begin(), spec.controllers.end(), "passive");
  for (const std::string& label : FrontierLabels(spec.frontier_points, config.spec.damper.phi_max_v)) {
    if (std::find(spec.controllers.begin(), spec.controllers.end(), label) != spec.controllers.end()) continue;
    at = spec.controllers.insert(at + 1, label);
  }
  for (const auto& c : spec.controllers) config.MakeController(c);
  for (const auto& s : spec.scenarios) FindGenerator(config.Scenario(s).generator);
  return spec;
}

// calls f(scenario name, definition, repetition, group index) for each road instance of the
// spec in its shard: group i is in shard i % shard_count (whole passive-referenced groups)
template <class F>
void ForEachGroupInShard(const Config& config, const MatrixSpec& spec, F&& f) {
  int group_index = 0;
  for (const auto& scenario_name : spec.scenarios) {
    const ScenarioDef& def = config.Scenario(scenario_name);
    const int reps = IsRandom(def) ? spec.repetitions : 1;
    for (int rep = 0; rep < reps; ++rep, ++group_index) {
      if (group_index % spec.shard_count == spec.shard_index) f(scenario_name, def, rep, group_index);
    }
  }
}

std::size_t Count(const Config& config, const MatrixSpec& spec) {
  std::size_t groups = 0;
  ForEachGroupInShard(config, spec, [&](const std::string&, const ScenarioDef&, int, int) { ++groups; });
  return groups * spec.controllers.size() * spec.layers.size();
}

}  // namespace

std::size_t CountRuns(const Config& config, const MatrixSpec& spec) {
  const Config block_config = BlockConfig(config, spec);
  return Count(block_config, Checked(block_config, spec));
}

namespace {

// RunBlocks with each block's configuration given (`configs[i]` block i's); `independent`: the
// blocks share no run (the same run under another configuration is another run) and may run a
// scenario under different parameters, and runs of one scenario batch across blocks
std::vector<RunRecord> RunConfiguredBlocks(const Config& config, std::vector<MatrixSpec> blocks,
                                           const std::vector<Config>& configs, bool independent,
                                           const ProgressFn& progress, const RunControl& control) {
  int jobs = 1;
  // a scenario runs under one set of parameters in a job (independent blocks aside)
  std::map<std::string, std::size_t> scenario_block;
  for (std::size_t bi = 0; bi < blocks.size(); ++bi) {
    MatrixSpec& b = blocks[bi];
    b = Checked(configs[bi], std::move(b));
    jobs = std::max(jobs, b.jobs);
    if (independent) continue;
    for (const std::string& s : b.scenarios) {
      const auto [it, fresh] = scenario_block.try_emplace(s, bi);
      const MatrixSpec& other = blocks[it->second];
      if (!fresh && (other.preset != b.preset || other.parameters != b.parameters)) {
        throw std::invalid_argument("blocks " + std::to_string(it->second) + " and " + std::to_string(bi) +
                                    " run scenario '" + s +
                                    "' with different parameters; give one of them its own scenario name");
      }
    }
  }

  // a road instance (scenario, repetition): generated by the first run that needs it and
  // released after its last, so at most the roads of a batch per thread (up to 16) are in
  // memory at a time. Blocks share
  // one instance: its seed depends on the scenario and repetition alone.
  struct Road {
    const ScenarioDef* def = nullptr;
    std::uint64_t seed = 0;
    std::once_flag made;
    std::optional<scenarios::RoadProfile> profile;
    std::atomic<std::size_t> users{0};
  };
  std::map<std::pair<std::string, int>, Road> roads;
  const auto MakeRoadOnce = [](Road& road, const SimulationParams& sim) {
    std::call_once(road.made, [&] { road.profile = MakeRoad(*road.def, sim.duration_s, sim.dt_plant_s, road.seed); });
  };

  // the runs an interrupted job completed
  using DoneId = std::tuple<std::string, std::string, controllers::ActuationLayer, int, std::uint64_t>;
  std::map<DoneId, const RunRecord*> earlier;
  if (control.done != nullptr) {
    for (const RunRecord& r : *control.done) earlier[{r.scenario, r.controller, r.layer, r.repetition, r.seed}] = &r;
  }

  // every run of every block in a fixed slot, in block order and within a block by road
  // instance, layer and controller, so the result does not depend on the number of threads.
  // A run that an earlier block has (same controller, scenario, layer and repetition) has
  // the same inputs: it runs once, and the later block reads it (for its reductions) and
  // then drops it.
  struct Slot {
    Road* road = nullptr;
    const MatrixSpec* block = nullptr;
    const Config* config = nullptr;
    std::size_t same_as = SIZE_MAX;  // the earlier block's slot with the same run
  };
  std::vector<RunRecord> records;
  std::vector<Slot> slots;
  std::vector<std::size_t> to_run;
  using RunId = std::tuple<std::string, std::string, controllers::ActuationLayer, int>;
  std::map<RunId, std::size_t> first_slot;
  struct LayerRange {  // the runs of one block on one road instance under one layer
    std::size_t first, last;
  };
  std::vector<LayerRange> ranges;
  std::size_t kept = 0;
  for (std::size_t bi = 0; bi < blocks.size(); ++bi) {
    const MatrixSpec& spec = blocks[bi];
    const Config& block_config = configs[bi];
    ForEachGroupInShard(block_config, spec, [&](const std::string& scenario_name, const ScenarioDef& def, int rep,
                                          int group_index) {
      Road& road = roads[{scenario_name, rep}];
      road.def = &def;
      road.seed = config.RoadSeed(scenario_name, rep);
      for (const auto layer : spec.layers) {
        const std::size_t first = records.size();
        for (const auto& controller_name : spec.controllers) {
          RunRecord r;
          r.controller = controller_name;
          r.scenario = scenario_name;
          r.layer = layer;
          r.repetition = rep;
          r.block = static_cast<int>(bi);
          r.group = group_index;
          r.seed = road.seed;
          Slot slot{&road, &spec, &block_config};
          const auto [it, fresh] =
              independent ? std::pair{first_slot.end(), true}
                          : first_slot.try_emplace(RunId{controller_name, scenario_name, layer, rep}, records.size());
          if (!fresh) {
            slot.same_as = it->second;
          } else if (const auto k = earlier.find({scenario_name, controller_name, layer, rep, road.seed});
                     k != earlier.end()) {
            r = *k->second;
            r.block = static_cast<int>(bi);
            r.group = group_index;
            ++kept;
          } else {
            to_run.push_back(records.size());
            ++road.users;
          }
          records.push_back(std::move(r));
          slots.push_back(slot);
        }
        ranges.push_back({first, records.size()});
      }
    });
  }

  // run i's spec: its block's parameters under its layer, with its seeds
  auto spec_of = [&](std::size_t i) {
    return RunSpecFor(slots[i].config->spec, records[i].layer, config.seed, slots[i].road->seed);
  };
  // independent blocks: the runs of a road instance next to each other, block after block, so
  // that they share batches (a run's slot, and so the records' order, stays)
  if (independent) {
    std::stable_sort(to_run.begin(), to_run.end(), [&](std::size_t a, std::size_t b) {
      return std::pair(records[a].scenario, records[a].repetition) < std::pair(records[b].scenario, records[b].repetition);
    });
  }
  // the runs in batches: consecutive runs of one scenario whose specs may share a batch
  // (ShareBatch; one block's, or independent blocks') that SimulateBatch takes share one (each
  // run's result is the same in any batch), at most batch::kLanes and no more than spreads them
  // over `jobs` threads; every other run is a batch of one through Simulate
  using Batch = std::vector<std::size_t>;  // its runs; batched when lockstep[its first]
  // the runs that run in a child process each (RunControl::isolate), never batched; the runs of
  // Python laws, batched only with each other: a batch with one holds the GIL throughout, so a
  // C++ run beside it would wait for every other Python run of the job
  std::vector<bool> isolated(records.size(), false), python(records.size(), false);
  for (const std::size_t i : to_run) {
    const std::string& origin = controllers::FindController(ParseControllerLabel(records[i].controller).law).origin;
    python[i] = origin.starts_with("python ");
    isolated[i] = control.isolate == RunControl::Isolate::kAll ||
                  (control.isolate == RunControl::Isolate::kOutsideLaws && (origin.starts_with("plugin ") || python[i]));
  }
  std::vector<bool> lockstep(records.size(), false);
  std::size_t lockstep_runs = 0;
  for (const std::size_t i : to_run) {
    lockstep[i] = Batchable(spec_of(i)) && !isolated[i];
    lockstep_runs += lockstep[i] ? 1 : 0;
  }
  const std::size_t threads = static_cast<std::size_t>(std::max(jobs, 1));
  const std::size_t lanes = std::clamp<std::size_t>((lockstep_runs + threads - 1) / threads, 1, batch::kLanes);
  std::vector<Batch> batches;
  // the batch being filled, of C++ laws' runs [0] and of Python laws' runs [1]
  std::array<std::size_t, 2> open{SIZE_MAX, SIZE_MAX};
  for (const std::size_t i : to_run) {
    std::size_t& filling = open[python[i] ? 1 : 0];
    if (lockstep[i] && filling != SIZE_MAX && batches[filling].size() < lanes) {
      const std::size_t first = batches[filling][0];
      if (records[first].scenario == records[i].scenario &&
          (slots[first].config == slots[i].config || (independent && ShareBatch(spec_of(first), spec_of(i))))) {
        batches[filling].push_back(i);
        continue;
      }
    }
    batches.push_back({i});
    filling = lockstep[i] ? batches.size() - 1 : SIZE_MAX;
  }

  // a road read from a file (csv) is read before the first run: a broken file is refused
  // before anything is written, not when its runs come. Generated roads are made as their
  // first run starts.
  for (const std::size_t i : to_run) {
    if (slots[i].road->def->generator == "csv") MakeRoadOnce(*slots[i].road, slots[i].config->spec.sim);
  }

  std::mutex progress_mutex;
  std::size_t done = kept;
  const std::size_t total = kept + to_run.size();
  auto run_batch = [&](const Batch& b) {
    if (control.stop != nullptr && control.stop->load() != 0) {
      for (const std::size_t i : b) records[i].missing = true;
    } else {
      // the batch's runs share the time grid (ShareBatch): the roads are made on the first's
      const SimulationParams& sim = slots[b[0]].config->spec.sim;
      std::vector<RunSpec> specs;
      std::vector<std::unique_ptr<controllers::Controller>> laws;
      std::vector<BatchRun> runs;
      specs.reserve(b.size());
      for (const std::size_t i : b) {
        Road& road = *slots[i].road;
        MakeRoadOnce(road, sim);
        specs.push_back(spec_of(i));
        laws.push_back(slots[i].config->MakeController(records[i].controller));
        // the first repetition may be plotted (CollectRunPlots): it logs every signal, but for
        // a passive setting of a frontier (never plotted), so that memory does not grow with
        // the frontier's size
        double setting_v = 0.0;
        const bool plotted = records[i].repetition == 0 && (records[i].controller == "passive" ||
                                                            !PassiveVoltage(records[i].controller, &setting_v));
        const SeriesLog log = slots[i].block->keep_series || plotted ? SeriesLog::kAll : SeriesLog::kMetrics;
        runs.push_back({&specs.back(), laws.back().get(), &*road.profile, log});
      }
      const auto start = std::chrono::steady_clock::now();
      std::vector<RunOutput> outputs;
      // a run alone is as fast through Simulate (and bitwise the same)
      if (lockstep[b[0]] && runs.size() > 1) {
        outputs = SimulateBatch(runs, {}, control.stop);
      } else {
        outputs.push_back(isolated[b[0]] ? SimulateIsolated(specs[0], *laws[0], *runs[0].road, runs[0].log, control.stop,
                                                             records[b[0]].controller)
                                         : Simulate(specs[0], *laws[0], *runs[0].road, runs[0].log, control.stop));
      }
      const auto stop = std::chrono::steady_clock::now();
      for (std::size_t k = 0; k < b.size(); ++k) {
        RunRecord& r = records[b[k]];
        RunOutput& out = outputs[k];
        // interrupted mid-run: like a run that did not start
        if (out.stopped) {
          r.missing = true;
          continue;
        }
        r.Take(out, specs[k], slots[b[k]].config->analysis);
        // a batch's runs share its wall time
        r.wall_s = std::chrono::duration<double>(stop - start).count() / static_cast<double>(b.size());
        r.series = std::move(out.series);
        {
          const std::lock_guard<std::mutex> lock(progress_mutex);
          ++done;
          if (progress) progress(done, total, r);
        }
        if (!slots[b[k]].block->keep_series) r.series = Series{};
      }
    }
    for (const std::size_t i : b) {
      Road& road = *slots[i].road;
      if (--road.users == 0) road.profile.reset();
    }
  };
  ParallelFor(batches.size(), jobs, [&](std::size_t k) { run_batch(batches[k]); });

  // a later block's copy of a shared run (its series stay with the earlier block's record)
  for (std::size_t i = 0; i < records.size(); ++i) {
    if (slots[i].same_as == SIZE_MAX) continue;
    const RunRecord& source = records[slots[i].same_as];
    RunRecord& r = records[i];
    r.status = source.status;
    r.message = source.message;
    r.failure = source.failure;
    r.metrics = source.metrics;
    r.missing = source.missing;
  }
  // reductions against the passive run on the same road under the same layer (recomputed
  // for kept runs: the passive run may have been missing when they ran)
  for (const LayerRange& range : ranges) {
    Metrics passive;
    for (std::size_t i = range.first; i < range.last; ++i) {
      if (records[i].controller == "passive" && !records[i].missing) passive = records[i].metrics;
    }
    for (std::size_t i = range.first; i < range.last; ++i) AddReductions(records[i].metrics, passive);
  }
  std::vector<RunRecord> kept_records;
  kept_records.reserve(records.size());
  for (std::size_t i = 0; i < records.size(); ++i) {
    if (slots[i].same_as == SIZE_MAX) kept_records.push_back(std::move(records[i]));
  }
  return kept_records;
}

}  // namespace

std::vector<RunRecord> RunBlocks(const Config& config, std::vector<MatrixSpec> blocks, const ProgressFn& progress,
                                 const RunControl& control) {
  std::vector<Config> configs;
  configs.reserve(blocks.size());
  for (const MatrixSpec& b : blocks) configs.push_back(BlockConfig(config, b));
  return RunConfiguredBlocks(config, std::move(blocks), configs, false, progress, control);
}

std::vector<RunRecord> RunVariants(const std::vector<Config>& configs, const MatrixSpec& spec,
                                   const ProgressFn& progress, const RunControl& control) {
  if (configs.empty()) return {};
  // one road per (scenario, repetition) serves every configuration: they must agree on what makes it
  if (spec.HasOwnParameters()) throw std::invalid_argument("RunVariants: the matrix sets parameters of its own");
  for (const Config& c : configs) {
    const SimulationParams& a = c.spec.sim;
    const SimulationParams& b = configs.front().spec.sim;
    if (c.seed != configs.front().seed || a.duration_s != b.duration_s || a.dt_plant_s != b.dt_plant_s ||
        a.dt_ctrl_s != b.dt_ctrl_s) {
      throw std::invalid_argument("RunVariants: the configurations differ in their seed or time grid");
    }
  }
  return RunConfiguredBlocks(configs.front(), std::vector<MatrixSpec>(configs.size(), spec), configs, true, progress,
                             control);
}

std::vector<RunRecord> RunMatrix(const Config& config, MatrixSpec spec, const ProgressFn& progress,
                                 const RunControl& control) {
  return RunBlocks(config, {std::move(spec)}, progress, control);
}

}  // namespace seatbench::bench
