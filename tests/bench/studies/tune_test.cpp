// seatbench tune and robust: tuned gains never worse than the defaults on the training
// seeds, held-out seeds disjoint from the training seeds, determinism for any --jobs,
// robust samples inside their distributions, and bad input rejected with exit 2.
#include <algorithm>
#include <catch2/catch.hpp>
#include <filesystem>
#include <string>

#include "bench/engine/preset.hpp"
#include "bench/report/study_tables.hpp"
#include "bench/studies/matrix_file.hpp"
#include "bench/studies/robust.hpp"
#include "bench/studies/tune.hpp"
#include "tests/bench/cli_runner.hpp"

namespace seatbench::bench {
namespace {

namespace fs = std::filesystem;
namespace sc = controllers;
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

TEST_CASE("a swarm's particles evaluated together equal each evaluated alone, bitwise, for any --jobs",
          "[bench][tune][batch]") {
  const Config config = ShortConfig(2.0);
  const EvaluationSet set{{"paper_road", "hil_sine"}, controllers::ActuationLayer::kMr, 2, 11};
  // three particles' gains (one a step apart from another), and one the law's defaults
  std::vector<Config> particles;
  for (const double k : {0.5, 1.0, 1.5}) {
    Config c = config;
    Json gains = config.ControllerParams("skyhook_continuous");
    gains["c_sky_n_s_per_m"] = 1000.0 * k;
    c.controller_params["skyhook_continuous"] = gains;
    particles.push_back(std::move(c));
  }
  particles.push_back(config);
  for (const int jobs : {1, 2}) {
    const auto together = EvaluateEach(particles, "skyhook_continuous", set, jobs);
    REQUIRE(together.size() == particles.size());
    for (std::size_t i = 0; i < particles.size(); ++i) {
      const auto alone = Evaluate(particles[i], {"skyhook_continuous"}, set);
      REQUIRE(together[i].size() == alone.size());
      REQUIRE(alone.size() == 3);  // two paper roads, one hil_sine (deterministic: one run)
      for (std::size_t r = 0; r < alone.size(); ++r) {
        INFO("jobs " << jobs << ", particle " << i << ", run " << r);
        CHECK(together[i][r].scenario == alone[r].scenario);
        CHECK(together[i][r].seed == alone[r].seed);
        CHECK(together[i][r].block == static_cast<int>(i));
        CHECK(together[i][r].metrics == alone[r].metrics);
      }
    }
    // the particles' gains reach their runs: different gains, different a_w
    CHECK(together[0][0].metrics.at("seat_a_w_m_per_s2") != together[2][0].metrics.at("seat_a_w_m_per_s2"));
  }
  CHECK(EvaluateEach({}, "smc", set).empty());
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
      {"tune --preset nosuch", "unknown preset 'nosuch'"},
      {"run --params " + testing::WriteFile(dir / "t1.json", R"({"tuned": {"smx": {}}})"), "$.tuned.smx"},
      {"run --params " + testing::WriteFile(dir / "t2.json", R"({"tuned": {"smc": {"c1_per_s2": -1}}})"),
       "$.tuned.smc.c1_per_s2"},
      {"run --params " + testing::WriteFile(dir / "t3.json", R"({"tuned": {"passive": {"voltage_v": 1}}})"),
       "passive has no tuned label"},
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

TEST_CASE("<law>@tuned runs the parameters' tuned gains beside the law's own, bad tuned sections named",
          "[bench][tune][config]") {
  const Config config = ParseConfig(Json::parse(R"({"tuned": {"smc": {"c1_per_s2": 50.0}}})"), Config{},
                                    {plant::Provenance::kCalibrated, "preset seat"});
  CHECK(config.ControllerParams("smc@tuned").at("c1_per_s2") == 50.0);
  CHECK_FALSE(config.ControllerParams("smc").contains("c1_per_s2"));
  CHECK(config.MakeController("smc@tuned")->Params().at("c1_per_s2").get<double>() == 50.0);
  CHECK(config.MakeController("smc")->Params().at("c1_per_s2").get<double>() != 50.0);
  // the tuned gain carries its own label in results; the law's own gain keeps the law's
  const Json described = DescribeConfig(config, {"smc", "smc@tuned"}, {});
  CHECK(described["controllers"]["smc@tuned"]["c1_per_s2"]["provenance"] == "Calibrated");
  CHECK(described["controllers"]["smc@tuned"]["c1_per_s2"]["source"] == "preset seat");
  CHECK(described["controllers"]["smc"]["c1_per_s2"]["provenance"] != "Calibrated");
  // a later file's tuned gains go over the earlier ones, gain by gain
  const Config both = ParseConfig(Json::parse(R"({"tuned": {"smc": {"c2_per_s": 7.0}}})"), config);
  CHECK(both.ControllerParams("smc@tuned").at("c1_per_s2") == 50.0);
  CHECK(both.ControllerParams("smc@tuned").at("c2_per_s") == 7.0);
  // a tuned gain is Calibrated whatever file holds it (this one's origin says Assumed)
  CHECK(DescribeConfig(both, {"smc@tuned"}, {})["controllers"]["smc@tuned"]["c2_per_s"]["provenance"] == "Calibrated");

  CHECK_THROWS_WITH(config.ControllerParams("add@tuned"), Contains("no tuned gains for add"));
  CHECK_THROWS_WITH(ParseControllerLabel("passive@tuned"), Contains("passive has no tuned label"));
  CHECK_THROWS_WITH(ParseControllerLabel("smc@tuned2"), Contains("'smc@tuned2'"));
  for (const auto& [text, where] :
       std::vector<std::pair<std::string, std::string>>{{R"({"tuned": {"smx": {}}})", "$.tuned.smx"},
                                                        {R"({"tuned": {"smc": {"c1_per_s2": -1}}})", "$.tuned.smc.c1_per_s2"},
                                                        {R"({"tuned": {"smc": {"c9": 1}}})", "$.tuned.smc"},
                                                        {R"({"tuned": {"passive": {"voltage_v": 1}}})", "$.tuned.passive"},
                                                        {R"({"tuned": [1]})", "$.tuned"}}) {
    INFO(text);
    CHECK_THROWS_WITH(ParseConfig(Json::parse(text)), Contains(where));
  }
}

TEST_CASE("the relative objective is the mean ratio to 0 V passive on the same road, impacts penalised",
          "[bench][tune]") {
  auto run = [](const std::string& scenario, int rep, double a_w, double impacts) {
    RunRecord r;
    r.controller = "law";
    r.scenario = scenario;
    r.repetition = rep;
    r.metrics = {{"seat_a_w_m_per_s2", a_w}, {"stroke_max_abs_m", 0.01}, {"end_stop_impact_count", impacts}};
    return r;
  };
  std::vector<RunRecord> passive{run("a", 0, 1.0, 0), run("a", 1, 2.0, 0), run("b", 0, 4.0, 0)};
  for (auto& p : passive) p.controller = "passive";
  const std::vector<RunRecord> law{run("b", 0, 2.0, 0), run("a", 1, 1.0, 0), run("a", 0, 0.9, 0)};
  TuneObjective o;
  CHECK_THAT(ObjectiveValue(law, o), Catch::Matchers::WithinRel((2.0 + 1.0 + 0.9) / 3.0, 1e-12));
  o.relative_to_passive = true;
  CHECK_THAT(ObjectiveValue(law, o, passive), Catch::Matchers::WithinRel((0.5 + 0.5 + 0.9) / 3.0, 1e-12));
  // one impact per run on average: × (1 + weight · 1)
  const std::vector<RunRecord> hitting{run("b", 0, 2.0, 3), run("a", 1, 1.0, 0), run("a", 0, 0.9, 0)};
  CHECK_THAT(ObjectiveValue(hitting, o, passive),
             Catch::Matchers::WithinRel((0.5 + 0.5 + 0.9) / 3.0 * (1.0 + o.penalty_weight), 1e-12));
  CHECK_THROWS_WITH(ObjectiveValue({run("c", 0, 1.0, 0)}, o, passive), Contains("no 0 V passive run on c"));
}

TEST_CASE("tune on a preset: training roads apart from the matrix's, the preset written back with @tuned gains",
          "[bench][tune][cli]") {
  // the default matrix's seat block: the roads tune trains on are none of those it judges
  Config config;
  const MatrixDefinition m = DefaultMatrixDefinition(config);
  const auto seat = std::find_if(m.blocks.begin(), m.blocks.end(), [](const MatrixSpec& b) { return b.preset == "seat"; });
  REQUIRE(seat != m.blocks.end());
  TuneSpec spec;
  spec.scenarios = seat->scenarios;
  spec.training_seeds = 4;
  const auto training = RoadSeeds(config, TuneSets(config, spec).first);
  const auto judged = RoadSeeds(config, {seat->scenarios, controllers::ActuationLayer::kMr, seat->repetitions, config.seed});
  REQUIRE(training.size() == 4 * seat->scenarios.size());
  REQUIRE(judged.size() == static_cast<std::size_t>(seat->repetitions) * seat->scenarios.size());
  for (const auto s : training) CHECK(std::find(judged.begin(), judged.end(), s) == judged.end());

  const fs::path dir = testing::Scratch("tune_preset");
  const std::string out = (dir / "tune").string();
  const testing::CliResult r = testing::RunCli(
      "tune --preset seat --controllers smc,skyhook_backstepping --scenarios em3 --relative --budget 4 --swarm 2 "
      "--training-seeds 1 --holdout-seeds 2 --duration 3 --jobs 2 --out " + out);
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  const Preset written = FindPreset(out + "/preset_with_tuned.json");  // parses strictly: every field labelled
  CHECK(written.name == "seat");
  CHECK(written.parameters["plant"] == FindPreset("seat").parameters["plant"]);
  CHECK(written.parameters["tuned"].contains("smc"));
  CHECK_FALSE(written.parameters["tuned"].contains("skyhook_backstepping"));  // no gains to tune
  CHECK(written.provenance.at("tuned.smc.c1_per_s2") == plant::Provenance::kCalibrated);
  const Json& record = written.fit["tuning"]["smc"];
  CHECK(record["budget_evaluations"] == 4);
  CHECK(record["relative_to_passive"] == true);
  CHECK_THAT(record["command"].get<std::string>(), Contains("seatbench tune --preset seat") && Contains("--relative"));
  const testing::CliResult run = testing::RunCli("run --preset " + out + "/preset_with_tuned.json --controllers "
                                                 "passive,smc,smc@tuned --scenarios em3 --repetitions 2 --duration 3 "
                                                 "--out " + (dir / "run").string());
  INFO(run.output);
  CHECK(run.exit_code == 0);
  CHECK_THAT(run.output, Contains("smc@tuned") && Contains("@tuned: gains tuned for this block"));
  // the same gains as a parameter file under any preset
  const testing::CliResult params = testing::RunCli("run --preset seat --params " + out + "/tuned_gains.json --controllers "
                                                    "passive,smc,smc@tuned --scenarios em3 --repetitions 2 --duration 3 "
                                                    "--out " + (dir / "run_params").string());
  INFO(params.output);
  CHECK(params.exit_code == 0);
  CHECK(ReadJsonFile((dir / "run_params" / "summary.json").string())["parameters"]["controllers"]["smc@tuned"]["c1_per_s2"]["value"] ==
        written.parameters["tuned"]["smc"]["c1_per_s2"]);
  const std::string matrix = testing::WriteFile(
      dir / "m.json", R"({"controllers": ["passive", "smc@tuned"], "scenarios": ["paper_road"], "layers": ["mr"]})");
  const testing::CliResult missing =
      testing::RunCli("run --matrix " + matrix + " --duration 3 --out " + (dir / "missing").string());
  CHECK(missing.exit_code == 2);
  CHECK_THAT(missing.output, Contains("no tuned gains for smc"));
  CHECK_FALSE(fs::exists(dir / "missing"));
}

TEST_CASE("run --tune tunes a law without tuned gains in each frontier block and runs it as <law>@tuned",
          "[bench][tune][cli]") {
  const fs::path dir = testing::Scratch("run_tune");
  const testing::CliResult r = testing::RunCli("run --tune 4 --controllers passive,linear_damper --scenarios em3 "
                                               "--repetitions 2 --duration 3 --jobs 2 --out " + (dir / "out").string());
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  CHECK_THAT(r.output, Contains("block seat: tuned linear_damper@tuned (4 evaluations each"));
  // the seat preset's committed laws were tuned with another budget: said
  CHECK_THAT(r.output, Contains("committed tuned laws had") && Contains("to compare on equal terms"));
  CHECK(fs::exists(dir / "out" / "runs" / "em3__linear_damper@tuned__mr__rep1.json"));
  const Json run = ReadJsonFile((dir / "out" / "runs" / "em3__linear_damper@tuned__mr__rep1.json").string());
  CHECK(run["parameters"]["controllers"]["linear_damper@tuned"]["c_n_s_per_m"]["provenance"] == "Calibrated");
  const testing::CliResult bad = testing::RunCli("run --tune 1 --out " + (dir / "bad").string());
  CHECK(bad.exit_code == 2);
  CHECK_THAT(bad.output, Contains("--tune"));
}

TEST_CASE("a tuned preset reproduces its tuned run bitwise on the plant it was tuned on, --params repeated in order",
          "[bench][tune][cli]") {
  const fs::path dir = testing::Scratch("tune_reproduce");
  const std::string first = testing::WriteFile(dir / "first.json", R"({"plant": {"m_s_kg": 95, "c_s_n_s_per_m": 300}})");
  const std::string second = testing::WriteFile(dir / "second.json", R"({"plant": {"m_s_kg": 88}})");
  const std::string out = (dir / "tune").string();
  const testing::CliResult r = testing::RunCli("tune --preset seat --params " + first + " --params " + second +
                                               " --controllers smc --scenarios paper_road --budget 4 --swarm 2 "
                                               "--training-seeds 1 --holdout-seeds 2 --duration 2 --jobs 2 --out " + out);
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  // the whole configuration tuned on: the preset's plant and damper, the files over it in order, the tuned gains
  const Preset tuned = FindPreset(out + "/tuned_preset.json");  // parses strictly: every field labelled
  const Preset seat = FindPreset("seat");
  CHECK(tuned.parameters["plant"]["m_s_kg"] == 88);
  CHECK(tuned.parameters["plant"]["c_s_n_s_per_m"] == 300);
  CHECK(tuned.parameters["plant"]["k_s_n_per_m"] == seat.parameters["plant"]["k_s_n_per_m"]);
  CHECK(tuned.parameters["damper"] == seat.parameters["damper"]);
  CHECK(tuned.parameters["controllers"]["smc"].contains("c1_per_s2"));
  const Preset with_tuned = FindPreset(out + "/preset_with_tuned.json");  // the seat with the files, @tuned beside
  CHECK(with_tuned.name == "seat");
  CHECK(with_tuned.parameters["plant"] == tuned.parameters["plant"]);
  CHECK(with_tuned.parameters["tuned"]["smc"] == tuned.parameters["controllers"]["smc"]);
  CHECK(tuned.provenance.at("controllers.smc.c1_per_s2") == plant::Provenance::kCalibrated);
  CHECK(tuned.provenance.at("plant.m_s_kg") == plant::Provenance::kAssumed);  // a --params file's
  CHECK_THAT(tuned.fit["command"].get<std::string>(),
             Contains("seatbench tune --preset seat --params " + first + " --params " + second + " --controllers smc"));
  CHECK_THAT(tuned.fit["command_line"].get<std::string>(), Contains("tune --preset seat --params " + first));
  const Json tune = ReadJsonFile(out + "/tune.json");
  CHECK(tune["settings"]["command"] == tuned.fit["command"]);
  CHECK(tune["parameters"]["plant"]["m_s_kg"]["value"] == 88);
  // the held-out tuned runs again from the preset alone
  const std::string again = tune["holdout"]["tuned_runs_command"].get<std::string>();
  REQUIRE(again.rfind("seatbench run --preset " + out + "/tuned_preset.json ", 0) == 0);
  const std::string run_out = (dir / "run").string();
  const testing::CliResult run = testing::RunCli(again.substr(std::string("seatbench ").size()) + " --out " + run_out);
  INFO(run.output);
  REQUIRE(run.exit_code == 0);
  const Json held_out = ReadJsonFile(out + "/holdout_tuned/summary.json");
  const Json rerun = ReadJsonFile(run_out + "/summary.json");
  const auto smc_runs = [](const Json& summary) {
    std::vector<Json> runs;
    for (const Json& run_json : summary["runs"]) {
      if (run_json["controller"] == "smc") runs.push_back(run_json);
    }
    return runs;
  };
  const auto a = smc_runs(held_out);
  const auto b = smc_runs(rerun);
  REQUIRE(a.size() == 2);
  REQUIRE(b.size() == a.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    CHECK(a[i]["seed"] == b[i]["seed"]);
    // every metric of the held-out run (the rerun adds reductions against its passive reference);
    // parsed from round-trip text, equal numbers are equal bits
    REQUIRE(a[i]["metrics"].size() > 20);
    for (const auto& [metric, value] : a[i]["metrics"].items()) {
      INFO(metric);
      CHECK(b[i]["metrics"][metric] == value);
    }
  }
  for (const char* section : {"plant", "damper", "end_stops"}) {
    for (const auto& [key, value] : held_out["parameters"][section].items()) {
      CHECK(rerun["parameters"][section][key]["value"] == value["value"]);
    }
  }
  CHECK(rerun["parameters"]["controllers"]["smc"]["c1_per_s2"]["value"] ==
        held_out["parameters"]["controllers"]["smc"]["c1_per_s2"]["value"]);
  // a preset file given as a parameter file is named as such
  const testing::CliResult misplaced = testing::RunCli("run --params " + out + "/tuned_preset.json --duration 1 --out " +
                                                       (dir / "misplaced").string());
  CHECK(misplaced.exit_code == 2);
  CHECK_THAT(misplaced.output, Contains("is a preset file") && Contains("--preset " + out + "/tuned_preset.json"));
  // robust resolves the same options the same way and records them
  const std::string robust_out = (dir / "robust").string();
  const testing::CliResult robust = testing::RunCli("robust --preset seat --params " + first + " --params " + second +
                                                    " --controllers passive --samples 2 --duration 2 --out " + robust_out);
  INFO(robust.output);
  REQUIRE(robust.exit_code == 0);
  const Json robust_json = ReadJsonFile(robust_out + "/robust.json");
  CHECK(robust_json["parameters"]["plant"]["m_s_kg"]["value"] == 88);
  CHECK(robust_json["parameters"]["plant"]["c_s_n_s_per_m"]["value"] == 300);
  CHECK_THAT(robust_json["command_line"].get<std::string>(), Contains("--params " + first + " --params " + second));
}

TEST_CASE("tune flags gains on their box's edge, shows 0 V passive and the passive seat, and gives effect sizes",
          "[bench][tune]") {
  const sc::GainBox linear{"epsilon", 0.0, 30.0, sc::GainScale::kLinear};
  CHECK(AtBound(linear, 0.0) == "lower");
  CHECK(AtBound(linear, 30.0) == "upper");
  CHECK(AtBound(linear, 29.98) == "upper");  // within 1e-3 of the width
  CHECK(AtBound(linear, 29.9).empty());
  CHECK(AtBound(linear, 15.0).empty());
  const sc::GainBox log_box{"c", 1.0, 1000.0, sc::GainScale::kLog};
  CHECK(AtBound(log_box, 1000.0) == "upper");
  CHECK(AtBound(log_box, 999.0) == "upper");  // 0.1 % below: within 1e-3 of ln 1000
  CHECK(AtBound(log_box, 900.0).empty());
  CHECK(AtBound(log_box, 1.0) == "lower");

  const Config config = ShortConfig(2.0);
  TuneSpec spec = TinySpec();
  spec.controllers = {"passive", "smc", "skyhook_onoff"};
  spec.holdout_seeds = 3;
  spec.reference_points = 3;
  const TuneResult r = Tune(config, spec);
  // the references: 0 V passive and the seat chosen among three voltages on the held-out roads
  CHECK_FALSE(r.passive_seat.empty());
  CHECK(r.reference_holdout.size() == std::size_t{3} * 3);
  const std::string tables = TuneTables(r, spec);
  CHECK_THAT(tables, Contains("| 0 V passive | reference |") && Contains("| passive seat at "));
  const Json j = TuneJson(r, spec);
  CHECK(j["references"]["passive_seat"]["setting"] == r.passive_seat);
  CHECK(j["references"]["holdout"]["paper_road"]["seat_a_w_m_per_s2"]["zero_v_passive"]["n"] == 3);
  // every gain's flag as AtBound gives it, in the JSON and the table
  int flagged = 0;
  for (const auto& t : r.controllers) {
    for (const auto& box : t.boxes) {
      const std::string at = AtBound(box, t.tuned_gains[box.key].get<double>());
      const Json& written = j["controllers"][t.name]["boxes"][box.key]["at_bound"];
      CHECK(written == (at.empty() ? Json(nullptr) : Json(at)));
      if (!at.empty()) {
        ++flagged;
        CHECK_THAT(tables, Contains(t.name + " " + box.key + " = ") && Contains("(" + at + ")"));
      }
    }
  }
  CHECK_THAT(tables, Contains("| at bound |"));
  if (flagged == 0) CHECK_THAT(tables, !Contains("At a bound of its box"));
  // the effect size: 100 (a - b) / b road by road, its mean and 95 % interval (as the headline's)
  const std::string m = spec.objective.metric;
  for (const auto& c : TunedVsDefault(r, "paper_road", m)) {
    const auto tuned = MetricValues(r.tuned_holdout, c.a, "paper_road", m);
    const auto own = MetricValues(r.default_holdout, c.a, "paper_road", m);
    std::vector<double> per_road;
    for (std::size_t i = 0; i < tuned.size(); ++i) per_road.push_back(100.0 * (tuned[i] - own[i]) / own[i]);
    const PairedFigure expected = MakePairedFigure(per_road);
    CHECK(c.relative_pct.n == 3);
    CHECK(c.relative_pct.mean == expected.mean);
    CHECK(c.relative_pct.half_width == expected.half_width);
  }
  const auto between = BetweenControllers(r, "paper_road", m);
  REQUIRE_FALSE(between.empty());
  CHECK(j["significance"]["paper_road"][m]["between_tuned_controllers"][0]["relative_difference_pct"]["mean"] ==
        between.front().relative_pct.mean);
  CHECK_THAT(tables, Contains("(a - b)/b %") && Contains("(tuned - default)/default %"));
}

}  // namespace
}  // namespace seatbench::bench
