// Regression comparison: the strict results loader and its schema migrations, the
// tolerance rules, and `seatbench compare` / `baseline` exit codes on the real binary.
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>

#include "bench/regression/baseline.hpp"
#include "bench/regression/compare.hpp"
#include "bench/results/results_io.hpp"
#include "tests/bench/cli_runner.hpp"

namespace fs = std::filesystem;
namespace sb = seatbench::bench;
using Catch::Matchers::Contains;
using namespace seatbench::testing;  // RunCli, Scratch, WriteFile (cli_runner.hpp)

namespace {

const std::string kRepo = std::string(SEATBENCH_TEST_DATA_DIR) + "/../..";

sb::RunRecord Record(const std::string& controller, const std::string& scenario, sb::Metrics metrics) {
  sb::RunRecord r;
  r.controller = controller;
  r.scenario = scenario;
  r.seed = 42;
  r.metrics = std::move(metrics);
  return r;
}

// a two-run matrix summary written by the real writer
sb::Json Summary(double smc_rms = 0.5, double smc_reduction = 30.0) {
  const std::vector<sb::RunRecord> records{
      Record("passive", "paper_road", {{"seat_accel_rms_m_per_s2", 0.7}, {"diverged_count", 0.0}}),
      Record("smc", "paper_road",
             {{"seat_accel_rms_m_per_s2", smc_rms},
              {"seat_accel_rms_m_per_s2_reduction_pct", smc_reduction},
              {"diverged_count", 0.0}}),
  };
  return sb::SummaryJson(sb::Json::object(), records);
}

sb::ResultSet Set(const sb::Json& summary) { return {{"", sb::ParseResults(summary, "test.json")}}; }

// default rel 1e-6, abs 1e-12; reductions abs 0.01 points
sb::Tolerances TestTolerances() {
  return sb::ParseTolerances(sb::Json::parse(R"({
    "default": {"rel": 1e-6, "abs": 1e-12},
    "rules": [{"metric": "*_reduction_pct", "rel": 0, "abs": 0.01}],
    "better": [{"metric": "*_reduction_pct", "better": "higher"},
               {"metric": "*_rms_*", "better": "lower"}]})"),
                             "test tolerances");
}

}  // namespace

TEST_CASE("identical results: nothing reported", "[compare]") {
  const sb::Comparison c = sb::Compare(Set(Summary()), Set(Summary()), TestTolerances());
  CHECK_FALSE(c.Regressed());
  CHECK(c.runs_matched == 2);
  CHECK(c.metrics_checked == 5);
  CHECK(c.moved.empty());
  CHECK(c.added_runs.empty());
  CHECK(c.added_metrics.empty());
  CHECK(c.notes.empty());
  CHECK(c.largest_rel_within == 0.0);
  const std::string text = sb::ComparisonText(c);
  CHECK_THAT(text, Contains("within tolerance") && Contains("bitwise identical"));
  CHECK_THAT(text, !Contains("beyond") && !Contains("removed") && !Contains("added"));
}

TEST_CASE("a metric just inside its tolerance passes, just outside is named", "[compare]") {
  const sb::Tolerances tol = TestTolerances();
  SECTION("relative default rule") {
    const auto inside = sb::Compare(Set(Summary()), Set(Summary(0.5 * (1 + 0.9e-6))), tol);
    CHECK_FALSE(inside.Regressed());
    CHECK_THAT(inside.largest_rel_within, Catch::Matchers::WithinRel(0.9e-6, 1e-6));
    const auto outside = sb::Compare(Set(Summary()), Set(Summary(0.5 * (1 - 1.1e-6))), tol);
    REQUIRE(outside.moved.size() == 1);
    CHECK(outside.moved[0].metric == "seat_accel_rms_m_per_s2");
    CHECK(outside.moved[0].run == "paper_road/smc/mr/rep0");
    CHECK(outside.moved[0].Direction() == "better");  // lower RMS
    CHECK_THAT(sb::ComparisonText(outside), Contains("seat_accel_rms_m_per_s2") && Contains("REGRESSION"));
  }
  SECTION("absolute override for reductions") {
    CHECK_FALSE(sb::Compare(Set(Summary()), Set(Summary(0.5, 30.009)), tol).Regressed());
    const auto outside = sb::Compare(Set(Summary()), Set(Summary(0.5, 29.989)), tol);
    REQUIRE(outside.moved.size() == 1);
    CHECK(outside.moved[0].metric == "seat_accel_rms_m_per_s2_reduction_pct");
    CHECK(outside.moved[0].rule.name == "rules[0]");
    CHECK(outside.moved[0].Direction() == "worse");  // a smaller reduction
  }
  SECTION("exact tolerance sees one ulp") {
    const double one_ulp = std::nextafter(0.5, 1.0);
    const auto exact = sb::Compare(Set(Summary()), Set(Summary(one_ulp)), sb::ExactTolerances());
    CHECK(exact.Regressed());
    CHECK_THAT(sb::ComparisonText(exact), !Contains("all compared metrics bitwise identical"));
  }
  SECTION("NaN equals NaN only") {
    CHECK_FALSE(sb::Compare(Set(Summary(NAN)), Set(Summary(NAN)), tol).Regressed());
    CHECK(sb::Compare(Set(Summary()), Set(Summary(NAN)), tol).Regressed());
  }
}

TEST_CASE("runs and metrics added or removed are reported", "[compare]") {
  const sb::Tolerances tol = TestTolerances();
  sb::Json fewer = Summary();
  fewer["runs"].erase(1);  // smc gone
  sb::Json less_metrics = Summary();
  less_metrics["runs"][1]["metrics"].erase("diverged_count");
  less_metrics["runs"][1]["metrics"]["seat_new_metric_m"] = 1.0;

  const auto removed = sb::Compare(Set(Summary()), Set(fewer), tol);
  CHECK(removed.Regressed());
  REQUIRE(removed.removed_runs.size() == 1);
  CHECK(removed.removed_runs[0].run == "paper_road/smc/mr/rep0");

  const auto added = sb::Compare(Set(fewer), Set(Summary()), tol);
  CHECK_FALSE(added.Regressed());  // more coverage is not a regression
  REQUIRE(added.added_runs.size() == 1);
  CHECK_THAT(sb::ComparisonText(added), Contains("runs added") && Contains("paper_road/smc/mr/rep0"));

  const auto metrics = sb::Compare(Set(Summary()), Set(less_metrics), tol);
  CHECK(metrics.Regressed());
  REQUIRE(metrics.removed_metrics.size() == 1);
  CHECK(metrics.removed_metrics[0].what == "diverged_count");
  REQUIRE(metrics.added_metrics.size() == 1);
  CHECK(metrics.added_metrics[0].what == "seat_new_metric_m");

  // another seed is another road: not comparable
  sb::Json reseeded = Summary();
  reseeded["runs"][1]["seed"] = 43;
  const auto seeds = sb::Compare(Set(Summary()), Set(reseeded), tol);
  CHECK(seeds.removed_runs.size() == 1);
  CHECK(seeds.added_runs.size() == 1);
}

TEST_CASE("a diverged run is a regression", "[compare]") {
  sb::Json diverged = Summary();
  diverged["runs"][1]["status"] = "diverged";
  diverged["runs"][1]["message"] = "non-finite state at t = 3.2 s";
  const auto c = sb::Compare(Set(Summary()), Set(diverged), TestTolerances());
  CHECK(c.Regressed());
  REQUIRE(c.status.size() == 1);
  CHECK_THAT(c.status[0].what, Contains("t = 3.2 s"));
}

TEST_CASE("ignored metrics and parameter differences", "[compare]") {
  const sb::Tolerances tol = sb::ParseTolerances(
      sb::Json::parse(R"({"default": {"rel": 0, "abs": 0},
                          "rules": [{"metric": "seat_accel_*", "controller": "smc", "ignore": true}]})"),
      "t");
  const auto c = sb::Compare(Set(Summary()), Set(Summary(9.0, 99.0)), tol);
  CHECK_FALSE(c.Regressed());
  CHECK(c.metrics_ignored == 2);
  sb::Json other = Summary();
  other["parameters"]["plant"] = {{"m_s_kg", {{"value", 90}}}};
  const auto p = sb::Compare(Set(Summary()), Set(other), tol);
  REQUIRE(p.notes.size() == 1);
  CHECK_THAT(p.notes[0], Contains("/plant"));
}

TEST_CASE("tolerance files are read strictly", "[compare][bad-input]") {
  CHECK_THROWS_WITH(sb::ParseTolerances(sb::Json::parse(R"({"default": {"rel": 1e-6}})"), "t.json"),
                    Contains("t.json") && Contains("abs"));
  CHECK_THROWS_WITH(sb::ParseTolerances(sb::Json::parse(R"({"default": {"rel": 0, "abs": 0}, "rule": []})"), "t"),
                    Contains("$.rule"));
  CHECK_THROWS_WITH(
      sb::ParseTolerances(sb::Json::parse(R"({"default": {"rel": 0, "abs": 0}, "rules": [{"metric": "x", "abs": -1}]})"), "t"),
      Contains("$.rules[0].abs"));
  CHECK_THROWS_WITH(
      sb::ParseTolerances(sb::Json::parse(R"({"default": {"rel": 0, "abs": 0}, "rules": [{"abs": 1}]})"), "t"),
      Contains("metric"));
}

TEST_CASE("the results loader is strict", "[compare][schema][bad-input]") {
  sb::Json typo = Summary();
  typo["runs"][0]["metricz"] = typo["runs"][0]["metrics"];
  CHECK_THROWS_WITH(sb::ParseResults(typo, "s.json"), Contains("s.json") && Contains("$.runs[0].metricz"));
  sb::Json text_metric = Summary();
  text_metric["runs"][0]["metrics"]["diverged_count"] = "0";
  CHECK_THROWS_WITH(sb::ParseResults(text_metric, "s.json"), Contains("$.runs[0].metrics.diverged_count"));
  sb::Json twice = Summary();
  twice["runs"].push_back(twice["runs"][0]);
  CHECK_THROWS_WITH(sb::ParseResults(twice, "s.json"), Contains("appears twice"));
  CHECK_THROWS_WITH(sb::ParseResults(sb::Json::parse(R"({"a": 1})"), "s.json"),
                    Contains("not a seatbench results file"));
}

TEST_CASE("schema versions: another major is refused, an older minor migrated", "[compare][schema]") {
  const std::string current =
      std::to_string(sb::kSchemaVersionMajor) + "." + std::to_string(sb::kSchemaVersionMinor);
  CHECK(Summary()["schema_version"] == current);

  sb::Json major = Summary();
  major["schema_version"] = std::to_string(sb::kSchemaVersionMajor + 1) + ".0";
  CHECK_THROWS_WITH(sb::ParseResults(major, "new.json"),
                    Contains("new.json") && Contains("schema version") && Contains("major version"));
  sb::Json newer = Summary();
  newer["schema_version"] = std::to_string(sb::kSchemaVersionMajor) + ".99";
  CHECK_THROWS_WITH(sb::ParseResults(newer, "newer.json"), Contains("newer"));
  sb::Json garbage = Summary();
  garbage["schema_version"] = 1.1;
  CHECK_THROWS_WITH(sb::ParseResults(garbage, "g.json"), Contains("major.minor"));

  // a 1.0 file (no build.host) is migrated to the current minor version; a 1.1 file
  // must have it
  sb::Json v10 = Summary();
  v10["build"].erase("host");
  CHECK_THROWS_WITH(sb::ParseResults(v10, "no-host.json"), Contains("$.build") && Contains("host"));
  v10["schema_version"] = "1.0";
  const sb::ResultsDoc migrated = sb::ParseResults(v10, "old.json");
  CHECK(migrated.schema_version_read == "1.0");
  CHECK(migrated.build["host"] == "unknown");
  CHECK_FALSE(sb::Compare(Set(Summary()), {{"", migrated}}, TestTolerances()).Regressed());
}

TEST_CASE("migrations apply in order from the file's minor version", "[compare][schema]") {
  // a fabricated future: current 1.2, with steps 1.0 → 1.1 and 1.1 → 1.2
  const std::vector<sb::Migration> steps{
      {0, [](sb::Json& d) { d["trail"].push_back("1.0->1.1"); }, "first"},
      {1, [](sb::Json& d) { d["trail"].push_back("1.1->1.2"); }, "second"},
  };
  const sb::Json v10 = {{"schema_version", "1.0"}, {"trail", sb::Json::array()}};
  const sb::Json out = sb::MigrateResults(v10, "f", 1, 2, steps);
  CHECK(out["schema_version"] == "1.2");
  CHECK(out["trail"] == sb::Json::array({"1.0->1.1", "1.1->1.2"}));
  const sb::Json v11 = {{"schema_version", "1.1"}, {"trail", sb::Json::array()}};
  CHECK(sb::MigrateResults(v11, "f", 1, 2, steps)["trail"] == sb::Json::array({"1.1->1.2"}));
  CHECK_THROWS_WITH(sb::MigrateResults({{"schema_version", "1.3"}}, "f", 1, 2, steps), Contains("newer"));
  // the real table covers every minor version below the current one
  for (int m = 0; m < sb::kSchemaVersionMinor; ++m) {
    const auto& table = sb::SchemaMigrations();
    CHECK(std::any_of(table.begin(), table.end(), [m](const sb::Migration& s) { return s.from_minor == m; }));
  }
}

TEST_CASE("the committed baseline and tolerance file load", "[compare][baseline]") {
  const sb::Tolerances tol = sb::LoadTolerancesFile(kRepo + "/results/tolerances.json");
  CHECK(tol.fallback.rel > 0.0);
  const sb::ResultSet baseline = sb::LoadResultSet(kRepo + "/results/baseline");
  for (const auto& job : sb::BaselineJobs()) {
    INFO(job.name);
    REQUIRE(baseline.count(job.name) == 1);
    CHECK_FALSE(baseline.at(job.name).runs.empty());
    for (const auto& run : baseline.at(job.name).runs) CHECK(run.status == "ok");
  }
}

TEST_CASE("compare CLI: exit 0 / 1 / 2", "[compare][cli]") {
  const fs::path dir = Scratch("compare");
  const std::string base = WriteFile(dir / "base.json", Summary().dump(2));
  const std::string same = WriteFile(dir / "same.json", Summary().dump(2));
  const std::string inside = WriteFile(dir / "inside.json", Summary(0.5 * (1 + 0.9e-6)).dump(2));
  const std::string outside = WriteFile(dir / "outside.json", Summary(0.5 * (1 + 1.1e-6)).dump(2));
  const std::string tol = WriteFile(dir / "tol.json", R"({"default": {"rel": 1e-6, "abs": 1e-12}})");
  const std::string t = " --tolerances " + tol;

  auto r = RunCli("compare " + base + " " + same + t);
  CHECK(r.exit_code == 0);
  CHECK_THAT(r.output, Contains("within tolerance") && !Contains("beyond"));
  CHECK(RunCli("compare " + base + " " + inside + t).exit_code == 0);

  const std::string md = (dir / "pr.md").string();
  r = RunCli("compare " + base + " " + outside + t + " --markdown " + md);
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.output, Contains("seat_accel_rms_m_per_s2") && Contains("REGRESSION"));
  CHECK_THAT(sb::ReadTextFile(md), Contains("| paper_road/smc/mr/rep0 | seat_accel_rms_m_per_s2 |"));

  r = RunCli("compare " + base + " " + outside + t + " --json");
  CHECK(r.exit_code == 1);
  const sb::Json j = sb::Json::parse(r.output);
  CHECK(j["verdict"] == "regression");
  CHECK(j["moved"][0]["metric"] == "seat_accel_rms_m_per_s2");

  SECTION("schema mismatch") {
    sb::Json v2 = Summary();
    v2["schema_version"] = "2.0";
    r = RunCli("compare " + base + " " + WriteFile(dir / "v2.json", v2.dump()) + t);
    CHECK(r.exit_code == 2);
    CHECK_THAT(r.output, Contains("v2.json") && Contains("schema version 2.0"));
  }
  SECTION("corrupted and truncated JSON name the file and the byte") {
    const std::string text = Summary().dump(2);
    const std::string truncated = WriteFile(dir / "truncated.json", text.substr(0, text.size() / 2));
    r = RunCli("compare " + base + " " + truncated + t);
    CHECK(r.exit_code == 2);
    CHECK_THAT(r.output, Contains("truncated.json") && Contains("byte"));
    std::string bad = text;
    bad[text.find(':')] = ';';
    r = RunCli("compare " + WriteFile(dir / "corrupt.json", bad) + " " + base + t);
    CHECK(r.exit_code == 2);
    CHECK_THAT(r.output, Contains("corrupt.json") && Contains("byte " + std::to_string(text.find(':') + 1)));
  }
  SECTION("missing input") {
    r = RunCli("compare " + base + " " + (dir / "nowhere").string() + t);
    CHECK(r.exit_code == 2);
    CHECK_THAT(r.output, Contains("nowhere"));
    r = RunCli("compare " + base + " " + same + " --tolerances " + (dir / "no_tol.json").string());
    CHECK(r.exit_code == 2);
    CHECK_THAT(r.output, Contains("no_tol.json"));
  }
}

TEST_CASE("baseline update then compare: bitwise identical on the same binary", "[compare][cli][baseline]") {
  const fs::path dir = Scratch("baseline");
  const std::string base = (dir / "baseline").string();
  const std::string cur = (dir / "current").string();
  const std::string tol = " --tolerances " + kRepo + "/results/tolerances.json";
  auto r = RunCli("baseline update --quiet --out " + base + tol);
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  CHECK_THAT(r.output, Contains("no previous baseline"));
  CHECK(fs::exists(fs::path(base) / "ci" / "summary.json"));
  CHECK(fs::exists(fs::path(base) / "reproduce" / "reproduce.md"));
  // updating again prints the (empty) changes
  r = RunCli("baseline update --quiet --out " + base + tol);
  CHECK(r.exit_code == 0);
  CHECK_THAT(r.output, Contains("changes against the previous baseline") && Contains("bitwise identical"));

  REQUIRE(RunCli("baseline run --quiet --out " + cur).exit_code == 0);
  r = RunCli("compare " + base + " " + cur + " --exact");
  CHECK(r.exit_code == 0);
  CHECK_THAT(r.output, Contains("bitwise identical"));
  r = RunCli("baseline check --quiet --exact --baseline " + base);
  CHECK(r.exit_code == 0);

  // the gate fails on a moved metric, naming it
  sb::Json summary = sb::Json::parse(sb::ReadTextFile(base + "/ci/summary.json"));
  double& v = summary["runs"][1]["metrics"]["seat_vel_rms_m_per_s"].get_ref<double&>();
  v *= 1.01;
  WriteFile(base + "/ci/summary.json", summary.dump(2));
  r = RunCli("baseline check --quiet --baseline " + base + tol);
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.output, Contains("seat_vel_rms_m_per_s") && Contains("ci: "));
}

TEST_CASE("compare groups many moved metrics by scenario, controller and layer, and --all lists each",
          "[compare]") {
  sb::Comparison c;
  for (int rep = 0; rep < 3; ++rep) {
    for (int k = 0; k < 8; ++k) {
      sb::MetricChange m;
      m.run = "ci: paper_road/smc/mr/rep" + std::to_string(rep);
      m.metric = "metric_" + std::to_string(k) + "_m";
      m.baseline = 1.0;
      m.current = 1.0 + 0.01 * (k + 1) * (rep + 1);  // the largest: metric_7 in rep2, +24 %
      c.moved.push_back(m);
    }
  }
  sb::MetricChange other;
  other.run = "ci: hil_sine/passive/mr/rep0";
  other.metric = "stroke_rms_m";
  other.baseline = 2.0;
  other.current = 1.0;
  c.moved.push_back(other);
  REQUIRE(c.moved.size() > sb::kListMovedUpTo);

  const std::string grouped = sb::ComparisonText(c);
  CHECK_THAT(grouped, Contains("25 in 2 groups") && Contains("ci: paper_road/smc/mr") &&
                          Contains("metric_7_m") && Contains("24 %") && Contains("-50 %"));
  CHECK_THAT(grouped, !Contains("metric_3_m"));  // not listed one by one
  CHECK_THAT(sb::ComparisonMarkdown(c), Contains("2 groups"));
  const std::string all = sb::ComparisonText(c, true);
  CHECK_THAT(all, Contains("metrics beyond tolerance (25)") && Contains("metric_3_m") && Contains("rep1"));
}
