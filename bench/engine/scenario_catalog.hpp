#pragma once
// Named scenarios: a road generator with its parameters. Generators come from
// scenarios/; this table gives them names, JSON parameters and seeds.
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "plant/param_json.hpp"
#include "scenarios/road.hpp"

namespace seatbench::bench {

using plant::Json;

struct GeneratorEntry {
  std::string_view name;
  std::string_view description;
  bool random;  // seeded; repeated over seeds in a matrix
  // builds the road; `params` is read strictly, `path` names it in messages
  scenarios::RoadProfile (*make)(const Json& params, const std::string& path, double duration_s,
                                 double dt_s, std::uint64_t seed);
  Json (*describe)(const Json& params, const std::string& path);
};

std::span<const GeneratorEntry> Generators();
// throws listing the known generators
const GeneratorEntry& FindGenerator(std::string_view name);

// a named excitation: generator + parameter overrides
struct ScenarioDef {
  std::string name;
  std::string generator;
  Json params = Json::object();
  std::string description;
  // JSON path of `params` in the file that defined them, for messages (empty:
  // "$.scenarios.<name>", where a --params file holds them)
  std::string params_path;
};

// the built-in scenarios: hil_sine (docs/model.md §7.3), paper_road (docs/model.md §7.1), the ISO 7096
// seat-rig inputs em1 ... em9 (docs/model.md §12.3), the ISO 8608 roads iso_C_20, iso_D_20,
// iso_E_20, paper_hil (the HIL sine, for the hil layer), chirp and bump (their generators'
// defaults). Every one can be named in a matrix file; a file's own definition of the name
// replaces it.
std::vector<ScenarioDef> BuiltinScenarios();

// the road of one scenario instance (validates; throws std::invalid_argument)
scenarios::RoadProfile MakeRoad(const ScenarioDef& def, double duration_s, double dt_s,
                                std::uint64_t seed);

// resolved generator parameters with unit and provenance
Json DescribeScenario(const ScenarioDef& def);

bool IsRandom(const ScenarioDef& def);

// the longest scenario name: with a controller name (at most 64) it keeps a run's file
// names below the file system's 255 bytes
inline constexpr std::size_t kMaxScenarioName = 120;

// throws std::invalid_argument unless `name` can name a scenario, and so a run's files: 1 to
// kMaxScenarioName characters of A-Z a-z 0-9 _ . + -, a letter or digit first, no "__" (the
// separator of a run's file name, README "Output")
void CheckScenarioName(const std::string& name);

// the SEAT limit (%) a seat must meet on this input, where one is given (ISO 7096 EM6:
// 70 %, docs/model.md §12.3); none for other scenarios
std::optional<double> SeatLimitPct(const ScenarioDef& def);

}  // namespace seatbench::bench
