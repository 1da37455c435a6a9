#include "bench/matrix.hpp"

#include <algorithm>
#include <chrono>
#include <map>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <tuple>

#include "bench/parallel.hpp"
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

namespace {

// checks every name (throws before anything runs) and adds passive when missing (unless
// the spec opts out)
MatrixSpec Checked(const Config& config, MatrixSpec spec) {
  if (spec.controllers.empty()) throw std::invalid_argument("no controller selected");
  if (spec.scenarios.empty()) throw std::invalid_argument("no scenario selected");
  if (spec.layers.empty()) throw std::invalid_argument("no actuation layer selected");
  if (spec.repetitions < 1) throw std::invalid_argument("repetitions must be >= 1");
  if (spec.shard_count < 1 || spec.shard_index < 0 || spec.shard_index >= spec.shard_count) {
    throw std::invalid_argument("shard " + std::to_string(spec.shard_index) + "/" +
                                std::to_string(spec.shard_count) + " is not K/N with 0 <= K < N");
  }
  if (spec.passive_reference &&
      std::find(spec.controllers.begin(), spec.controllers.end(), "passive") == spec.controllers.end()) {
    spec.controllers.insert(spec.controllers.begin(), "passive");
  }
  for (const auto& c : spec.controllers) config.MakeController(c);
  for (const auto& s : spec.scenarios) FindGenerator(config.Scenario(s).generator);
  return spec;
}

std::size_t Count(const Config& config, const MatrixSpec& spec) {
  std::size_t groups = 0;
  std::size_t index = 0;
  for (const auto& s : spec.scenarios) {
    const int reps = IsRandom(config.Scenario(s)) ? spec.repetitions : 1;
    for (int rep = 0; rep < reps; ++rep, ++index) {
      if (index % static_cast<std::size_t>(spec.shard_count) == static_cast<std::size_t>(spec.shard_index)) ++groups;
    }
  }
  return groups * spec.controllers.size() * spec.layers.size();
}

}  // namespace

std::size_t CountRuns(const Config& config, const MatrixSpec& spec) {
  return Count(config, Checked(config, spec));
}

std::vector<RunRecord> RunMatrix(const Config& config, MatrixSpec spec,
                                 const ProgressFn& progress, const RunControl& control) {
  spec = Checked(config, std::move(spec));
  const SimulationParams& sim = config.spec.sim;
  const std::size_t total = Count(config, spec);

  // one work item per road instance (scenario, repetition); its runs fill a fixed range
  // of slots, so the result does not depend on the number of threads
  struct Group {
    std::string scenario;
    int repetition;
    std::size_t first;
    int index;  // in the whole block, before sharding
  };
  std::vector<Group> groups;
  const std::size_t per_group = spec.layers.size() * spec.controllers.size();
  int group_index = 0;
  for (const auto& scenario_name : spec.scenarios) {
    const int reps = IsRandom(config.Scenario(scenario_name)) ? spec.repetitions : 1;
    for (int rep = 0; rep < reps; ++rep, ++group_index) {
      if (group_index % spec.shard_count != spec.shard_index) continue;
      groups.push_back({scenario_name, rep, groups.size() * per_group, group_index});
    }
  }

  // the runs an interrupted job completed
  using RunId = std::tuple<std::string, std::string, controllers::ActuationLayer, int, std::uint64_t>;
  std::map<RunId, const RunRecord*> earlier;
  if (control.done != nullptr) {
    for (const RunRecord& r : *control.done) earlier[{r.scenario, r.controller, r.layer, r.repetition, r.seed}] = &r;
  }

  std::vector<RunRecord> records(total);
  std::mutex progress_mutex;
  std::size_t done = 0;
  auto run_group = [&](const Group& g) {
    const ScenarioDef& def = config.Scenario(g.scenario);
    const std::uint64_t seed =
        scenarios::DeriveSeed(config.seed, g.scenario, static_cast<std::uint64_t>(g.repetition));
    // generated for the first run that needs it
    std::optional<scenarios::RoadProfile> road;
    std::size_t slot = g.first;
    for (const auto layer : spec.layers) {
      RunSpec run_spec = config.spec;
      run_spec.actuation.layer = layer;
      // one physical bench damper for every run; sensor noise per road instance
      run_spec.hil_damper_seed = scenarios::DeriveSeed(config.seed, "hil_damper", 0);
      run_spec.sensor_seed = scenarios::DeriveSeed(seed, "force_sensor", 0);
      const std::size_t first = slot;
      for (const auto& controller_name : spec.controllers) {
        RunRecord& r = records[slot++];
        const auto kept = earlier.find({g.scenario, controller_name, layer, g.repetition, seed});
        if (kept != earlier.end()) r = *kept->second;
        r.controller = controller_name;
        r.scenario = g.scenario;
        r.layer = layer;
        r.repetition = g.repetition;
        r.group = g.index;
        r.seed = seed;
        if (kept != earlier.end()) continue;
        if (control.stop != nullptr && control.stop->load() != 0) {
          r.missing = true;
          continue;
        }
        if (!road) road = MakeRoad(def, sim.duration_s, sim.dt_plant_s, seed);
        auto controller = config.MakeController(controller_name);
        const auto start = std::chrono::steady_clock::now();
        RunOutput out = Simulate(run_spec, *controller, *road);
        const auto stop = std::chrono::steady_clock::now();
        r.status = out.status;
        r.message = out.message;
        r.failure = out.failure;
        r.metrics = ComputeRunMetrics(out, sim, run_spec.damper.phi_max_v, config.analysis);
        r.timing = out.timing;
        r.wall_s = std::chrono::duration<double>(stop - start).count();
        r.series = std::move(out.series);
        {
          const std::lock_guard<std::mutex> lock(progress_mutex);
          ++done;
          if (progress) progress(done, total, r);
        }
        if (!spec.keep_series) r.series = Series{};
      }
      // reductions against this layer's passive run on the same road (recomputed for
      // kept runs: the passive run may have been missing when they ran)
      Metrics passive;
      for (std::size_t i = first; i < slot; ++i) {
        if (records[i].controller == "passive" && !records[i].missing) passive = records[i].metrics;
      }
      for (std::size_t i = first; i < slot; ++i) AddReductions(records[i].metrics, passive);
    }
  };

  ParallelFor(groups.size(), spec.jobs, [&](std::size_t i) { run_group(groups[i]); });
  return records;
}

}  // namespace seatbench::bench
