// The seatbench command: help, and a good run writes a complete results folder (bad input:
// bad_input_test.cpp).
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "tests/bench/cli_runner.hpp"

namespace fs = std::filesystem;
using Catch::Matchers::Contains;
using namespace seatbench::testing;  // RunCli, Scratch, WriteFile, ReadFile (cli_runner.hpp)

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
  // the terminal gets the headline, tables.md every table
  CHECK_THAT(r.output, Contains("Headline") && Contains("smc") && !Contains("Table 4"));
  std::ifstream tables(out / "tables.md");
  const std::string md((std::istreambuf_iterator<char>(tables)), std::istreambuf_iterator<char>());
  CHECK_THAT(md, Contains("## Headline") && Contains("Table 4"));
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

TEST_CASE("a results folder of the user's is refused before the job runs, and left as it was", "[cli][output]") {
  const fs::path dir = Scratch("user_folder");
  const fs::path mine = dir / "mine";
  fs::create_directories(mine);
  WriteFile((mine / "notes.csv").string(), "time_s,z0_m\n0,0\n");
  const CliResult r = RunCli("run --controllers passive --scenarios hil_sine --duration 2 --out " + mine.string());
  INFO(r.output);
  CHECK(r.exit_code == 2);
  CHECK_THAT(r.output, Contains(mine.string()) && Contains("did not write") && Contains("--out"));
  CHECK_THAT(r.output, !Contains("[1/"));  // refused before any run
  CHECK(fs::exists(mine / "notes.csv"));
  CHECK_FALSE(fs::exists(mine / "summary.json"));
  // a folder seatbench wrote is replaced by the next job, an empty one is used
  const fs::path ours = dir / "ours";
  REQUIRE(RunCli("run --controllers passive --scenarios hil_sine --duration 2 --out " + ours.string()).exit_code == 0);
  CHECK(fs::exists(ours / ".seatbench-results"));
  CHECK(RunCli("run --controllers passive --scenarios hil_sine --duration 2 --out " + ours.string()).exit_code == 0);
  const fs::path empty = dir / "empty";
  fs::create_directories(empty);
  CHECK(RunCli("run --controllers passive --scenarios hil_sine --duration 2 --out " + empty.string()).exit_code == 0);
  CHECK(fs::exists(empty / "summary.json"));
}

TEST_CASE("a misspelt command is named, with the nearest one", "[cli]") {
  const CliResult r = RunCli("runn");
  CHECK(r.exit_code == 2);
  CHECK_THAT(r.output, Contains("unknown command 'runn'") && Contains("did you mean 'run'?") && Contains("reproduce"));
  const CliResult far = RunCli("xyzzy");
  CHECK(far.exit_code == 2);
  CHECK_THAT(far.output, Contains("unknown command 'xyzzy'") && !Contains("did you mean"));
  CHECK(RunCli("--version").exit_code == 0);
}

TEST_CASE("compare finds the repository's tolerances from any folder, and names a missing folder first", "[cli]") {
  const fs::path dir = Scratch("elsewhere");
  const fs::path baseline = fs::path(SEATBENCH_TEST_DATA_DIR).parent_path().parent_path() / "results" / "baseline";
  const fs::path before = fs::current_path();
  fs::current_path(dir);  // no results/tolerances.json here
  const CliResult same = RunCli("compare " + baseline.string() + " " + baseline.string());
  const CliResult missing = RunCli("compare " + (dir / "nothing").string() + " " + baseline.string());
  fs::current_path(before);
  INFO(same.output);
  CHECK(same.exit_code == 0);
  CHECK_THAT(same.output, Contains("within tolerance"));
  CHECK(missing.exit_code == 2);
  CHECK_THAT(missing.output, Contains("nothing") && !Contains("tolerances.json"));
}

TEST_CASE("compare --html draws the headline of both sides side by side", "[cli][compare]") {
  const fs::path dir = Scratch("compare_html");
  // one deterministic run per law (no interval): a longer run moves the figures
  const std::string job = "run --controllers passive,smc,skyhook_continuous --scenarios hil_sine --out ";
  REQUIRE(RunCli(job + (dir / "a").string() + " --duration 3").exit_code == 0);
  REQUIRE(RunCli(job + (dir / "b").string() + " --duration 6").exit_code == 0);
  const CliResult same = RunCli("compare " + (dir / "a").string() + " " + (dir / "a").string() + " --html " +
                                (dir / "same.html").string());
  const CliResult other = RunCli("compare " + (dir / "a").string() + " " + (dir / "b").string() + " --html " +
                                 (dir / "other.html").string());
  INFO(same.output << other.output);
  CHECK(same.exit_code == 0);
  CHECK(other.exit_code == 1);  // the metrics moved
  const auto read = [](const fs::path& p) {
    std::ifstream in(p);
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  };
  const std::string s = read(dir / "same.html");
  CHECK_THAT(s, Contains("<h1>seatbench compare</h1>") && Contains("<td>smc</td>") && Contains(" → ") &&
                    Contains("(+0.0)") && Contains("within tolerance"));
  CHECK_THAT(s, !Contains("class=\"moved\""));  // nothing moved
  CHECK_THAT(read(dir / "other.html"), Contains("REGRESSION") && Contains("<td>skyhook_continuous</td>") && Contains("class=\"moved\""));
}

TEST_CASE("compare --html matches groups by block name, whatever the blocks left out", "[cli][compare]") {
  const fs::path dir = Scratch("compare_html_names");
  const std::string matrix = WriteFile(dir / "m.json", R"({"duration_s": 3, "settle_s": 0.5, "repetitions": 1, "blocks": [
    {"name": "first", "controllers": ["passive", "smc"], "scenarios": ["hil_sine"], "layers": ["mr"]},
    {"name": "second", "preset": "seat", "controllers": ["passive", "smc"], "scenarios": ["em1"], "layers": ["mr"]}]})");
  REQUIRE(RunCli("run --matrix " + matrix + " --out " + (dir / "full").string()).exit_code == 0);
  // without the first block, the second is block 0
  REQUIRE(RunCli("run --matrix " + matrix + " --scenarios em1 --out " + (dir / "part").string()).exit_code == 0);
  std::ifstream summary(dir / "part" / "summary.json");
  const nlohmann::json part = nlohmann::json::parse(summary);
  REQUIRE(part.at("blocks").size() == 1);
  CHECK(part.at("blocks")[0].at("name") == "second");
  const CliResult c = RunCli("compare " + (dir / "full").string() + " " + (dir / "part").string() + " --html " +
                             (dir / "c.html").string());
  INFO(c.output);
  std::ifstream in(dir / "c.html");
  const std::string page((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  // the second block's identical runs side by side, unchanged; the first said to be the baseline's only
  const std::size_t second = page.find("<h3>second");
  REQUIRE(second != std::string::npos);
  const std::string table = page.substr(second, page.find("</table>", second) - second);
  CHECK_THAT(table, Contains("<td>smc</td>") && Contains("(+0.0)") && !Contains("new:") && !Contains("removed"));
  CHECK_THAT(page, Contains("first — layer mr: only in the baseline"));
  CHECK_THAT(page, !Contains("only in the current results"));
}

TEST_CASE("any registered law joins every block, and list scenarios shows every built-in and generator", "[cli]") {
  const fs::path dir = Scratch("add_controllers");
  const CliResult r = RunCli("run --scenarios paper_hil,hil_sine --add-controllers skyhook_continuous --duration 2 --out " +
                             (dir / "out").string());
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  CHECK(fs::exists(dir / "out" / "runs" / "paper_hil__skyhook_continuous__hil__rep0.json"));
  CHECK(fs::exists(dir / "out" / "runs" / "hil_sine__skyhook_continuous__mr__rep0.json"));
  const CliResult bad = RunCli("run --add-controllers lqr_magic --out " + (dir / "bad").string());
  CHECK(bad.exit_code == 2);
  CHECK_THAT(bad.output, Contains("--add-controllers: unknown controller 'lqr_magic'") && Contains("lqr_clipped"));
  CHECK_FALSE(fs::exists(dir / "bad"));
  const std::string list = RunCli("list scenarios").output;
  for (const char* s : {"paper_road", "hil_sine", "paper_hil", "iso_C_20", "iso_D_20", "iso_E_20", "chirp", "bump",
                        "em1", "em9"}) {
    CHECK_THAT(list, Contains(std::string("  ") + s + " (generator "));
  }
  for (const char* g : {"bump", "chirp", "csv", "iso7096", "iso_filtered", "iso_harmonic", "paper_ou", "sine"}) {
    CHECK_THAT(list, Contains(std::string("\n  ") + g + " "));
  }
  CHECK_THAT(list, Contains("f_start_hz = 0.5 Hz"));
}

TEST_CASE("the progress line gives no time left until enough runs have completed", "[cli][progress]") {
  const fs::path dir = Scratch("progress_eta");
  const CliResult r = RunCli("run --controllers passive,smc --scenarios hil_sine --duration 1.5 --jobs 1 --out " +
                             (dir / "out").string());
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  const std::size_t first = r.output.find("[1/2]"), second = r.output.find("[2/2]");
  REQUIRE(first != std::string::npos);
  REQUIRE(second != std::string::npos);
  const std::string first_line = r.output.substr(first, r.output.find('\n', first) - first);
  CHECK_THAT(first_line, Contains("estimating the time left") && !Contains("s left"));
  CHECK_THAT(r.output.substr(second, r.output.find('\n', second) - second), Contains("~0.0 s left"));
}

TEST_CASE("a shard's headline says it is a shard's, over partial roads", "[cli][shard]") {
  const fs::path dir = Scratch("shard_headline");
  const CliResult r = RunCli("run --controllers passive,smc --scenarios paper_road --repetitions 2 --duration 1.5 "
                             "--shard 1/2 --out " + (dir / "shard").string());
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  CHECK_THAT(r.output, Contains("Headline of shard 1/2 (partial roads); positive: better than passive"));
  CHECK_THAT(ReadFile(dir / "shard" / "tables.md"), Contains("## Headline of shard 1/2 (partial roads)\n"));
  // the whole job's headline is the plain one
  const CliResult whole = RunCli("run --controllers passive,smc --scenarios hil_sine --duration 1.5 --out " +
                                 (dir / "whole").string());
  CHECK_THAT(whole.output, Contains("Headline (positive: better than passive") && !Contains("Headline of"));
}

// runs.csv without its wall_time_s column (the one figure that differs from run to run)
std::string RunsWithoutWallTime(const std::string& csv) {
  std::string out;
  std::istringstream in(csv);
  std::string line;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::size_t at = 0;
    for (std::size_t comma; (comma = line.find(',', at)) != std::string::npos; at = comma + 1) {
      cells.push_back(line.substr(at, comma - at));
    }
    cells.push_back(line.substr(at));
    REQUIRE(cells.size() > 7);
    cells.erase(cells.begin() + 7);  // block,scenario,controller,layer,repetition,seed,status,wall_time_s,…
    for (const std::string& c : cells) out += c + ",";
    out += "\n";
  }
  return out;
}

// the headline a job printed, without the measured control-cycle latency line
std::string HeadlineOf(const std::string& output) {
  const std::size_t from = output.find("Headline");
  const std::size_t to = output.find("Control cycle (", from);
  return from == std::string::npos ? std::string() : output.substr(from, to - from);
}

TEST_CASE("merge writes the unsharded job's metrics.csv and runs.csv and prints its headline", "[cli][shard]") {
  const fs::path dir = Scratch("merge_csv");
  const std::string matrix = WriteFile(dir / "m.json", R"({"duration_s": 2, "settle_s": 0.5, "repetitions": 3, "blocks": [
    {"name": "sines", "controllers": ["passive", "smc"], "scenarios": ["hil_sine", "paper_road"], "layers": ["mr"]},
    {"name": "bumps", "controllers": ["passive", "skyhook_onoff"], "scenarios": ["bump"], "layers": ["ideal_semiactive"]}]})");
  const CliResult whole = RunCli("run --matrix " + matrix + " --jobs 2 --out " + (dir / "whole").string());
  REQUIRE(whole.exit_code == 0);
  std::string shards;
  for (const char* k : {"0", "1"}) {
    const std::string out = (dir / (std::string("shard") + k)).string();
    REQUIRE(RunCli("run --matrix " + matrix + " --shard " + k + "/2 --out " + out).exit_code == 0);
    shards += " " + out;
  }
  const CliResult merged = RunCli("merge" + shards + " --out " + (dir / "merged").string());
  INFO(merged.output);
  REQUIRE(merged.exit_code == 0);
  CHECK(ReadFile(dir / "merged" / "metrics.csv") == ReadFile(dir / "whole" / "metrics.csv"));
  CHECK_THAT(ReadFile(dir / "merged" / "metrics.csv"), Contains("\nsines,hil_sine,smc,mr,") && Contains("\nbumps,bump,"));
  CHECK(RunsWithoutWallTime(ReadFile(dir / "merged" / "runs.csv")) ==
        RunsWithoutWallTime(ReadFile(dir / "whole" / "runs.csv")));
  REQUIRE_FALSE(HeadlineOf(whole.output).empty());
  CHECK(HeadlineOf(merged.output) == HeadlineOf(whole.output));
}

TEST_CASE("metrics.csv and runs.csv name each run's block, as summary.json does", "[cli][csv]") {
  const fs::path dir = Scratch("csv_block_names");
  const std::string matrix = WriteFile(dir / "m.json", R"({"duration_s": 2, "settle_s": 0.5, "repetitions": 1, "blocks": [
    {"name": "sine, \"quoted\"", "controllers": ["passive", "smc"], "scenarios": ["hil_sine"], "layers": ["mr"]},
    {"name": "bumps", "controllers": ["passive"], "scenarios": ["bump"], "layers": ["mr"]}]})");
  const CliResult r = RunCli("run --matrix " + matrix + " --jobs 1 --out " + (dir / "out").string());
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  const std::string metrics = ReadFile(dir / "out" / "metrics.csv");
  CHECK_THAT(metrics, Contains("\n\"sine, \"\"quoted\"\"\",hil_sine,smc,mr,0,") && Contains("\nbumps,bump,passive,mr,0,"));
  const std::string runs = ReadFile(dir / "out" / "runs.csv");
  CHECK_THAT(runs, Contains("\n\"sine, \"\"quoted\"\"\",hil_sine,passive,mr,0,") && Contains("\nbumps,bump,passive,mr,0,"));
  // filtered, the second block is the first: the same name
  REQUIRE(RunCli("run --matrix " + matrix + " --scenarios bump --out " + (dir / "part").string()).exit_code == 0);
  CHECK_THAT(ReadFile(dir / "part" / "metrics.csv"), Contains("\nbumps,bump,passive,mr,0,") && !Contains("\n0,"));
}

TEST_CASE("baseline run and check take --preset and --params in order, as run does", "[cli][baseline]") {
  const fs::path dir = Scratch("baseline_params");
  const std::string first = WriteFile(dir / "first.json", R"({"controllers": {"smc": {"c1_per_s2": 30, "c2_per_s": 12}}})");
  const std::string second = WriteFile(dir / "second.json", R"({"controllers": {"smc": {"c1_per_s2": 40}}})");
  // --params applied in order after --preset
  const CliResult run = RunCli("baseline run --quiet --preset paper_calibrated --params " + first + " --params " +
                               second + " --out " + (dir / "run").string());
  INFO(run.output);
  REQUIRE(run.exit_code == 0);
  const auto summary = nlohmann::json::parse(ReadFile(dir / "run" / "ci" / "summary.json"));
  const auto& smc = summary.at("parameters").at("controllers").at("smc");
  CHECK(smc.at("c1_per_s2").at("value") == 40.0);
  CHECK(smc.at("c2_per_s").at("value") == 12.0);
  CHECK_THAT(summary.at("parameters").dump(), Contains("paper_calibrated"));
  // against the baseline, --params moves the runs of smc alone, and the hint does not say to update it
  const CliResult moved = RunCli("baseline check --quiet --params " + second);
  CHECK(moved.exit_code == 1);
  CHECK_THAT(moved.output, Contains("/smc/") && Contains("--preset/--params") && !Contains("baseline update"));
  const auto j = nlohmann::json::parse(RunCli("baseline check --quiet --json --params " + second).output);
  REQUIRE_FALSE(j.at("moved").empty());
  for (const auto& m : j.at("moved")) CHECK_THAT(m.at("run").get<std::string>(), Contains("/smc/"));
}

TEST_CASE("compare --only-common compares the runs on both sides and names those left out", "[cli][compare]") {
  const fs::path dir = Scratch("only_common");
  const std::string job = "run --scenarios hil_sine --duration 1.5 --out ";
  REQUIRE(RunCli(job + (dir / "a").string() + " --controllers passive,smc").exit_code == 0);
  REQUIRE(RunCli(job + (dir / "b").string() + " --controllers passive,skyhook_continuous").exit_code == 0);
  const std::string sides = (dir / "a").string() + " " + (dir / "b").string();
  const CliResult all = RunCli("compare " + sides);
  CHECK(all.exit_code == 1);  // smc removed
  CHECK_THAT(all.output, Contains("runs removed (1)") && !Contains("left out"));
  const CliResult common = RunCli("compare " + sides + " --only-common");
  INFO(common.output);
  CHECK(common.exit_code == 0);
  CHECK_THAT(common.output, Contains("1 runs matched") &&
                                Contains("left out (--only-common): 1 run only in the baseline (hil_sine/smc/mr); "
                                         "1 run only in the current results (hil_sine/skyhook_continuous/mr)") &&
                                !Contains("runs removed") && !Contains("runs added"));
  const CliResult json = RunCli("compare " + sides + " --only-common --json");
  const auto j = nlohmann::json::parse(json.output);
  CHECK(j.at("only_common").at("only_in_baseline") == nlohmann::json::array({"hil_sine/smc/mr/rep0"}));
  // nothing in common is unusable input, not a pass
  REQUIRE(RunCli("run --scenarios paper_road --repetitions 1 --duration 1.5 --controllers passive --out " +
                 (dir / "c").string()).exit_code == 0);
  const CliResult none = RunCli("compare " + (dir / "a").string() + " " + (dir / "c").string() + " --only-common");
  CHECK(none.exit_code == 2);
  CHECK_THAT(none.output, Contains("--only-common: no run is on both sides"));
}

TEST_CASE("baseline check --only-common compares the jobs run with a baseline that has more", "[cli][baseline]") {
  const fs::path dir = Scratch("baseline_only_common");
  const fs::path repository = fs::path(SEATBENCH_TEST_DATA_DIR).parent_path().parent_path();
  // a baseline with a job more than the jobs run: removed runs, unless --only-common
  const fs::path baseline = dir / "baseline";
  fs::copy(repository / "results" / "baseline", baseline, fs::copy_options::recursive);
  REQUIRE(RunCli("run --controllers passive --scenarios hil_sine --duration 1.5 --out " + (baseline / "extra").string())
              .exit_code == 0);
  const std::string check = "baseline check --quiet --baseline " + baseline.string();
  const CliResult full = RunCli(check);
  CHECK(full.exit_code == 1);
  CHECK_THAT(full.output, Contains("job missing"));
  const CliResult common = RunCli(check + " --only-common");
  INFO(common.output);
  CHECK(common.exit_code == 0);
  CHECK_THAT(common.output, Contains("left out (--only-common): 1 run only in the baseline (extra: hil_sine/passive/mr); "
                                     "none only in the current results"));
  // with --params: the common runs compared, smc's moved
  const std::string params = WriteFile(dir / "smc.json", R"({"controllers": {"smc": {"c1_per_s2": 40}}})");
  const CliResult moved = RunCli(check + " --only-common --params " + params);
  CHECK(moved.exit_code == 1);
  CHECK_THAT(moved.output, Contains("/smc/") && Contains("left out (--only-common): 1 run only in the baseline"));
}

TEST_CASE("compare of a jobs folder against one results folder exits 2 naming both shapes", "[cli][compare]") {
  const fs::path dir = Scratch("compare_shapes");
  const std::string baseline = (fs::path(SEATBENCH_TEST_DATA_DIR).parent_path().parent_path() / "results" / "baseline").string();
  const std::string one = (dir / "one").string();
  REQUIRE(RunCli("run --controllers passive --scenarios hil_sine --duration 1.5 --out " + one).exit_code == 0);
  const CliResult jobs_first = RunCli("compare " + baseline + " " + one);
  INFO(jobs_first.output);
  CHECK(jobs_first.exit_code == 2);
  CHECK_THAT(jobs_first.output, Contains("BASELINE " + baseline + " is a jobs folder (2 jobs: ci, reproduce), CURRENT " +
                                         one + " is one results folder") &&
                                    Contains("(e.g. " + baseline + "/ci)") && !Contains("job missing"));
  const CliResult one_first = RunCli("compare " + one + "/summary.json " + baseline);
  CHECK(one_first.exit_code == 2);
  CHECK_THAT(one_first.output, Contains("is one results file, CURRENT " + baseline + " is a jobs folder (2 jobs"));
  const CliResult check = RunCli("baseline check --quiet --baseline " + one);
  CHECK(check.exit_code == 2);
  CHECK_THAT(check.output, Contains("--baseline " + one + " is one results folder, the baseline jobs are a jobs folder"));
}
