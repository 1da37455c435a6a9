#include "bench/matrix.hpp"

#include <algorithm>
#include <chrono>
#include <stdexcept>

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

std::vector<RunRecord> RunMatrix(const Config& config, MatrixSpec spec,
                                 const ProgressFn& progress) {
  if (spec.controllers.empty()) throw std::invalid_argument("no controller selected");
  if (spec.scenarios.empty()) throw std::invalid_argument("no scenario selected");
  if (spec.layers.empty()) throw std::invalid_argument("no actuation layer selected");
  if (spec.repetitions < 1) throw std::invalid_argument("repetitions must be >= 1");
  if (std::find(spec.controllers.begin(), spec.controllers.end(), "passive") ==
      spec.controllers.end()) {
    spec.controllers.insert(spec.controllers.begin(), "passive");
  }
  // fail on a bad name before running anything
  for (const auto& c : spec.controllers) config.MakeController(c);
  for (const auto& s : spec.scenarios) FindGenerator(config.Scenario(s).generator);

  const SimulationParams& sim = config.spec.sim;
  std::size_t total = 0;
  for (const auto& s : spec.scenarios) {
    const int reps = IsRandom(config.Scenario(s)) ? spec.repetitions : 1;
    total += static_cast<std::size_t>(reps) * spec.controllers.size() * spec.layers.size();
  }

  std::vector<RunRecord> records;
  records.reserve(total);
  for (const auto& scenario_name : spec.scenarios) {
    const ScenarioDef& def = config.Scenario(scenario_name);
    const int reps = IsRandom(def) ? spec.repetitions : 1;
    for (int rep = 0; rep < reps; ++rep) {
      const std::uint64_t seed =
          scenarios::DeriveSeed(config.seed, scenario_name, static_cast<std::uint64_t>(rep));
      const scenarios::RoadProfile road = MakeRoad(def, sim.duration_s, sim.dt_plant_s, seed);
      for (const auto layer : spec.layers) {
        RunSpec run_spec = config.spec;
        run_spec.actuation.layer = layer;
        const std::size_t first = records.size();
        for (const auto& controller_name : spec.controllers) {
          auto controller = config.MakeController(controller_name);
          const auto start = std::chrono::steady_clock::now();
          RunOutput out = Simulate(run_spec, *controller, road);
          const auto stop = std::chrono::steady_clock::now();
          RunRecord r;
          r.controller = controller_name;
          r.scenario = scenario_name;
          r.layer = layer;
          r.repetition = rep;
          r.seed = seed;
          r.status = out.status;
          r.message = out.message;
          r.metrics = ComputeRunMetrics(out, sim, run_spec.damper.phi_max_v, config.analysis);
          r.wall_s = std::chrono::duration<double>(stop - start).count();
          r.series = std::move(out.series);
          records.push_back(std::move(r));
          if (progress) progress(records.size(), total, records.back());
          if (!spec.keep_series) records.back().series = Series{};
        }
        // reductions against this group's passive run
        const Metrics* passive = nullptr;
        for (std::size_t i = first; i < records.size(); ++i) {
          if (records[i].controller == "passive") passive = &records[i].metrics;
        }
        const Metrics passive_copy = *passive;
        for (std::size_t i = first; i < records.size(); ++i) {
          AddReductions(records[i].metrics, passive_copy);
        }
      }
    }
  }
  return records;
}

}  // namespace seatbench::bench
