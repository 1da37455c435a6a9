// The seatbench command: help, and a good run writes a complete results folder (bad input:
// bad_input_test.cpp).
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "tests/bench/cli_runner.hpp"

namespace fs = std::filesystem;
using Catch::Matchers::Contains;
using namespace seatbench::testing;  // RunCli, Scratch, WriteFile (cli_runner.hpp)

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

TEST_CASE("calibrate's help gives its own defaults and fit.command repeats the search", "[cli]") {
  const CliResult help = RunCli("calibrate --help");
  REQUIRE(help.exit_code == 0);
  CHECK_THAT(help.output, Contains("SECONDS > 0=20") && Contains("simulated seconds per run"));
  CHECK_THAT(help.output, !Contains("--save-series") && !Contains("default: 50"));

  const fs::path out = Scratch("calibrate") / "out";
  const CliResult r = RunCli("calibrate --budget 2 --swarm 2 --duration 1.5 --repetitions 1 --jobs 1 "
                             "--sweep-layers ideal_semiactive --switching sat --free plant.m_s_kg --out " +
                             out.string());
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  std::ifstream in(out / "paper_calibrated.json");
  const auto preset = nlohmann::json::parse(in);
  const std::string command = preset.at("fit").at("command").get<std::string>();
  CHECK_THAT(command, Contains("--sweep-layers ideal_semiactive") && Contains("--switching sat") &&
                          Contains("--free plant.m_s_kg") && Contains("--duration 1.5"));
}
