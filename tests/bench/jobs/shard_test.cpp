// seatbench run --shard K/N and seatbench merge: three shards of a small two-block
// matrix, written to results folders, merged, equal the unsharded run exactly.
#include <unistd.h>

#include <catch2/catch.hpp>

#include <filesystem>
#include <string>

#include "bench/results/atomic_output.hpp"
#include "bench/report/html_report.hpp"
#include "bench/studies/matrix_file.hpp"
#include "bench/results/results_io.hpp"
#include "bench/jobs/job.hpp"
#include "bench/jobs/shard.hpp"

using namespace seatbench;
using namespace seatbench::bench;

namespace {

Config ShortConfig() {
  Config c;
  c.spec.sim.duration_s = 2.0;
  c.spec.sim.settle_s = 0.5;
  c.seed = 5;
  return c;
}

MatrixDefinition SmallMatrix() {
  MatrixDefinition m;
  m.name = "shard_test";
  MatrixSpec a;
  a.controllers = {"backstepping_smc", "smc"};
  a.scenarios = {"paper_road", "hil_sine"};
  a.layers = {controllers::ActuationLayer::kMr};
  a.repetitions = 3;  // 4 road instances
  MatrixSpec b;
  b.controllers = {"passive", "skyhook_backstepping"};
  b.scenarios = {"paper_road"};
  b.layers = {controllers::ActuationLayer::kIdealActive};
  b.repetitions = 2;  // 2 road instances: shard 2 of 3 has none of this block
  m.block_names = {"a", "b"};
  m.blocks = {a, b};
  return m;
}

// the summary a job writes, dumped and parsed again (as read from summary.json)
Json Summary(const Config& config, const MatrixDefinition& m, const std::vector<RunRecord>& records) {
  const Json parameters = DescribeConfig(config, MatrixControllerOrder(m), Flatten(m).scenarios);
  return Json::parse(SummaryJson(parameters, records).dump());
}

// a run without what varies from run to run (wall time, loop latency)
Json Stable(Json run) {
  run.erase("wall_time_s");
  run.erase("timing");
  return run;
}

}  // namespace

TEST_CASE("ParseShard accepts K/N with 0 <= K < N only", "[shard]") {
  CHECK(ParseShard("2/3").index == 2);
  CHECK(ParseShard("2/3").count == 3);
  CHECK_THROWS_AS(ParseShard("3/3"), std::invalid_argument);
  CHECK_THROWS_AS(ParseShard("-1/3"), std::invalid_argument);
  CHECK_THROWS_AS(ParseShard("1"), std::invalid_argument);
  CHECK_THROWS_AS(ParseShard("1/3x"), std::invalid_argument);
}

TEST_CASE("three shards merged equal the unsharded run exactly", "[shard][determinism]") {
  const Config config = ShortConfig();
  const MatrixDefinition matrix = SmallMatrix();
  const auto all = RunMatrixDefinition(config, matrix, false, 2);
  const Json unsharded = Summary(config, matrix, all);
  REQUIRE(unsharded["runs"].size() == 4 * 3 + 2 * 2);

  const auto tmp = std::filesystem::temp_directory_path() /
                   ("seatbench_shard_test_" + std::to_string(::getpid()));
  std::filesystem::remove_all(tmp);
  std::vector<std::string> dirs;
  std::size_t sharded_runs = 0;
  for (int k : {2, 0, 1}) {  // any order
    MatrixDefinition m = matrix;
    const Shard shard{k, 3};
    ApplyShard(m, shard);
    const auto records = RunMatrixDefinition(config, m, false, 1);
    sharded_runs += records.size();
    Json summary = Summary(config, m, records);
    summary["shard"] = ShardJson(config, m, shard, records);
    const std::string dir = (tmp / ("shard" + std::to_string(k))).string();
    WriteResultsDir(dir, {{"summary.json", summary.dump(2) + "\n"}});
    dirs.push_back(dir);
  }
  CHECK(sharded_runs == unsharded["runs"].size());

  const std::string out = (tmp / "merged").string();
  CHECK(MergeShardDirs(dirs, out) == unsharded["runs"].size());
  const Json merged = Json::parse(ReadTextFile(out + "/summary.json"));
  CHECK_FALSE(merged.contains("shard"));
  CHECK(merged["parameters"] == unsharded["parameters"]);
  CHECK(merged["schema_version"] == unsharded["schema_version"]);
  REQUIRE(merged["runs"].size() == unsharded["runs"].size());
  for (std::size_t i = 0; i < merged["runs"].size(); ++i) {
    INFO("run " << i << ": " << unsharded["runs"][i]["scenario"] << " " << unsharded["runs"][i]["controller"]);
    CHECK(Stable(merged["runs"][i]) == Stable(unsharded["runs"][i]));  // bitwise: same doubles
  }
  // the strict loader reads the merged summary
  CHECK(LoadResultsFile(out + "/summary.json").runs.size() == unsharded["runs"].size());
  // tables.md and report.html as the unsharded run writes them (title line aside; no figures)
  const MatrixReport report = MakeMatrixReport(config, all, {}, "unsharded", 1);
  const auto body = [](const std::string& text) { return text.substr(text.find('\n')); };
  CHECK(body(ReadTextFile(out + "/tables.md")) == body(report.files.at("tables.md")));
  CHECK_THAT(ReadTextFile(out + "/tables.md"), Catch::Matchers::StartsWith("# seatbench merge: 3 shard(s)"));
  CHECK_THAT(ReadTextFile(out + "/report.html"), Catch::Matchers::Contains("No figures"));

  SECTION("a missing or repeated shard is refused") {
    CHECK_THROWS_AS(MergeShardDirs({dirs[0], dirs[1]}, (tmp / "bad").string()), std::invalid_argument);
    CHECK_THROWS_AS(MergeShardDirs({dirs[0], dirs[0], dirs[1]}, (tmp / "bad").string()), std::invalid_argument);
  }
  std::filesystem::remove_all(tmp);
}

TEST_CASE("merged shards carry the frontiers and passive seats of all their roads", "[shard][frontier]") {
  const Config config = ShortConfig();
  MatrixDefinition matrix;
  matrix.name = "shard_frontier";
  MatrixSpec seat;
  seat.controllers = {"passive", "skyhook_continuous"};
  seat.scenarios = {"paper_road"};
  seat.layers = {controllers::ActuationLayer::kMr};
  seat.repetitions = 4;  // two roads per shard
  seat.frontier_points = 3;
  matrix.block_names = {"seat"};
  matrix.blocks = {seat};
  const auto all = RunMatrixDefinition(config, matrix, false, 2);
  const auto order = MatrixControllerOrder(matrix);
  const Json parameters = DescribeConfig(config, order, Flatten(matrix).scenarios);
  const Json unsharded = Json::parse(MatrixSummaryJson(parameters, all).dump());
  REQUIRE(unsharded.contains("frontiers"));
  REQUIRE(unsharded.contains("passive_seats"));

  const auto tmp = std::filesystem::temp_directory_path() /
                   ("seatbench_shard_frontier_" + std::to_string(::getpid()));
  std::filesystem::remove_all(tmp);
  std::vector<std::string> dirs;
  for (int k : {0, 1}) {
    MatrixDefinition m = matrix;
    ApplyShard(m, {k, 2});
    const auto records = RunMatrixDefinition(config, m, false, 1);
    Json summary = Json::parse(MatrixSummaryJson(parameters, records).dump());
    // each shard's own frontier holds its two roads only
    CHECK(summary["frontiers"] != unsharded["frontiers"]);
    summary["shard"] = ShardJson(config, m, {k, 2}, records);
    dirs.push_back((tmp / ("shard" + std::to_string(k))).string());
    WriteResultsDir(dirs.back(), {{"summary.json", summary.dump(2) + "\n"}});
  }
  const std::string out = (tmp / "merged").string();
  MergeShardDirs(dirs, out);
  const Json merged = Json::parse(ReadTextFile(out + "/summary.json"));
  CHECK(merged["frontiers"] == unsharded["frontiers"]);
  CHECK(merged["passive_seats"] == unsharded["passive_seats"]);
  std::filesystem::remove_all(tmp);
}
