#pragma once
// The resolved configuration of a seatbench job: embedded defaults (docs/model.md §10),
// optionally overridden by a JSON parameter file read strictly:
//   { "plant": {...}, "end_stops": {...}, "reference": {...}, "damper": {...},
//     "plant_damper": {"model": "bouc_wen", "params": {...}}, "actuation": {...}, "hil": {...},
//     "simulation": {...}, "controllers": { "<name>": {...} },
//     "scenarios": { "<name>": {...} }, "analysis": {...}, "seed": 1 }
#include <cstdint>
#include <map>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "bench/engine/metrics.hpp"
#include "bench/engine/scenario_catalog.hpp"
#include "bench/engine/simulation.hpp"
#include "controllers/controller.hpp"

namespace seatbench::bench {

// where a parameter's value comes from when it is not the embedded default: the label
// replaces the field's default provenance in results and `list`, and `source` says who set it
// ("params file foo.json", "preset paper_calibrated", "command line --duration")
struct ParamOrigin {
  plant::Provenance provenance = plant::Provenance::kAssumed;
  std::string source;
};

// A controller label names a registry law; "passive@<voltage>V": the passive law held at
// that voltage (a point of the passive trade-off frontier, docs/model.md §12.4), e.g. passive@1.25V;
// or "<law>@tuned": the law at the gains of the parameters' `tuned` section (written by
// `seatbench tune`, docs/model.md §12.7), beside the law at its own gains.
struct ControllerLabel {
  std::string law;              // the registry name
  Json params = Json::object();  // parameters the label itself sets
  bool tuned = false;            // "<law>@tuned"
};
inline constexpr std::string_view kTunedSuffix = "@tuned";
// the labels that have a "<law>@tuned" twin among `labels` (the headline and the figures show
// such a law once, tuned; tables.md has both)
std::vector<std::string> UntunedTwins(const std::vector<std::string>& labels);
// throws std::invalid_argument naming the label when it is malformed (the law itself is
// checked when the controller is made)
ControllerLabel ParseControllerLabel(std::string_view label);
// "passive@<voltage>V" with the voltage in the shortest form that reads back exactly
std::string PassiveLabel(double voltage_v);

struct Config {
  RunSpec spec;
  std::map<std::string, Json> controller_params;  // per controller, validated overrides
  std::map<std::string, Json> tuned_params;       // per controller, the gains of "<law>@tuned"
  std::vector<ScenarioDef> scenarios = BuiltinScenarios();
  AnalysisParams analysis;  // PSD segment, reported bands, chattering cut-off
  std::uint64_t seed = 1;
  // the fields set over the defaults, keyed by their path in the parameters block
  // ("plant.m_s_kg", "controllers.smc.c1_per_s2", "scenarios.paper_road.intensity_q")
  std::map<std::string, ParamOrigin> origins;

  // the scenario of that name; throws listing the known ones
  const ScenarioDef& Scenario(std::string_view name) const;
  // the JSON overrides of one controller label (an empty object when there are none): the
  // law's overrides, then what the label sets (passive@1.25V: voltage_v 1.25; smc@tuned: the
  // tuned gains, or std::invalid_argument when the parameters hold none for smc)
  Json ControllerParams(std::string_view label) const;
  // the controller of that label built with its overrides; throws listing the known ones
  std::unique_ptr<controllers::Controller> MakeController(std::string_view label) const;
  // the road seed of a scenario instance (repetition `rep` of a matrix with this base seed)
  std::uint64_t RoadSeed(std::string_view scenario, int rep) const;
};

// a run's spec: `spec` under `layer` on the road instance seeded `road_seed`, with one physical
// bench damper for every run of a job (seeded by its base seed) and the bench's sensor noise
// per road instance
RunSpec RunSpecFor(const RunSpec& spec, controllers::ActuationLayer layer, std::uint64_t base_seed,
                   std::uint64_t road_seed);

// strict: unknown keys, wrong types and out-of-range values throw std::invalid_argument
// naming the JSON path ("$.plant.m_s_kg: ..."; `root` is the path of `j`); every field `j`
// sets is recorded in `origins` with `origin` (the base seed is a job setting, not a parameter)
Config ParseConfig(const Json& j, Config base = {},
                   const ParamOrigin& origin = {plant::Provenance::kAssumed, "parameter JSON"},
                   const std::string& root = "$");

// reads and parses a file over `base` (origin: Assumed, "params file <path>"); messages
// name the file (and the parse position)
Config LoadConfigFile(const std::string& path, Config base = {});

// what LoadConfigFile throws for a preset file ("preset", "parameters") given as a parameter
// file: `path` is that file (the command line names its option for presets)
struct PresetGivenAsParameters : std::invalid_argument {
  PresetGivenAsParameters(const std::string& message, std::string file)
      : std::invalid_argument(message), path(std::move(file)) {}
  std::string path;
};

// the paths ("plant.m_s_kg") of the fields a parameter JSON sets (sorted)
std::vector<std::string> ParameterPaths(const Json& j);

// the JSON document of a file; messages name the file (and the parse position)
Json ReadJsonFile(const std::string& path);

// the text of a file (a regular file of bounded size: io::ReadInputFile); throws naming it
// when it cannot be read
std::string ReadTextFile(const std::string& path);

// parses JSON text; a syntax error names `source` and the byte position
Json ParseJsonText(const std::string& text, const std::string& source);

// every resolved parameter with unit and provenance, for results files and `list`; a field
// in `origins` carries that provenance and a "source" key
Json DescribeConfig(const Config& config, const std::vector<std::string>& controllers,
                    const std::vector<std::string>& scenarios);

// one run of a scenario on its own (the real-time loop, the plant server, benchmarks): the
// spec under `layer` and the road of repetition `rep`, seeded as in a matrix with the config's
// base seed; throws std::invalid_argument for an unknown scenario or a spec that is not one
struct ScenarioRun {
  RunSpec spec;
  scenarios::RoadProfile road;
  std::uint64_t road_seed = 0;
  // FNV-1a of the resolved parameters (no controller), the scenario, layer and road seed: two
  // processes that print the same fingerprint simulate the same plant
  std::uint64_t fingerprint = 0;
};
ScenarioRun MakeScenarioRun(const Config& config, const std::string& scenario, controllers::ActuationLayer layer,
                            int rep = 0);

}  // namespace seatbench::bench
