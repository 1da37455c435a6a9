// What a user has on disk is never seatbench's to delete or to write over, and no input takes
// it outside --out or holds it forever: each writing command pointed at a user's folder or
// file, run and matrix names that try to leave --out, merge onto its own shard, inputs that
// never end (/dev/zero, a FIFO), a frontier at the top of its range, and an unwritable --out
// found before the first run. The real binary, as a user meets it.
#include <sys/stat.h>
#include <sys/types.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <filesystem>
#include <iterator>
#include <map>
#include <sstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "tests/bench/cli_runner.hpp"

namespace fs = std::filesystem;
using Catch::Matchers::Contains;
using namespace seatbench::testing;  // RunCli, Scratch, WriteFile, ReadFile (cli_runner.hpp)

namespace {

// every path below `dir` with its content ("" for a folder), to see that nothing changed
std::map<std::string, std::string> Tree(const fs::path& dir) {
  std::map<std::string, std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    out[fs::relative(e.path(), dir).string()] = e.is_regular_file() ? ReadFile(e.path()) : "";
  }
  return out;
}

// the committed baseline, from whatever folder CTest runs in
std::string Baseline() {
  return (fs::path(SEATBENCH_TEST_DATA_DIR).parent_path().parent_path() / "results" / "baseline").string();
}

const std::string kQuick = "run --controllers passive --scenarios hil_sine --duration 2 --jobs 1";

// the command stopped before doing anything: its output is the error (and warnings) alone
bool RefusedAtOnce(const std::string& output) {
  std::istringstream lines(output);
  std::string line;
  int errors = 0;
  while (std::getline(lines, line)) {
    if (line.rfind("error: ", 0) == 0) {
      ++errors;
    } else if (line.rfind("warning: ", 0) != 0 && !line.empty()) {
      // a message may wrap onto lines of its own only after its "error: " line
      if (errors == 0) return false;
    }
  }
  return errors == 1;
}

}  // namespace

TEST_CASE("a user's folder survives every command that writes a file where it stands", "[cli][user-data]") {
  const fs::path dir = Scratch("user_file_targets");
  const fs::path d = dir / "mine";
  fs::create_directories(d / "deeper");
  WriteFile(d / "notes.txt", "keep me");
  WriteFile(d / "deeper" / "data.csv", "1,2,3\n");
  const auto before = Tree(d);
  const std::string b = Baseline();
  for (const std::string& args : {"compare " + b + " " + b + " --markdown " + d.string(),
                                  "compare " + b + " " + b + " --html " + d.string(),
                                  "damper synth --duration 0.1 --out " + d.string(),
                                  "history append " + b + " --file " + d.string()}) {
    INFO("seatbench " << args);
    const CliResult r = RunCli(args);
    INFO(r.output);
    CHECK(r.exit_code == 2);
    CHECK_THAT(r.output, Contains(d.string()) && Contains("folder"));
    REQUIRE(fs::is_directory(d));
    CHECK(Tree(d) == before);
  }
  fs::remove_all(dir);
}

TEST_CASE("a folder of the user's is replaced only when seatbench's own marker says it wrote it", "[cli][user-data]") {
  const fs::path dir = Scratch("user_results_targets");
  // a folder with a summary.json of the user's own (and one in a sub-folder), no marker
  const fs::path u = dir / "study";
  fs::create_directories(u / "old");
  WriteFile(u / "summary.json", R"({"mine": true})");
  WriteFile(u / "old" / "summary.json", R"({"mine": true})");
  WriteFile(u / "precious.txt", "keep me");
  const auto before = Tree(u);
  // a rig file for identify, and an empty folder standing in for a shard
  const std::string rig = (dir / "rig.csv").string();
  REQUIRE(RunCli("damper synth --duration 0.5 --excitation random --band 0.5,10 --amplitude 0.005 --out " + rig)
              .exit_code == 0);
  fs::create_directories(dir / "shard");
  const std::string out = " --out " + u.string();
  for (const std::string& args :
       {kQuick + out, "identify --model tanh " + rig + out, "realtime --duration 2 --no-mlock" + out,
        "merge " + (dir / "shard").string() + out, "baseline run --jobs 1" + out,
        "tune --controllers skyhook_continuous --duration 2 --budget 4" + out,
        "robust --controllers passive --duration 2 --samples 2" + out}) {
    INFO("seatbench " << args);
    const CliResult r = RunCli(args);
    INFO(r.output);
    CHECK(r.exit_code == 2);
    CHECK_THAT(r.output, Contains(u.string()) && Contains("seatbench did not write"));
    CHECK(RefusedAtOnce(r.output));  // before the first run or fit
    CHECK(Tree(u) == before);
  }
  // a marker that is not seatbench's: its content is checked, not only its name
  WriteFile(u / ".seatbench-results", "my own notes\n");
  const CliResult fake = RunCli(kQuick + out);
  CHECK(fake.exit_code == 2);
  CHECK_THAT(fake.output, Contains("seatbench did not write"));
  CHECK(fs::exists(u / "precious.txt"));
  // a symbolic link is not followed into the folder it names
  const fs::path link = dir / "link";
  fs::create_directory_symlink(u, link);
  const CliResult linked = RunCli(kQuick + " --out " + link.string());
  CHECK(linked.exit_code == 2);
  CHECK_THAT(linked.output, Contains("symbolic link"));
  CHECK(fs::exists(u / "precious.txt"));
  // a job resumed into it is refused there too, before any run
  const CliResult resumed = RunCli(kQuick + " --resume " + u.string());
  CHECK(resumed.exit_code == 2);
  CHECK_THAT(resumed.output, Contains(u.string()));
  CHECK(RefusedAtOnce(resumed.output));
  CHECK(fs::exists(u / "precious.txt"));
  // seatbench's own folder is replaced whole, as documented
  const fs::path mine = dir / "results";
  REQUIRE(RunCli(kQuick + " --out " + mine.string()).exit_code == 0);
  WriteFile(mine / "stray.txt", "left in a results folder");
  REQUIRE(RunCli(kQuick + " --out " + mine.string()).exit_code == 0);
  CHECK_FALSE(fs::exists(mine / "stray.txt"));
  CHECK(fs::exists(mine / "summary.json"));
  // and no temporary is left beside any of them
  for (const auto& e : fs::directory_iterator(dir)) CHECK(e.path().filename().string().find(".tmp-") == std::string::npos);
  fs::remove_all(dir);
}

TEST_CASE("no scenario name leaves --out, collides or is found too long after the runs", "[cli][user-data]") {
  const fs::path dir = Scratch("user_names");
  const fs::path work = dir / "a" / "b";
  fs::create_directories(work);
  const fs::path out = work / "out";
  const auto matrix = [&](const std::string& scenarios, const std::string& names) {
    return WriteFile(work / "m.json", R"({"duration_s": 2, "blocks": [{"controllers": ["passive"], "scenarios": )" +
                                          names + R"(, "layers": ["mr"]}], "scenarios": )" + scenarios + "}");
  };
  const std::string sine = R"({"generator": "sine"})";
  const std::string long_name(130, 'r');
  struct Case {
    std::string what, scenarios, names;
    std::vector<std::string> expect;
  };
  const std::vector<Case> cases{
      {"a parent path", R"({"../../x": )" + sine + "}", R"(["../../x"])",
       {R"($.scenarios["../../x"])", "must start with a letter or a digit", "characters of A-Z a-z 0-9 _ . + -"}},
      {"a sub-folder", R"({"a/b": )" + sine + "}", R"(["a/b"])", {R"($.scenarios["a/b"])", "may hold only"}},
      {"names equal up to a NUL", R"({"p\u0000one": )" + sine + R"(, "p\u0000two": )" + sine + "}",
       R"(["p\u0000one", "p\u0000two"])", {"p\\x00one", "may hold only"}},
      {"the run file separator", R"({"a__b": )" + sine + "}", R"(["a__b"])", {"\"__\""}},
      {"a name too long for a file name", "{\"" + long_name + "\": " + sine + "}", "[\"" + long_name + "\"]",
       {"130 characters long, above 120"}},
      {"a swept value with a blank", R"({"s": {"generator": "sine", "sweep": {"frequency_hz": ["1 2"]}}})",
       R"(["s"])", {"$.scenarios.s.sweep", "'s_1 2'"}},
  };
  for (const Case& c : cases) {
    INFO(c.what);
    const std::string m = matrix(c.scenarios, c.names);
    const CliResult r = RunCli("run --out " + out.string() + " --matrix " + m);
    INFO(r.output);
    CHECK(r.exit_code == 2);
    for (const auto& e : c.expect) CHECK_THAT(r.output, Contains(e));
    CHECK(RefusedAtOnce(r.output));
    // nothing anywhere: not at --out, not above it
    CHECK_FALSE(fs::exists(out));
    CHECK(Tree(dir).size() == 3);  // a, a/b, a/b/m.json
  }
  fs::remove_all(dir);
}

TEST_CASE("merge refuses an --out that is, holds or lies in one of its shards", "[cli][user-data]") {
  const fs::path dir = Scratch("user_merge");
  const std::string job = kQuick + " --scenarios paper_road --repetitions 2";
  const fs::path s0 = dir / "s0", s1 = dir / "s1";
  REQUIRE(RunCli(job + " --shard 0/2 --out " + s0.string()).exit_code == 0);
  REQUIRE(RunCli(job + " --shard 1/2 --out " + s1.string()).exit_code == 0);
  const auto before = Tree(s0);
  for (const fs::path& out : {s0, s0 / "merged", dir}) {
    INFO("--out " << out);
    const CliResult r = RunCli("merge " + s0.string() + " " + s1.string() + " --out " + out.string());
    INFO(r.output);
    CHECK(r.exit_code == 2);
    CHECK_THAT(r.output, Contains("would replace the shard's results"));
    CHECK(Tree(s0) == before);
  }
  CHECK(RunCli("merge " + s0.string() + " " + s1.string() + " --out " + (dir / "merged").string()).exit_code == 0);
  fs::remove_all(dir);
}

TEST_CASE("inputs that never end or never arrive are refused at once", "[cli][user-data]") {
  const fs::path dir = Scratch("user_endless");
  const std::string out = (dir / "out").string();
  const std::string fifo = (dir / "params.fifo").string();
  REQUIRE(::mkfifo(fifo.c_str(), 0600) == 0);
  const std::string b = Baseline();
  struct Case {
    std::string args;
    std::vector<std::string> expect;
  };
  const std::vector<Case> cases{
      {kQuick + " --out " + out + " --params /dev/zero", {"/dev/zero", "is a device"}},
      {kQuick + " --out " + out + " --params " + fifo, {fifo, "FIFO"}},
      {"compare " + b + " " + b + " --tolerances /dev/zero", {"/dev/zero", "is a device"}},
      {"compare /dev/zero " + b, {"/dev/zero"}},
      {"damper synth --duration 0.1 --out " + out + " --model-params /dev/zero", {"/dev/zero", "is a device"}},
      {"history show --file /dev/zero", {"/dev/zero", "is a device"}},
      {"history show --file " + fifo, {fifo, "FIFO"}},
  };
  for (const Case& c : cases) {
    INFO("seatbench " << c.args);
    const CliResult r = RunCli(c.args, 30);
    INFO(r.output);
    CHECK(r.exit_code == 2);
    for (const auto& e : c.expect) CHECK_THAT(r.output, Contains(e));
    CHECK_FALSE(fs::exists(out));
  }
  // a 20 MB number is not echoed back whole
  std::string digits;
  digits.resize(20'000'000, '7');
  const std::string big = WriteFile(dir / "big.json", R"({"plant": {"m_s_kg": )" + digits + "}}");
  digits.clear();
  const CliResult r = RunCli(kQuick + " --out " + out + " --params " + big, 60);
  CHECK(r.exit_code == 2);
  CHECK_THAT(r.output, Contains("big.json"));
  CHECK(r.output.size() < 4000);
  fs::remove_all(dir);
}

TEST_CASE("an --out that cannot be written is refused before the first run", "[cli][user-data]") {
  const fs::path dir = Scratch("user_unwritable");
  const std::string file = WriteFile(dir / "a_file", "x");
  for (const std::string& out : {file + "/out", std::string("/proc/seatbench_out")}) {
    INFO("--out " << out);
    const CliResult r = RunCli(kQuick + " --out " + out);
    INFO(r.output);
    CHECK(r.exit_code == 2);
    CHECK_THAT(r.output, Contains(out));
    CHECK(RefusedAtOnce(r.output));
  }
  CHECK(ReadFile(file) == "x");
  // '.', '..' and a folder's name where a file goes
  for (const std::string& args : {kQuick + " --out .", kQuick + " --out " + (dir / "x" / "..").string(),
                                  "damper synth --duration 0.1 --out " + (dir / "y/").string()}) {
    INFO("seatbench " << args);
    const CliResult r = RunCli(args);
    CHECK(r.exit_code == 2);
    CHECK(RefusedAtOnce(r.output));
  }
  CHECK_FALSE(fs::exists(dir / "y"));
  // a trailing separator names the folder itself, replaced as any results folder
  const std::string slash = (dir / "res").string() + "/";
  REQUIRE(RunCli(kQuick + " --out " + slash).exit_code == 0);
  REQUIRE(RunCli(kQuick + " --out " + slash).exit_code == 0);
  CHECK(fs::exists(dir / "res" / "summary.json"));
  CHECK(std::distance(fs::directory_iterator(dir), fs::directory_iterator{}) == 2);  // a_file, res
  fs::remove_all(dir);
}

TEST_CASE("a frontier at the top of its range runs, and its run files do not grow with it", "[cli][user-data][frontier]") {
  const fs::path dir = Scratch("user_frontier");
  const auto job = [&](int points) {
    const std::string m = WriteFile(dir / ("f" + std::to_string(points) + ".json"),
                                    R"({"duration_s": 1, "settle_s": 0.5, "blocks": [{"controllers": ["passive", "skyhook_onoff"],
                                        "scenarios": ["hil_sine"], "layers": ["mr"], "frontier": )" +
                                        std::to_string(points) + "}]}");
    fs::path out = dir / ("out" + std::to_string(points));
    const CliResult r = RunCli("run --jobs 2 --matrix " + m + " --out " + out.string());
    INFO(r.output);
    REQUIRE(r.exit_code == 0);
    return out;
  };
  const fs::path small = job(3), top = job(201);
  const auto summary = nlohmann::json::parse(ReadFile(top / "summary.json"));
  CHECK(summary.at("runs").size() == 202);  // 201 passive settings and the law
  // a run's file describes its own controller and scenario, whatever the frontier's size
  const std::string name = "runs/hil_sine__skyhook_onoff__mr__rep0.json";
  const auto a = nlohmann::json::parse(ReadFile(small / name)), b = nlohmann::json::parse(ReadFile(top / name));
  CHECK(a.at("parameters") == b.at("parameters"));
  CHECK(b.at("parameters").at("controllers").size() == 1);
  CHECK(b.at("parameters").at("scenarios").size() == 1);
  fs::remove_all(dir);
}

TEST_CASE("a data file's name reaches no figure script and no path: identify cleans it", "[cli][user-data]") {
  const fs::path dir = Scratch("user_identify_names");
  const fs::path rig = dir / "x'; system('touch pwned'); a='.csv";
  REQUIRE(RunCli("damper synth --duration 0.5 --excitation random --band 0.5,10 --amplitude 0.005 --out \"" +
                 rig.string() + "\"").exit_code == 0);
  const fs::path out = dir / "id";
  const CliResult r = RunCli("identify --model tanh --out " + out.string() + " \"" + rig.string() + "\"", 300);
  INFO(r.output);
  CHECK(r.exit_code == 0);
  CHECK_FALSE(fs::exists(dir / "pwned"));
  CHECK_FALSE(fs::exists(fs::current_path() / "pwned"));
  REQUIRE(fs::is_directory(out / "loops"));
  for (const auto& e : fs::directory_iterator(out / "loops")) {
    const std::string name = e.path().filename().string();
    CHECK(name.find_first_not_of("ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789_.+-") == std::string::npos);
  }
  fs::remove_all(dir);
}

TEST_CASE("files and folders seatbench writes keep the user's umask", "[cli][user-data]") {
  const fs::path dir = Scratch("user_umask");
  const mode_t before = ::umask(077);
  const CliResult synth = RunCli("damper synth --duration 0.1 --out " + (dir / "rig.csv").string());
  const CliResult run = RunCli(kQuick + " --out " + (dir / "out").string());
  ::umask(before);
  REQUIRE(synth.exit_code == 0);
  REQUIRE(run.exit_code == 0);
  const auto mode = [](const fs::path& p) { return fs::status(p).permissions() & fs::perms::all; };
  CHECK(mode(dir / "rig.csv") == (fs::perms::owner_read | fs::perms::owner_write));
  CHECK(mode(dir / "out") == fs::perms::owner_all);
  CHECK(mode(dir / "out" / "summary.json") == (fs::perms::owner_read | fs::perms::owner_write));
  fs::remove_all(dir);
}

TEST_CASE("a frontier of any size ends at phi_max itself, not one rounding above it", "[cli][user-data][frontier]") {
  const fs::path dir = Scratch("user_frontier_phi");
  const std::string params = WriteFile(dir / "phi.json", R"({"damper": {"phi_max_v": 1.6}})");
  const std::string m = WriteFile(dir / "m.json", R"({"duration_s": 1, "settle_s": 0.5, "blocks": [{"controllers": ["passive"],
                                                      "scenarios": ["hil_sine"], "layers": ["mr"], "frontier": 4}]})");
  const CliResult r = RunCli("run --jobs 1 --matrix " + m + " --params " + params + " --out " + (dir / "out").string());
  INFO(r.output);
  CHECK(r.exit_code == 0);
  CHECK(fs::exists(dir / "out" / "runs" / "hil_sine__passive@1.6V__mr__rep0.json"));
  // a matrix's passive voltage is judged against the job's damper (--params), not the default
  const std::string high = WriteFile(dir / "high.json", R"({"damper": {"phi_max_v": 3}})");
  const std::string m2 = WriteFile(dir / "m2.json", R"({"duration_s": 1, "settle_s": 0.5, "controllers": ["passive@2.8V"],
                                                       "scenarios": ["hil_sine"], "layers": ["mr"]})");
  CHECK(RunCli("run --jobs 1 --matrix " + m2 + " --params " + high + " --out " + (dir / "out2").string()).exit_code == 0);
  const CliResult low = RunCli("run --jobs 1 --matrix " + m2 + " --out " + (dir / "out3").string());
  CHECK(low.exit_code == 2);
  CHECK_THAT(low.output, Contains("passive@2.8V") && Contains("above damper.phi_max_v = 2.5 V"));
  CHECK(RefusedAtOnce(low.output));
  fs::remove_all(dir);
}

TEST_CASE("without renameat2's flags (NFS, CIFS, 9p) a results folder is still written and replaced", "[cli][user-data]") {
  const fs::path dir = Scratch("user_plain_rename");
  // ASan insists on coming first among the libraries; the shim only replaces one libc call
  const std::string env = std::string("LD_PRELOAD=") + SEATBENCH_NO_RENAMEAT2 + " ASAN_OPTIONS=verify_asan_link_order=0";
  const fs::path out = dir / "out";
  REQUIRE(RunCli(kQuick + " --out " + out.string(), 600, env).exit_code == 0);
  WriteFile(out / "stray.txt", "left in a results folder");
  const CliResult again = RunCli(kQuick + " --out " + out.string(), 600, env);
  INFO(again.output);
  REQUIRE(again.exit_code == 0);
  CHECK(fs::exists(out / "summary.json"));
  CHECK_FALSE(fs::exists(out / "stray.txt"));
  // a user's folder is refused all the same
  fs::create_directories(dir / "mine");
  WriteFile(dir / "mine" / "notes.txt", "keep me");
  CHECK(RunCli(kQuick + " --out " + (dir / "mine").string(), 600, env).exit_code == 2);
  CHECK(ReadFile(dir / "mine" / "notes.txt") == "keep me");
  CHECK(std::distance(fs::directory_iterator(dir), fs::directory_iterator{}) == 2);  // out, mine
  fs::remove_all(dir);
}
