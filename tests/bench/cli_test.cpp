// The seatbench command: bad input exits non-zero with a message naming what is wrong
// and leaves no results folder; a good run writes a complete one.
#include <catch2/catch.hpp>
#include <filesystem>
#include <string>

#include "tests/bench/cli_runner.hpp"

namespace fs = std::filesystem;
using Catch::Matchers::Contains;
using seatbench::testing::CliResult;
using seatbench::testing::RunCli;
using seatbench::testing::Scratch;
using seatbench::testing::WriteFile;

TEST_CASE("bad input: clear message, non-zero exit, no results folder", "[cli][bad-input]") {
  const fs::path dir = Scratch("bad");
  const std::string out = (dir / "out").string();
  struct Case {
    std::string args;
    std::string expect;
  };
  const std::vector<Case> cases{
      {"run --controllers smc,lqr_magic", "lqr_magic"},
      {"run --scenarios moon_road", "moon_road"},
      {"run --layers hydraulic", "hydraulic"},
      {"run --params " + WriteFile(dir / "typo.json", R"({"plant": {"m_s_kgg": 80}})"), "$.plant.m_s_kgg"},
      {"run --params " + WriteFile(dir / "neg.json", R"({"plant": {"m_s_kg": -80}})"), "$.plant.m_s_kg"},
      {"run --params " + WriteFile(dir / "phi.json", R"({"damper": {"phi_max_v": 0}})"), "phi_max_v"},
      {"run --params " + WriteFile(dir / "dt.json", R"({"simulation": {"dt_plant_s": 0.005, "dt_ctrl_s": 0.005}})"),
       "dt_plant_s"},
      {"run --params " + WriteFile(dir / "broken.json", R"({"plant": )"), "not valid JSON"},
      {"run --params " + (dir / "missing.json").string(), "missing.json"},
      {"run --duration -3", "duration"},
      {"reproduce --params " + WriteFile(dir / "ctl.json", R"({"controllers": {"smc": {"c1_per_s2": "x"}}})"),
       "$.controllers.smc.c1_per_s2"},
  };
  for (const Case& c : cases) {
    INFO(c.args);
    const CliResult r = RunCli(c.args + " --out " + out);
    CHECK(r.exit_code != 0);
    CHECK_THAT(r.output, Contains(c.expect));
    CHECK_FALSE(fs::exists(out));
  }
}

TEST_CASE("help names every command", "[cli]") {
  const CliResult r = RunCli("--help");
  CHECK(r.exit_code == 0);
  CHECK_THAT(r.output, Contains("run") && Contains("reproduce") && Contains("list"));
  CHECK(RunCli("run --help").exit_code == 0);
  CHECK_THAT(RunCli("list controllers").output, Contains("backstepping_smc") && Contains("Paper"));
}

TEST_CASE("a run writes summary, tables and one JSON per run", "[cli]") {
  const fs::path dir = Scratch("good");
  const fs::path out = dir / "out";
  const CliResult r =
      RunCli("run --controllers passive,smc --scenarios hil_sine --duration 3 --save-series --out " + out.string());
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  CHECK(fs::exists(out / "summary.json"));
  CHECK(fs::exists(out / "tables.md"));
  CHECK(fs::exists(out / "runs" / "hil_sine__smc__mr__rep0.json"));
  CHECK(fs::exists(out / "series" / "hil_sine__smc__mr__rep0.csv"));
  CHECK_THAT(r.output, Contains("Table 4"));
  // nothing temporary is left beside it
  for (const auto& entry : fs::directory_iterator(dir)) CHECK(entry.path().filename() == "out");
}
