// The scenario catalog: generator table and built-in scenarios.
#include "bench/engine/scenario_catalog.hpp"

#include <catch2/catch.hpp>
#include <string>
#include <vector>

#include "bench/engine/config.hpp"
#include "scenarios/iso7096.hpp"

namespace seatbench::bench {
namespace {

using Catch::Matchers::Contains;

TEST_CASE("the built-in scenarios keep the paper's first, then em1 ... em9, then the others", "[scenario_catalog]") {
  const std::vector<ScenarioDef> builtin = BuiltinScenarios();
  REQUIRE(builtin.size() == 17);
  CHECK(builtin[0].name == "hil_sine");
  CHECK(builtin[1].name == "paper_road");
  for (std::size_t i = 1; i <= 9; ++i) {
    const ScenarioDef& def = builtin[i + 1];
    CHECK(def.name == "em" + std::to_string(i));
    CHECK(def.generator == "iso7096");
    CHECK(def.params["em_class"] == "EM" + std::to_string(i));
    CHECK(IsRandom(def));
  }
  std::vector<std::string> others;
  for (std::size_t i = 11; i < builtin.size(); ++i) {
    others.push_back(builtin[i].name);
    CHECK_NOTHROW(DescribeScenario(builtin[i]));  // valid parameters
  }
  CHECK(others == std::vector<std::string>{"iso_C_20", "iso_D_20", "iso_E_20", "paper_hil", "chirp", "bump"});
}

TEST_CASE("an em scenario is a platform input of its class", "[scenario_catalog]") {
  const Config config = ParseConfig(Json::parse(R"({"scenarios": {"em6": {"rms_scale": 0.5}}})"));
  const ScenarioDef& def = config.Scenario("em6");
  const scenarios::RoadProfile road = MakeRoad(def, 2.0, 1e-4, 3);
  CHECK(road.base == plant::Base::kPlatform);
  CHECK(road.z0_m.size() == 20001);
  const Json described = DescribeScenario(def);
  CHECK(described.dump().find("EM6") != std::string::npos);
  const scenarios::RoadProfile direct =
      scenarios::GenerateIso7096Platform({scenarios::EmClass::kEm6, 0.5}, 2.0, 1e-4, 3);
  CHECK(road.z0_m == direct.z0_m);
}

TEST_CASE("a bad em_class names its JSON path", "[scenario_catalog][bad-input]") {
  CHECK_THROWS_WITH(ParseConfig(Json::parse(R"({"scenarios": {"em1": {"em_class": "EM10"}}})")),
                    Contains("$.scenarios.em1.em_class") && Contains("EM9"));
}

}  // namespace
}  // namespace seatbench::bench
