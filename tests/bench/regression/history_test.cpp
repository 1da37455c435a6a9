// The metric history: key metrics only, one line per revision (re-appending merges),
// strict reading, and the trend table.
#include <catch2/catch.hpp>
#include <filesystem>

#include "bench/regression/history.hpp"
#include "bench/results/results_io.hpp"
#include "tests/bench/cli_runner.hpp"

namespace fs = std::filesystem;
namespace sb = seatbench::bench;
using Catch::Matchers::Contains;
using namespace seatbench::testing;  // RunCli, Scratch, WriteFile (cli_runner.hpp)

namespace {

sb::ResultSet Results(const std::string& revision, double rms) {
  sb::RunRecord r;
  r.controller = "smc";
  r.scenario = "paper_road";
  r.metrics = {{"seat_accel_rms_m_per_s2", rms}, {"seat_accel_max_m_per_s2", 2.0}, {"diverged_count", 0.0}};
  sb::Json summary = sb::SummaryJson(sb::Json::object(), {r});
  summary["build"]["git_revision"] = revision;
  return {{"ci", sb::ParseResults(summary, "s.json")}};
}

}  // namespace

TEST_CASE("history keeps key metrics, one entry per revision, every job's runs in it", "[history]") {
  const sb::HistoryEntry a = sb::MakeHistoryEntry(Results("aaaaaaaaaa", 0.5), "s.json", "2025-01-01T00:00:00Z");
  REQUIRE(a.runs.count("ci: paper_road/smc/mr/rep0") == 1);
  const sb::Metrics& m = a.runs.at("ci: paper_road/smc/mr/rep0");
  CHECK(m.count("seat_accel_rms_m_per_s2") == 1);
  CHECK(m.count("diverged_count") == 1);
  CHECK(m.count("seat_accel_max_m_per_s2") == 0);  // not a key metric

  auto entries = sb::UpsertHistory({}, a);
  entries = sb::UpsertHistory(entries, sb::MakeHistoryEntry(Results("bbbbbbbbbb", 0.4), "s.json", "t2"));
  REQUIRE(entries.size() == 2);
  entries = sb::UpsertHistory(entries, sb::MakeHistoryEntry(Results("aaaaaaaaaa", 0.6), "s.json", "t3"));
  REQUIRE(entries.size() == 2);  // replaced in place
  CHECK(entries[0].recorded_utc == "t3");
  CHECK(entries[0].runs.at("ci: paper_road/smc/mr/rep0").at("seat_accel_rms_m_per_s2") == 0.6);

  // another job at the same revision joins the line, replacing nothing
  sb::ResultSet other = Results("aaaaaaaaaa", 0.7);
  other["seat"] = other.at("ci");
  other.erase("ci");
  entries = sb::UpsertHistory(entries, sb::MakeHistoryEntry(other, "t.json", "t4"));
  REQUIRE(entries.size() == 2);
  CHECK(entries[0].runs.at("ci: paper_road/smc/mr/rep0").at("seat_accel_rms_m_per_s2") == 0.6);
  CHECK(entries[0].runs.at("seat: paper_road/smc/mr/rep0").at("seat_accel_rms_m_per_s2") == 0.7);

  const fs::path dir = Scratch("history");
  const std::string file = (dir / "history.jsonl").string();
  sb::SaveHistory(file, entries);
  const auto loaded = sb::LoadHistory(file);
  REQUIRE(loaded.size() == 2);
  CHECK(sb::HistoryEntryJson(loaded[1]) == sb::HistoryEntryJson(entries[1]));

  const std::string table = sb::HistoryTable(loaded, "seat_accel_rms_*", "*", 8);
  CHECK_THAT(table, Contains("aaaaaaaa") && Contains("bbbbbbbb") && Contains("0.6") && Contains("0.4"));
  CHECK_THAT(table, Contains("-33.3"));  // 0.6 → 0.4
  CHECK_THAT(sb::HistoryTable(loaded, "nothing_*", "*", 8), Contains("no series"));
}

TEST_CASE("history file errors name the file and line", "[history][bad-input]") {
  const fs::path dir = Scratch("history_bad");
  const std::string file = WriteFile(dir / "h.jsonl", "{\"revision\": \"x\"}\n");
  CHECK_THROWS_WITH(sb::LoadHistory(file), Contains("h.jsonl:1"));
  WriteFile(dir / "t.jsonl", "{\"revision\": ");
  CHECK_THROWS_WITH(sb::LoadHistory((dir / "t.jsonl").string()), Contains("t.jsonl:1") && Contains("byte"));
}

TEST_CASE("history CLI: append twice, show", "[history][cli]") {
  const fs::path dir = Scratch("history_cli");
  const std::string results = WriteFile(dir / "summary.json", sb::SummaryJson(sb::Json::object(), [] {
    sb::RunRecord r;
    r.controller = "passive";
    r.scenario = "hil_sine";
    r.metrics = {{"seat_vel_rms_m_per_s", 0.25}};
    return std::vector<sb::RunRecord>{r};
  }()).dump());
  const std::string file = (dir / "h.jsonl").string();
  CHECK(RunCli("history append " + results + " --file " + file).exit_code == 0);
  const auto r = RunCli("history append " + results + " --file " + file);
  CHECK(r.exit_code == 0);
  CHECK_THAT(r.output, Contains("replaced"));
  CHECK(sb::LoadHistory(file).size() == 1);
  const auto show = RunCli("history show --metric 'seat_vel_*' --file " + file);
  CHECK(show.exit_code == 0);
  CHECK_THAT(show.output, Contains("hil_sine/passive/mr/rep0") && Contains("0.25"));
}
