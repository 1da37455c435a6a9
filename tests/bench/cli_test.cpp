// The seatbench command: help, and a good run writes a complete results folder (bad input:
// bad_input_test.cpp).
#include <catch2/catch.hpp>
#include <filesystem>
#include <string>

#include "tests/bench/cli_runner.hpp"

namespace fs = std::filesystem;
using Catch::Matchers::Contains;
using seatbench::testing::CliResult;
using seatbench::testing::RunCli;
using seatbench::testing::Scratch;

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
