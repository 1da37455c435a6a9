// Scenario matrix files: the embedded default, sweeps, filters, and strict errors.
#include <bit>
#include <catch2/catch.hpp>
#include <cstdint>
#include <set>

#include "bench/studies/matrix_file.hpp"

using namespace seatbench::bench;
using Catch::Matchers::Contains;

namespace {

std::string ErrorOf(const std::string& text) {
  Config config;
  try {
    ParseMatrix(Json::parse(text), "m.json", config);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

// the same keys and bit patterns (a NaN metric, e.g. a voltage under an ideal layer, equals itself)
bool SameBits(const Metrics& a, const Metrics& b) {
  if (a.size() != b.size()) return false;
  for (auto i = a.begin(), j = b.begin(); i != a.end(); ++i, ++j) {
    if (i->first != j->first || std::bit_cast<std::uint64_t>(i->second) != std::bit_cast<std::uint64_t>(j->second)) return false;
  }
  return true;
}

}  // namespace

TEST_CASE("the default matrix: the paper's configuration, its HIL bench, and the realistic seat", "[matrix-file]") {
  Config config;
  const MatrixDefinition m = DefaultMatrixDefinition(config);
  REQUIRE(m.blocks.size() == 3);
  CHECK(m.block_names == std::vector<std::string>{"paper", "paper_hil", "seat"});
  // the paper's five laws and the seven baselines on the paper's damper, no travel limit
  const MatrixSpec& paper = m.blocks[0];
  CHECK(paper.controllers.size() == 12);
  CHECK(paper.scenarios == std::vector<std::string>{"paper_road", "hil_sine"});
  CHECK(paper.repetitions == 3);
  CHECK_FALSE(paper.HasOwnParameters());
  CHECK(paper.frontier_points == 0);
  CHECK(CountRuns(config, paper) == std::size_t{12} * (3 + 1));
  CHECK(m.blocks[1].layers == std::vector{seatbench::controllers::ActuationLayer::kHil});
  // the realistic seat: its own preset (end stops, Bouc-Wen plant damper), ISO 7096 and ISO 8608
  // inputs, 5 seeds, the frontier of 11 passive voltages
  const MatrixSpec& seat = m.blocks[2];
  CHECK(seat.preset == "seat");
  CHECK(seat.frontier_points == 11);
  CHECK(seat.repetitions == 5);
  // the paper block's laws, and beside each with gains its tuned twin (the preset's tuned section)
  std::vector<std::string> laws;
  for (const std::string& c : seat.controllers) {
    const ControllerLabel label = ParseControllerLabel(c);
    if (!label.tuned) {
      laws.push_back(c);
      continue;
    }
    CHECK(c == laws.back() + "@tuned");
    CHECK_NOTHROW(BlockConfig(config, seat).MakeController(c));
  }
  CHECK(laws == paper.controllers);
  CHECK(seat.controllers.size() == 12 + 10);  // passive and skyhook_backstepping have no tuned twin
  CHECK(seat.scenarios ==
        std::vector<std::string>{"em1", "em3", "em5", "em6", "em8", "iso_C_20", "iso_D_20", "iso_E_20"});
  const Config seat_config = BlockConfig(config, seat);
  CHECK(seat_config.spec.end_stops.enabled);
  // the seat of Feng et al. 2025: 60 kg, its damper (plant = model) behind the command lag
  CHECK(seat_config.spec.plant.m_s_kg == 60.0);
  CHECK(seat_config.spec.damper.eta_per_s > 0.0);
  CHECK_FALSE(config.spec.end_stops.enabled);
  CHECK(config.Scenario("iso_C_20").params.at("iso_class") == "C");
  // 12 laws, 10 tuned twins and 10 passive voltages beyond 0 V, on 8 random inputs × 5 seeds
  CHECK(CountRuns(config, seat) == std::size_t{32} * 8 * 5);
  CHECK(config.spec.sim.duration_s == 50.0);
}

TEST_CASE("a run two blocks share is kept once, and progress counts it once", "[matrix-file]") {
  Config config;
  const MatrixDefinition m = ParseMatrix(Json::parse(R"({
      "duration_s": 2, "repetitions": 1,
      "blocks": [{"controllers": ["smc"], "scenarios": ["hil_sine", "paper_road"], "layers": ["mr"]},
                 {"controllers": ["skyhook_onoff"], "scenarios": ["hil_sine"], "layers": ["mr"]}]})"),
                                         "m.json", config);
  std::size_t calls = 0, last_done = 0, last_total = 0;
  const auto runs = RunMatrixDefinition(config, m, false, 1, [&](std::size_t done, std::size_t total, const RunRecord&) {
    ++calls;
    last_done = done;
    last_total = total;
  });
  // block 0: passive and smc on two roads; block 1 adds skyhook_onoff, its passive is block 0's
  REQUIRE(runs.size() == 5);
  CHECK(calls == 5);
  CHECK(last_done == 5);
  CHECK(last_total == 5);
  int passive_hil = 0;
  for (const auto& r : runs) passive_hil += r.controller == "passive" && r.scenario == "hil_sine";
  CHECK(passive_hil == 1);
  // the block-1 run still has its reductions against the shared passive run
  for (const auto& r : runs) {
    if (r.controller == "skyhook_onoff") CHECK(r.metrics.count("seat_accel_rms_m_per_s2_reduction_pct") == 1);
  }
}

TEST_CASE("blocks run as one pool: any --jobs gives the same records, a shared run equals its own", "[matrix-file][determinism]") {
  Config config;
  const MatrixDefinition m = ParseMatrix(Json::parse(R"({
      "duration_s": 2, "repetitions": 2,
      "blocks": [{"controllers": ["smc", "skyhook_backstepping"], "scenarios": ["paper_road", "hil_sine"], "layers": ["mr", "ideal_semiactive"]},
                 {"controllers": ["groundhook"], "scenarios": ["paper_road"], "layers": ["mr"]}]})"),
                                         "m.json", config);
  std::vector<std::size_t> done_seen;
  std::set<std::size_t> totals;
  const auto serial = RunMatrixDefinition(config, m, false, 1);
  const auto parallel = RunMatrixDefinition(config, m, false, 2, [&](std::size_t done, std::size_t total, const RunRecord&) {
    done_seen.push_back(done);
    totals.insert(total);
  });
  // block 0: 3 controllers x (2 paper_road seeds + 1 hil_sine) x 2 layers; block 1 adds groundhook on 2 roads
  REQUIRE(serial.size() == 3 * 3 * 2 + 2);
  REQUIRE(parallel.size() == serial.size());
  for (std::size_t i = 0; i < serial.size(); ++i) {
    INFO(i << ": " << serial[i].controller << " on " << serial[i].scenario);
    CHECK(parallel[i].controller == serial[i].controller);
    CHECK(parallel[i].scenario == serial[i].scenario);
    CHECK(parallel[i].layer == serial[i].layer);
    CHECK(parallel[i].repetition == serial[i].repetition);
    CHECK(parallel[i].block == serial[i].block);
    CHECK(SameBits(parallel[i].metrics, serial[i].metrics));
  }
  // progress: one count over both blocks, in order, with one total
  REQUIRE(done_seen.size() == serial.size());
  for (std::size_t i = 0; i < done_seen.size(); ++i) CHECK(done_seen[i] == i + 1);
  CHECK(totals == std::set<std::size_t>{serial.size()});
  // block 1 run alone (its own passive run) gives groundhook the same metrics and reductions
  MatrixDefinition alone = m;
  alone.blocks.erase(alone.blocks.begin());
  alone.block_names.erase(alone.block_names.begin());
  const auto own = RunMatrixDefinition(config, alone, false, 1);
  std::size_t compared = 0;
  for (const auto& r : own) {
    if (r.controller != "groundhook") continue;
    for (const auto& s : serial) {
      if (s.controller == r.controller && s.repetition == r.repetition) {
        CHECK(SameBits(s.metrics, r.metrics));
        CHECK(s.block == 1);
        ++compared;
      }
    }
  }
  CHECK(compared == 2);
}

TEST_CASE("filters keep the named controllers and scenarios", "[matrix-file]") {
  Config config;
  MatrixDefinition m = DefaultMatrixDefinition(config);
  FilterMatrix(m, {"backstepping_smc"}, {"paper_road", "paper_hil"}, std::nullopt, 1);
  REQUIRE(m.blocks.size() == 2);
  CHECK(m.blocks[0].scenarios == std::vector<std::string>{"paper_road"});
  CHECK(m.blocks[0].controllers == std::vector<std::string>{"backstepping_smc"});
  CHECK(m.blocks[0].repetitions == 1);
  Config c2;
  MatrixDefinition m2 = DefaultMatrixDefinition(c2);
  CHECK_THROWS_WITH(FilterMatrix(m2, {}, {"moon"}, std::nullopt, std::nullopt),
                    Contains("moon") && Contains("iso_C_20"));
}

TEST_CASE("a single-block matrix file runs and counts", "[matrix-file]") {
  Config config;
  const MatrixDefinition m = ParseMatrix(Json::parse(R"({
      "duration_s": 3, "controllers": ["passive", "smc"], "scenarios": ["hil_sine"], "layers": ["mr", "hil"]})"),
                                         "m.json", config);
  const auto runs = RunMatrixDefinition(config, m, false);
  CHECK(runs.size() == 4);
  CHECK(config.spec.sim.duration_s == 3.0);
}

TEST_CASE("bad matrix files name the file and the JSON path", "[matrix-file][bad-input]") {
  CHECK_THAT(ErrorOf(R"({"controlers": ["smc"]})"), Contains("m.json") && Contains("$.controlers"));
  CHECK_THAT(ErrorOf(R"({"controllers": "smc", "scenarios": ["paper_road"], "layers": ["mr"]})"),
             Contains("$.controllers") && Contains("array"));
  CHECK_THAT(ErrorOf(R"({"controllers": [], "scenarios": ["paper_road"], "layers": ["mr"]})"),
             Contains("$.controllers") && Contains("non-empty"));
  CHECK_THAT(ErrorOf(R"({"controllers": ["smc"], "scenarios": ["paper_road"], "layers": ["warp"]})"),
             Contains("$.layers[0]") && Contains("warp"));
  CHECK_THAT(ErrorOf(R"({"controllers": ["smcx"], "scenarios": ["paper_road"], "layers": ["mr"]})"),
             Contains("$.controllers[0]") && Contains("smcx"));
  CHECK_THAT(ErrorOf(R"({"scenarios": {"r": {"generator": "fractal"}},
                         "blocks": [{"controllers": ["smc"], "scenarios": ["r"], "layers": ["mr"]}]})"),
             Contains("$.scenarios.r.generator") && Contains("fractal") && Contains("iso_filtered"));
  CHECK_THAT(ErrorOf(R"({"scenarios": {"r": {"generator": "iso_filtered", "sweep": {"speed_m_per_s": []}}},
                         "blocks": [{"controllers": ["smc"], "scenarios": ["r"], "layers": ["mr"]}]})"),
             Contains("$.scenarios.r.sweep.speed_m_per_s") && Contains("non-empty"));
  // an error on a swept value names the sweep entry, not `params`
  CHECK_THAT(ErrorOf(R"({"scenarios": {"r": {"generator": "iso_filtered", "params": {"iso_class": "C"},
                                             "sweep": {"speed_m_per_s": [10, -5]}}},
                         "blocks": [{"controllers": ["smc"], "scenarios": ["r"], "layers": ["mr"]}]})"),
             Contains("$.scenarios.r.sweep.speed_m_per_s[1]:") && Contains("-5") && !Contains("params"));
  CHECK_THAT(ErrorOf(R"({"scenarios": {"r": {"generator": "iso_filtered",
                                             "sweep": {"iso_class": ["C", 4]}}},
                         "blocks": [{"controllers": ["smc"], "scenarios": ["r"], "layers": ["mr"]}]})"),
             Contains("$.scenarios.r.sweep.iso_class[1]:") && Contains("A, B"));
  CHECK_THAT(ErrorOf(R"({"scenarios": {"r": {"generator": "iso_filtered", "params": {"iso_class": "Z"}}},
                         "blocks": [{"controllers": ["smc"], "scenarios": ["r"], "layers": ["mr"]}]})"),
             Contains("iso_class") && Contains("A, B"));
  CHECK_THAT(ErrorOf(R"({"duration_s": "long", "controllers": ["smc"], "scenarios": ["paper_road"], "layers": ["mr"]})"),
             Contains("$.duration_s"));
  CHECK_THAT(ErrorOf(R"({"blocks": []})"), Contains("$.blocks"));
  CHECK_THAT(ErrorOf(R"({"controllers": ["smc"], "scenarios": ["paper_road"], "layers": ["mr"], "repetitions": 0})"),
             Contains("$.repetitions"));
}

TEST_CASE("a block with its own parameters and a passive frontier", "[matrix-file][frontier]") {
  Config config;
  const MatrixDefinition m = ParseMatrix(Json::parse(R"({
    "duration_s": 2, "settle_s": 0.5,
    "scenarios": {"stops_sine": {"generator": "sine"}},
    "blocks": [
      {"name": "paper", "controllers": ["passive", "smc"], "scenarios": ["hil_sine"], "layers": ["mr"]},
      {"name": "stops", "frontier": 3, "parameters": {"end_stops": {"enabled": true, "free_stroke_m": 0.001}},
       "controllers": ["passive", "skyhook_continuous"], "scenarios": ["stops_sine"], "layers": ["mr"]}]})"),
                                         "m.json", config);
  REQUIRE(m.blocks.size() == 2);
  CHECK(m.blocks[1].frontier_points == 3);
  CHECK(m.blocks[1].HasOwnParameters());
  CHECK_FALSE(m.blocks[0].HasOwnParameters());
  // the job's configuration is untouched; the block's has the stops
  CHECK_FALSE(config.spec.end_stops.enabled);
  CHECK(BlockConfig(config, m.blocks[1]).spec.end_stops.enabled);
  const auto records = RunMatrixDefinition(config, m, false);
  std::vector<std::string> stops_controllers;
  for (const RunRecord& r : records) {
    const bool stops = r.metrics.contains("end_stop_impact_count");
    CHECK(stops == (r.scenario == "stops_sine"));
    if (r.scenario == "stops_sine") stops_controllers.push_back(r.controller);
  }
  // passive, its two other voltages right after it (φ_max = 2.5 V), then the law
  CHECK(stops_controllers == std::vector<std::string>{"passive", "passive@1.25V", "passive@2.5V", "skyhook_continuous"});
}

TEST_CASE("block parameters, presets and frontiers are checked with their path", "[matrix-file][frontier]") {
  const std::string head = R"({"duration_s": 2, "blocks": [{"controllers": ["passive"], "scenarios": ["hil_sine"], "layers": ["mr"], )";
  CHECK_THAT(ErrorOf(head + R"("preset": "nonesuch"}]})"), Contains("$.blocks[0]") && Contains("nonesuch"));
  CHECK_THAT(ErrorOf(head + R"("parameters": {"plant": {"m_s_kg": -1}}}]})"),
             Contains("$.blocks[0]") && Contains("m_s_kg"));
  CHECK_THAT(ErrorOf(head + R"("parameters": {"plantt": {}}}]})"), Contains("plantt"));
  // 0 is no frontier; 1 and beyond the top are refused with what is allowed
  CHECK(ErrorOf(head + R"("frontier": 0}]})").empty());
  for (const char* bad : {"1", "202", "-1", "2.5"}) {
    INFO("frontier " << bad);
    CHECK_THAT(ErrorOf(head + R"("frontier": )" + bad + "}]}"),
               Contains("$.blocks[0].frontier") && Contains("0 (no frontier) or an integer in [2, 201]"));
  }
  CHECK_THAT(ErrorOf(R"({"blocks": [{"controllers": ["passive@xV"], "scenarios": ["hil_sine"], "layers": ["mr"]}]})"),
             Contains("$.blocks[0].controllers[0]") && Contains("passive@xV"));
  // a frontier of one point, and one scenario under two parameter sets, are refused before any run
  Config config;
  MatrixSpec one;
  one.controllers = {"passive"};
  one.scenarios = {"hil_sine"};
  one.layers = {seatbench::controllers::ActuationLayer::kMr};
  one.frontier_points = 1;
  CHECK_THROWS_WITH(CountRuns(config, one), Contains("frontier"));
  MatrixSpec a = one, b = one;
  a.frontier_points = b.frontier_points = 0;
  b.parameters = Json{{"end_stops", {{"enabled", true}}}};
  config.spec.sim.duration_s = 2.0;
  CHECK_THROWS_WITH(RunBlocks(config, {a, b}), Contains("hil_sine") && Contains("different parameters"));
}

TEST_CASE("a matrix file names any built-in scenario, and its own definition of a name replaces the built-in",
          "[matrix-file]") {
  Config config;
  const MatrixDefinition m = ParseMatrix(Json::parse(R"({"name": "builtins", "blocks": [
      {"controllers": ["passive", "smc"], "layers": ["mr"],
       "scenarios": ["paper_road", "hil_sine", "paper_hil", "iso_C_20", "iso_D_20", "iso_E_20", "chirp", "bump",
                     "em1", "em9"]}]})"),
                                         "m.json", config);
  CHECK(CountRuns(config, m.blocks[0]) == std::size_t{2} * 10);
  CHECK(config.Scenario("iso_D_20").params == Json{{"iso_class", "D"}, {"speed_m_per_s", 20}});
  CHECK(config.Scenario("chirp").generator == "chirp");
  // the file's iso_D_20 (another speed) replaces the built-in; a name twice in the file is an error
  Config own;
  ParseMatrix(Json::parse(R"({"scenarios": {"iso_D_20": {"generator": "iso_filtered",
                                                        "params": {"iso_class": "D", "speed_m_per_s": 10}}},
                              "blocks": [{"controllers": ["passive"], "scenarios": ["iso_D_20"], "layers": ["mr"]}]})"),
              "m.json", own);
  CHECK(own.Scenario("iso_D_20").params["speed_m_per_s"] == 10);
  CHECK(std::count_if(own.scenarios.begin(), own.scenarios.end(),
                      [](const ScenarioDef& d) { return d.name == "iso_D_20"; }) == 1);
  CHECK_THAT(ErrorOf(R"({"scenarios": {"iso": {"generator": "iso_filtered", "sweep": {"iso_class": ["D"],
                                                "speed_m_per_s": [20]}},
                                       "iso_D_20": {"generator": "iso_filtered"}},
                         "blocks": [{"controllers": ["passive"], "scenarios": ["iso"], "layers": ["mr"]}]})"),
             Contains("'iso_D_20' is defined twice"));
}
