// Strict parameter files: every bad input names its JSON path and what is allowed.
#include <catch2/catch.hpp>

#include "bench/engine/config.hpp"

using seatbench::bench::Config;
using seatbench::bench::Json;
using seatbench::bench::ParseConfig;
using Catch::Matchers::Contains;

namespace {

std::string ConfigError(const Json& j) {
  try {
    ParseConfig(j);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("an empty parameter file gives the embedded defaults", "[config]") {
  const Config c = ParseConfig(Json::object());
  CHECK(c.spec.plant.m_s_kg == Config{}.spec.plant.m_s_kg);
  CHECK(c.spec.sim.dt_plant_s == 1e-4);
  CHECK(c.spec.damper.phi_max_v == 2.5);
}

TEST_CASE("overrides land in the right field", "[config]") {
  const Config c = ParseConfig(Json::parse(R"({"plant": {"m_s_kg": 95.5}, "seed": 7,
      "controllers": {"smc": {"epsilon_m_per_s2": 4.0}}, "scenarios": {"paper_road": {"intensity_q": 0.5}}})"));
  CHECK(c.spec.plant.m_s_kg == 95.5);
  CHECK(c.seed == 7);
  CHECK(c.MakeController("smc")->Params()["epsilon_m_per_s2"] == 4.0);
  CHECK(c.Scenario("paper_road").params["intensity_q"] == 0.5);
}

TEST_CASE("bad parameter files name the JSON path", "[config][bad-input]") {
  CHECK_THAT(ConfigError(Json::parse(R"({"plnt": {}})")), Contains("$.plnt") && Contains("unknown key"));
  CHECK_THAT(ConfigError(Json::parse(R"({"plant": {"m_s_kgg": 80}})")), Contains("$.plant.m_s_kgg"));
  CHECK_THAT(ConfigError(Json::parse(R"({"plant": {"m_s_kg": "heavy"}})")),
             Contains("$.plant.m_s_kg") && Contains("expected a number"));
  CHECK_THAT(ConfigError(Json::parse(R"({"plant": {"m_s_kg": -80}})")),
             Contains("$.plant.m_s_kg") && Contains("(0, inf)"));
  CHECK_THAT(ConfigError(Json::parse(R"({"damper": {"phi_max_v": 0}})")), Contains("$.damper.phi_max_v"));
  CHECK_THAT(ConfigError(Json::parse(R"({"controllers": {"smcc": {}}})")),
             Contains("$.controllers.smcc") && Contains("backstepping_smc"));
  CHECK_THAT(ConfigError(Json::parse(R"({"controllers": {"smc": {"c1": 3}}})")), Contains("$.controllers.smc.c1"));
  CHECK_THAT(ConfigError(Json::parse(R"({"scenarios": {"paper_road": {"speed_m_per_s": -1}}})")),
             Contains("$.scenarios.paper_road") && Contains("speed_m_per_s"));
  CHECK_THAT(ConfigError(Json::parse(R"({"actuation": {"layer": "hydraulic"}})")),
             Contains("$.actuation.layer") && Contains("ideal_active"));
  CHECK_THAT(ConfigError(Json::parse(R"({"seed": -3})")), Contains("$.seed"));
  CHECK_THAT(ConfigError(Json::parse(R"([1, 2])")), Contains("expected a JSON object"));
}

TEST_CASE("a plant step beyond RK4's stability limit is refused", "[config][bad-input]") {
  // the damper's pre-yield slope (c_po + f_y·λ2 ≈ 88 kN·s/m at 2.5 V) makes the stroke mode stiff
  const std::string e = ConfigError(Json::parse(R"({"simulation": {"dt_plant_s": 0.005, "dt_ctrl_s": 0.005}})"));
  CHECK_THAT(e, Contains("dt_plant_s") && Contains("stiffest mode"));
  CHECK(ConfigError(Json::parse(R"({"simulation": {"dt_plant_s": 5e-5}})")).empty());
}

TEST_CASE("controller and plant periods must nest", "[config][bad-input]") {
  CHECK_THAT(ConfigError(Json::parse(R"({"simulation": {"dt_ctrl_s": 0.00125, "dt_plant_s": 0.0001}})")),
             Contains("dt_ctrl_s") && Contains("whole multiple"));
  CHECK_THAT(ConfigError(Json::parse(R"({"simulation": {"duration_s": 1, "settle_s": 2}})")),
             Contains("settle_s"));
}

TEST_CASE("malformed JSON text names the source and position", "[config][bad-input]") {
  try {
    seatbench::bench::ParseJsonText("{\"plant\": {", "params.json");
    FAIL("no exception");
  } catch (const std::invalid_argument& e) {
    CHECK_THAT(e.what(), Contains("params.json") && Contains("byte"));
  }
}
