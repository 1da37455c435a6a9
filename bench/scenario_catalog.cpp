#include "bench/scenario_catalog.hpp"

#include <array>
#include <stdexcept>

namespace seatbench::bench {

namespace {

using controllers::ReadParams;

scenarios::RoadProfile PaperOu(const Json& j, const std::string& path, double duration_s,
                               double dt_s, std::uint64_t seed) {
  return scenarios::GeneratePaperRoad(ReadParams<scenarios::PaperRoadParams>(j, path), duration_s,
                                      dt_s, seed);
}

scenarios::RoadProfile Sine(const Json& j, const std::string& path, double duration_s,
                            double dt_s, std::uint64_t) {
  return scenarios::GenerateSineRoad(ReadParams<scenarios::SineRoadParams>(j, path), duration_s,
                                     dt_s);
}

template <class P>
Json Describe(const Json& j, const std::string& path) {
  return controllers::WriteParamsWithProvenance(ReadParams<P>(j, path));
}

// alphabetical
const std::array kGenerators{
    GeneratorEntry{"paper_ou", "the paper's filtered white noise road, exact OU steps (SPEC 7.1)",
                   true, PaperOu, Describe<scenarios::PaperRoadParams>},
    GeneratorEntry{"sine", "z0 = A sin(2 pi f t)", false, Sine, Describe<scenarios::SineRoadParams>},
};

}  // namespace

std::span<const GeneratorEntry> Generators() { return kGenerators; }

const GeneratorEntry& FindGenerator(std::string_view name) {
  std::string known;
  for (const auto& g : kGenerators) {
    if (g.name == name) return g;
    known += (known.empty() ? "" : ", ") + std::string(g.name);
  }
  throw std::invalid_argument("unknown road generator '" + std::string(name) +
                              "'; known generators: " + known);
}

std::vector<ScenarioDef> BuiltinScenarios() {
  return {
      ScenarioDef{"hil_sine", "sine", Json::object(),
                  "the HIL bench input 0.03 sin(4 pi t) m as a plain road (Paper)"},
      ScenarioDef{"paper_road", "paper_ou", Json::object(),
                  "random road, G_q 3.2e-5 m^3, 20 m/s, q = 1 (Paper)"},
  };
}

scenarios::RoadProfile MakeRoad(const ScenarioDef& def, double duration_s, double dt_s,
                                std::uint64_t seed) {
  return FindGenerator(def.generator)
      .make(def.params, "$.scenarios." + def.name, duration_s, dt_s, seed);
}

Json DescribeScenario(const ScenarioDef& def) {
  return FindGenerator(def.generator).describe(def.params, "$.scenarios." + def.name);
}

bool IsRandom(const ScenarioDef& def) { return FindGenerator(def.generator).random; }

}  // namespace seatbench::bench
