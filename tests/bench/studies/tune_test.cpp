// seatbench tune and robust: tuned gains never worse than the defaults on the training
// seeds, held-out seeds disjoint from the training seeds, determinism for any --jobs,
// robust samples inside their distributions, and bad input rejected with exit 2.
#include <algorithm>
#include <catch2/catch.hpp>
#include <filesystem>
#include <string>

#include "bench/studies/matrix_file.hpp"
#include "bench/studies/robust.hpp"
#include "bench/studies/tune.hpp"
#include "tests/bench/cli_runner.hpp"

namespace seatbench::bench {
namespace {

namespace fs = std::filesystem;
using Catch::Matchers::Contains;

Config ShortConfig(double duration_s) {
  Config config;
  DefaultMatrixDefinition(config);  // the iso_* scenario definitions
  config.spec.sim.duration_s = duration_s;
  return config;
}

TuneSpec TinySpec() {
  TuneSpec spec;
  spec.controllers = {"passive", "smc", "skyhook_backstepping"};
  spec.scenarios = {"paper_road"};
  spec.training_seeds = 2;
  spec.holdout_seeds = 2;
  spec.budget = 6;
  spec.swarm_size = 3;
  return spec;
}

TEST_CASE("tuned gains are never worse than the defaults on the training seeds", "[bench][tune]") {
  const Config config = ShortConfig(3.0);
  const TuneResult r = Tune(config, TinySpec());
  REQUIRE(r.controllers.size() == 3);
  for (const TunedController& t : r.controllers) {
    INFO(t.name);
    const double defaults = ObjectiveValue(Evaluate(config, {t.name}, r.training), TuneSpec{}.objective);
    const double tuned = ObjectiveValue(Evaluate(r.tuned_config, {t.name}, r.training), TuneSpec{}.objective);
    CHECK(defaults == t.default_objective);
    CHECK(tuned == t.tuned_objective);
    CHECK(tuned <= defaults);
    CHECK(t.evaluations <= TinySpec().budget);
  }
  // a law without tunable gains keeps its parameters and uses no evaluations
  CHECK(r.controllers[2].evaluations == 0);
  CHECK(r.controllers[2].tuned_gains == r.controllers[2].default_gains);
  // the tuned parameter file carries only tuned laws' gains
  const Json params = TunedParamsJson(r);
  CHECK(params["controllers"].contains("smc"));
  CHECK_FALSE(params["controllers"].contains("skyhook_backstepping"));
  CHECK_NOTHROW(ParseConfig(params, config));
  // in results the tuned gains carry the Calibrated label
  const Json described = DescribeConfig(r.tuned_config, {"smc"}, {"paper_road"});
  CHECK(described["controllers"]["smc"]["c1_per_s2"]["provenance"] == "Calibrated");
}

TEST_CASE("held-out roads are disjoint from the training roads", "[bench][tune]") {
  const Config config = ShortConfig(2.0);
  TuneSpec spec = TinySpec();
  spec.scenarios = {"paper_road", "iso_C_20", "hil_sine"};
  spec.training_seeds = 4;
  spec.holdout_seeds = 6;
  const auto [training, holdout] = TuneSets(config, spec);
  const auto a = RoadSeeds(config, training);
  const auto b = RoadSeeds(config, holdout);
  CHECK(a.size() == 8);  // hil_sine is deterministic: no seed
  CHECK(b.size() == 12);
  for (const auto seed : b) CHECK(std::find(a.begin(), a.end(), seed) == a.end());
  // the runs really use those roads
  const auto runs = Evaluate(config, {"passive"}, holdout);
  for (const auto& run : runs) {
    if (run.scenario != "hil_sine") CHECK(std::find(b.begin(), b.end(), run.seed) != b.end());
  }
}

TEST_CASE("tune is deterministic for any --jobs", "[bench][tune]") {
  const Config config = ShortConfig(2.0);
  TuneSpec spec = TinySpec();
  spec.budget = 4;
  spec.swarm_size = 2;
  spec.jobs = 1;
  const TuneResult one = Tune(config, spec);
  spec.jobs = 3;
  const TuneResult three = Tune(config, spec);
  CHECK(TuneJson(one, spec).dump() == TuneJson(three, spec).dump());
  CHECK(TuneTables(one, spec) == TuneTables(three, spec));
  // one controller: the threads go to its swarm's particles
  spec.controllers = {"smc"};
  spec.budget = 6;
  spec.swarm_size = 3;
  spec.jobs = 1;
  const TuneResult serial = Tune(config, spec);
  spec.jobs = 2;
  const TuneResult particles = Tune(config, spec);
  CHECK(serial.controllers.front().evaluations == 6);
  CHECK(TuneJson(serial, spec).dump() == TuneJson(particles, spec).dump());
}

TEST_CASE("robust samples lie in their distributions and are seeded", "[bench][robust]") {
  const Config config = ShortConfig(2.0);
  const auto distributions = DefaultDistributions(config);
  for (int i = 0; i < 50; ++i) {
    const Json s = DrawSample(distributions, 7, i);
    for (const auto& d : distributions) {
      INFO(d.section << "." << d.key);
      const double v = s[d.section][d.key].get<double>();
      CHECK(v >= d.lo);
      CHECK(v <= d.hi);
    }
  }
  CHECK(DrawSample(distributions, 7, 3) == DrawSample(distributions, 7, 3));
  CHECK(DrawSample(distributions, 7, 3) != DrawSample(distributions, 7, 4));
  CHECK(DrawSample(distributions, 7, 3) != DrawSample(distributions, 8, 3));
  // m_s_kg uniform 55-110 kg, k_s ±15 % of 10 kN/m, a negative Table 1 coefficient ±10 %
  const auto find = [&](const std::string& key) {
    return *std::find_if(distributions.begin(), distributions.end(), [&](const auto& d) { return d.key == key; });
  };
  CHECK(find("m_s_kg").lo == 55.0);
  CHECK(find("m_s_kg").hi == 110.0);
  CHECK_THAT(find("k_s_n_per_m").lo, Catch::Matchers::WithinRel(0.85 * config.spec.plant.k_s_n_per_m, 1e-12));
  CHECK(find("kd2_n_per_m_v2").lo < find("kd2_n_per_m_v2").hi);
  // a file entry replaces its default
  const auto over = ParseDistributions(Json::parse(R"({"plant": {"m_s_kg": {"uniform": [60, 70]}}})"), "f", config);
  CHECK(over.size() == distributions.size());
  CHECK(std::find_if(over.begin(), over.end(), [](const auto& d) { return d.key == "m_s_kg"; })->hi == 70.0);
}

TEST_CASE("robust is deterministic for any --jobs and reports every controller", "[bench][robust]") {
  const Config config = ShortConfig(2.0);
  RobustSpec spec;
  spec.controllers = {"passive", "backstepping_smc"};
  spec.samples = 3;
  spec.jobs = 1;
  const auto distributions = DefaultDistributions(config);
  const RobustResult one = RunRobust(config, spec, distributions);
  spec.jobs = 2;
  const RobustResult two = RunRobust(config, spec, distributions);
  CHECK(RobustJson(one, spec).dump() == RobustJson(two, spec).dump());
  for (const auto& c : spec.controllers) {
    const MetricSpread& s = one.spread.at(c).at("seat_a_w_m_per_s2");
    CHECK(s.n + one.diverged.at(c) + one.failed_samples == 3);
    CHECK(s.p05 <= s.median);
    CHECK(s.median <= s.p95);
    CHECK(s.p95 <= s.worst);
  }
}

TEST_CASE("tune and robust: bad input exits 2 naming the problem, writes nothing", "[bench][tune][cli]") {
  const fs::path dir = testing::Scratch("tune_bad");
  const std::string out = (dir / "out").string();
  struct Case {
    std::string args;
    std::string expect;
  };
  const std::vector<Case> cases{
      {"tune --controllers smc,no_such_law", "no_such_law"},
      {"tune --budget 0", "--budget"},
      {"tune --scenarios moon_road", "moon_road"},
      {"tune --holdout-seeds 1", "--holdout-seeds"},
      {"tune --controllers smc --budget 2 --duration 2 --objective no_metric", "no_metric"},
      {"robust --controllers no_such_law", "no_such_law"},
      {"robust --distributions " + testing::WriteFile(dir / "d1.json", R"({"plant": {"m_s_kgg": {"relative": 0.1}}})"),
       "$.plant.m_s_kgg"},
      {"robust --distributions " + testing::WriteFile(dir / "d2.json", R"({"plant": {"m_s_kg": {"uniform": [90, 60]}}})"),
       "$.plant.m_s_kg.uniform"},
      {"robust --distributions " + testing::WriteFile(dir / "d3.json", R"({"damper": {"fy0_n": {"relative": 1.5}}})"),
       "$.damper.fy0_n.relative"},
      {"robust --distributions " + testing::WriteFile(dir / "d4.json", R"({"tyre": {}})"), "tyre"},
      {"robust --distributions " + testing::WriteFile(dir / "d5.json", R"({"plant": )"), "not valid JSON"},
  };
  for (const Case& c : cases) {
    INFO(c.args);
    const testing::CliResult r = testing::RunCli(c.args + " --out " + out);
    CHECK(r.exit_code == 2);
    CHECK_THAT(r.output, Contains(c.expect));
    CHECK_FALSE(fs::exists(out));
  }
}

TEST_CASE("tune writes a parameter file that run accepts", "[bench][tune][cli]") {
  const fs::path dir = testing::Scratch("tune_ok");
  const std::string out = (dir / "tune").string();
  const testing::CliResult r = testing::RunCli(
      "tune --controllers smc --scenarios paper_road --budget 4 --swarm 2 --training-seeds 1 "
      "--holdout-seeds 2 --duration 2 --jobs 2 --out " + out);
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  for (const char* f : {"tune.json", "tuned_params.json", "tuned_preset.json", "tables.md", "holdout_default/summary.json",
                        "holdout_tuned/summary.json"}) {
    CHECK(fs::exists(fs::path(out) / f));
  }
  const testing::CliResult run = testing::RunCli("run --params " + out + "/tuned_params.json --controllers smc "
                                                 "--scenarios paper_road --repetitions 1 --duration 2 --out " +
                                                 (dir / "run").string());
  CHECK(run.exit_code == 0);
  const testing::CliResult preset = testing::RunCli("run --preset " + out + "/tuned_preset.json --controllers smc "
                                                    "--scenarios paper_road --repetitions 1 --duration 2 --out " +
                                                    (dir / "run_preset").string());
  CHECK(preset.exit_code == 0);
}

}  // namespace
}  // namespace seatbench::bench
