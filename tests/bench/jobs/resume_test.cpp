// Interrupted matrices and numerical faults, through the real binary: SIGINT after the
// first run keeps the completed runs and writes a summary marked incomplete; `run
// --resume` finishes it and the result equals an uninterrupted run; --resume refuses
// what it cannot finish; a diverged run records where it stopped, the matrix goes on and
// compare counts it as a regression. Atomic writes replace files and folders whole.
// Faults injected at chosen writes (fault_inject.c, preloaded): a job killed by SIGKILL
// before its first run record, mid-way, in a torn record or during the final write is
// finished by --resume (itself killed once), bitwise as the uninterrupted job; a full disk
// stops the job with exit 1 and a folder that resumes; a second writer of a folder is
// refused, naming the first, and a dead writer's lock is taken over.
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <chrono>
#include <filesystem>
#include <string>
#include <thread>

#include "bench/results/atomic_output.hpp"
#include "bench/engine/config.hpp"
#include "bench/results/results_io.hpp"
#include "bench/results/run_journal.hpp"
#include "tests/bench/cli_runner.hpp"

using Catch::Matchers::Contains;
using namespace seatbench::testing;  // RunCli, Scratch, WriteFile (cli_runner.hpp)
namespace fs = std::filesystem;
namespace sb = seatbench::bench;

extern char** environ;

namespace {

// three seeds of the paper road and the (deterministic) HIL sine × three controllers: twelve runs of 4 s,
// in one batch per scenario (with --jobs 1 the second is in flight when the first's progress
// lines appear, and an interrupt stops it)
std::string Matrix(const fs::path& dir, const std::string& controllers = R"("passive", "smc", "backstepping_smc")") {
  return WriteFile(dir / ("matrix" + std::to_string(controllers.size()) + ".json"), R"({"name": "resume", "duration_s": 4, "settle_s": 0.5, "seed": 3,
    "repetitions": 3, "controllers": [)" + controllers + R"(], "scenarios": ["paper_road", "hil_sine"], "layers": ["mr"]})");
}

// starts seatbench with `args` and extra environment entries; its output goes to `log`
pid_t Spawn(const std::vector<std::string>& args, const std::vector<std::string>& env, const fs::path& log) {
  std::vector<std::string> argv_text{SEATBENCH_CLI};
  argv_text.insert(argv_text.end(), args.begin(), args.end());
  std::vector<char*> argv;
  argv.reserve(argv_text.size() + 1);
  for (auto& a : argv_text) argv.push_back(a.data());
  argv.push_back(nullptr);
  std::vector<std::string> env_text(env);
  for (char** e = environ; *e != nullptr; ++e) env_text.emplace_back(*e);
  std::vector<char*> envp;
  envp.reserve(env_text.size() + 1);
  for (auto& e : env_text) envp.push_back(e.data());
  envp.push_back(nullptr);
  posix_spawn_file_actions_t files;
  posix_spawn_file_actions_init(&files);
  posix_spawn_file_actions_addopen(&files, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&files, 1, 2);
  pid_t pid = 0;
  REQUIRE(posix_spawn(&pid, argv[0], &files, nullptr, argv.data(), envp.data()) == 0);
  posix_spawn_file_actions_destroy(&files);
  return pid;
}


// runs seatbench with `args`, output to `log`; sends SIGINT once the log shows the first
// finished run; returns the exit status
int RunAndInterrupt(const std::vector<std::string>& args, const fs::path& log) {
  const pid_t pid = Spawn(args, {}, log);
  // the progress line of the first run: "[1/12] ..."
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  bool started = false;
  while (!started && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
    started = seatbench::bench::ReadTextFile(log.string()).find("[1/") != std::string::npos;
  }
  ::kill(pid, SIGINT);
  int status = 0;
  ::waitpid(pid, &status, 0);
  REQUIRE(started);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// the environment that injects `fault` (ASan insists on coming first among the libraries; the
// shim only wraps write(2))
std::string Fault(const std::string& fault) {
  return std::string("LD_PRELOAD=") + SEATBENCH_FAULT_INJECT + " ASAN_OPTIONS=verify_asan_link_order=0" +
         " SEATBENCH_FAULT=" + fault;
}

std::size_t FilesIn(const fs::path& dir) {
  std::size_t n = 0;
  for (const auto& e : fs::directory_iterator(dir)) n += e.is_regular_file() ? 1 : 0;
  return n;
}

// `run --resume out` finishes the job: `out` is then complete and bitwise the reference `full`,
// with no journal and no lock left
void ResumeToTheEnd(const std::string& run, const fs::path& full, const fs::path& out) {
  const CliResult resumed = RunCli(run + " --resume " + out.string());
  INFO(resumed.output);
  REQUIRE(resumed.exit_code == 0);
  const CliResult same = RunCli("compare --exact " + full.string() + " " + out.string());
  INFO(same.output);
  CHECK(same.exit_code == 0);
  CHECK_THAT(same.output, Contains("12 runs matched"));
  CHECK(sb::LoadResultsFile((out / "summary.json").string()).complete);
  CHECK(FilesIn(out / "runs") == 12);
  CHECK(fs::exists(out / "tables.md"));
  CHECK_FALSE(fs::exists(out / sb::kRunJournal));
  CHECK_FALSE(fs::exists(out.parent_path() / ("." + out.filename().string() + ".lock")));
}

}  // namespace

TEST_CASE("SIGINT keeps the completed runs, and --resume finishes the job as if uninterrupted", "[cli][resume]") {
  const fs::path dir = Scratch("resume");
  const std::string matrix = Matrix(dir);
  const std::string out = (dir / "interrupted").string();
  const int status = RunAndInterrupt({"run", "--matrix", matrix, "--jobs", "1", "--out", out}, dir / "log.txt");
  INFO(sb::ReadTextFile((dir / "log.txt").string()));
  REQUIRE(status == 130);
  CHECK_THAT(sb::ReadTextFile((dir / "log.txt").string()), Contains("--resume " + out));

  // completed runs kept, the others named, no tables of a partial job
  const sb::ResultsDoc partial = sb::LoadResultsFile(out + "/summary.json");
  CHECK_FALSE(partial.complete);
  CHECK_FALSE(partial.runs.empty());
  CHECK(partial.runs.size() + partial.missing_runs.size() == 12);
  REQUIRE_FALSE(partial.missing_runs.empty());
  for (const auto& r : partial.runs) CHECK(fs::exists(out + "/runs/" + r.key.scenario + "__" + r.key.controller + "__mr__rep" + std::to_string(r.key.repetition) + ".json"));
  CHECK(fs::directory_iterator(out + "/runs") != fs::directory_iterator());
  CHECK_FALSE(fs::exists(out + "/tables.md"));
  // compare counts the missing runs
  const CliResult full = RunCli("run --matrix " + matrix + " --jobs 1 --out " + (dir / "full").string());
  REQUIRE(full.exit_code == 0);
  CHECK(RunCli("compare --exact " + (dir / "full").string() + " " + out).exit_code == 1);

  const CliResult resumed = RunCli("run --matrix " + matrix + " --jobs 1 --resume " + out);
  INFO(resumed.output);
  REQUIRE(resumed.exit_code == 0);
  const sb::ResultsDoc done = sb::LoadResultsFile(out + "/summary.json");
  CHECK(done.complete);
  CHECK(done.runs.size() == 12);
  CHECK(fs::exists(out + "/tables.md"));
  // every metric bitwise, the runs in the same order
  const CliResult same = RunCli("compare --exact " + (dir / "full").string() + " " + out);
  INFO(same.output);
  CHECK(same.exit_code == 0);
  const sb::ResultsDoc reference = sb::LoadResultsFile((dir / "full/summary.json").string());
  REQUIRE(reference.runs.size() == done.runs.size());
  for (std::size_t i = 0; i < done.runs.size(); ++i) CHECK(done.runs[i].key == reference.runs[i].key);
  std::size_t files = 0;
  for (const auto& e : fs::directory_iterator(out + "/runs")) files += e.is_regular_file() ? 1 : 0;
  CHECK(files == 12);

  SECTION("a complete folder, another matrix, another seed or no folder: exit 2, named") {
    const CliResult complete = RunCli("run --matrix " + matrix + " --resume " + out);
    CHECK(complete.exit_code == 2);
    CHECK_THAT(complete.output, Contains(out) && Contains("complete"));
    const CliResult none = RunCli("run --matrix " + matrix + " --resume " + (dir / "nowhere").string());
    CHECK(none.exit_code == 2);
    CHECK_THAT(none.output, Contains("nowhere") && Contains("no such folder"));
    const CliResult not_results = RunCli("run --matrix " + matrix + " --resume " + dir.string());
    CHECK(not_results.exit_code == 2);
    // a folder of the user's is not seatbench's to resume (nor to write)
    CHECK_THAT(not_results.output, Contains(dir.string()) && Contains("seatbench did not write"));

    // a fresh interrupted folder, then resumed by other jobs
    const std::string again = (dir / "again").string();
    REQUIRE(RunAndInterrupt({"run", "--matrix", matrix, "--jobs", "1", "--out", again}, dir / "log2.txt") == 130);
    const std::string other = Matrix(dir, R"("passive", "smc")");
    const CliResult other_matrix = RunCli("run --matrix " + other + " --resume " + again);
    CHECK(other_matrix.exit_code == 2);
    CHECK_THAT(other_matrix.output, Contains(again) && Contains("runs differ"));
    const CliResult other_seed = RunCli("run --matrix " + matrix + " --seed 4 --resume " + again);
    CHECK(other_seed.exit_code == 2);
    CHECK_THAT(other_seed.output, Contains("runs differ") && Contains("seed"));
    const CliResult other_duration = RunCli("run --matrix " + matrix + " --duration 3 --resume " + again);
    CHECK(other_duration.exit_code == 2);
    CHECK_THAT(other_duration.output, Contains("parameters differ") && Contains("simulation"));
    const CliResult series = RunCli("run --matrix " + matrix + " --save-series --resume " + again);
    CHECK(series.exit_code == 2);
    CHECK_THAT(series.output, Contains("without --save-series"));
    // refused resumptions leave the folder as it was
    CHECK_FALSE(sb::LoadResultsFile(again + "/summary.json").complete);
  }
}

TEST_CASE("a diverged run records where it stopped, the matrix goes on, compare fails", "[cli][faults]") {
  const fs::path dir = Scratch("faults");
  const std::string matrix = WriteFile(dir / "matrix.json", R"({"name": "faults", "duration_s": 2, "settle_s": 0.5,
    "controllers": ["passive", "smc"], "scenarios": ["paper_road", "hil_sine"], "layers": ["mr"]})");
  const std::string ok = (dir / "ok").string();
  REQUIRE(RunCli("run --matrix " + matrix + " --out " + ok).exit_code == 0);
  // a 2 cm bound: the tyre velocity passes it within milliseconds on both roads; every
  // run still runs and is reported
  const std::string params = WriteFile(dir / "tight.json", R"({"simulation": {"divergence_bound_si": 0.02}})");
  const std::string bad = (dir / "bad").string();
  const CliResult r = RunCli("run --matrix " + matrix + " --params " + params + " --out " + bad);
  INFO(r.output);
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.output, Contains("DIVERGED") && Contains("divergence_bound_si"));

  const sb::Json summary = sb::ParseJsonText(sb::ReadTextFile(bad + "/summary.json"), "summary.json");
  CHECK(summary["complete"] == true);
  REQUIRE(summary["runs"].size() == 4);
  std::vector<std::string> failed;
  for (const auto& run : summary["runs"]) {
    if (run["status"] == "ok") {
      CHECK_FALSE(run.contains("failure"));
      continue;
    }
    failed.push_back(run["scenario"].get<std::string>() + "/" + run["controller"].get<std::string>() + "/mr/rep0");
    const sb::Json& f = run["failure"];
    CHECK(f["time_s"].get<double>() > 0.0);
    CHECK(f["time_s"].get<double>() < 2.0);
    double largest = 0.0;
    for (const auto& v : f["state"]) largest = std::max(largest, std::abs(v.get<double>()));
    CHECK(largest > 0.02);
  }
  CHECK(failed.size() == 4);
  CHECK(summary["failed_runs"] == sb::Json(failed));
  CHECK_THAT(sb::ReadTextFile(bad + "/tables.md"), Contains("## Failed runs") && Contains(failed[0]));
  // the run file carries the failure too
  const sb::ResultsDoc run = sb::LoadResultsFile(bad + "/runs/hil_sine__smc__mr__rep0.json");
  CHECK(run.runs[0].status == "diverged");
  CHECK(run.runs[0].failure.time_s > 0.0);

  const CliResult c = RunCli("compare --exact " + ok + " " + bad);
  CHECK(c.exit_code == 1);
  CHECK_THAT(c.output, Contains("diverged"));
  // a bound outside its range is bad input
  const std::string zero = WriteFile(dir / "zero.json", R"({"simulation": {"divergence_bound_si": 0}})");
  const CliResult z = RunCli("run --matrix " + matrix + " --params " + zero + " --out " + (dir / "z").string());
  CHECK(z.exit_code == 2);
  CHECK_THAT(z.output, Contains("divergence_bound_si") && Contains("(0, inf)"));
  CHECK_FALSE(fs::exists(dir / "z"));
}

TEST_CASE("atomic writes replace a file or a folder whole and leave no temporary behind", "[atomic]") {
  const fs::path dir = Scratch("atomic");
  const std::string file = (dir / "sub" / "a.txt").string();
  sb::WriteFileAtomic(file, "one");
  sb::WriteFileAtomic(file, "two");
  CHECK(sb::ReadTextFile(file) == "two");
  sb::WriteResultsDir((dir / "out").string(), {{"summary.json", "{}"}, {"runs/x.json", "1"}});
  sb::WriteResultsDir((dir / "out").string(), {{"summary.json", "[]"}});
  CHECK(sb::ReadTextFile((dir / "out/summary.json").string()) == "[]");
  CHECK_FALSE(fs::exists(dir / "out/runs"));
  std::size_t entries = 0;
  for (const auto& e : fs::directory_iterator(dir)) {
    CHECK(e.path().filename().string()[0] != '.');
    ++entries;
  }
  CHECK(entries == 2);  // sub, out
  CHECK_THROWS_WITH(sb::WriteFileAtomic((dir / "sub" / "a.txt" / "b").string(), "x"), Contains("a.txt/b"));
}

TEST_CASE("a job killed at any point is finished by --resume, bitwise as if uninterrupted", "[cli][durable]") {
  const fs::path dir = Scratch("durable_kill");
  const std::string matrix = Matrix(dir);
  const std::string run = "run --matrix " + matrix + " --jobs 1";
  const fs::path full = dir / "full";
  REQUIRE(RunCli(run + " --out " + full.string()).exit_code == 0);

  struct Point {
    const char* fault;
    std::size_t records;  // the runs the killed job leaves in its journal
  };
  const Point points[] = {{"kill-before-record:1", 0}, {"kill-before-record:6", 5}, {"tear-record:6", 5},
                          {"kill-at-file:report.html", 12}};
  for (const Point& p : points) {
    DYNAMIC_SECTION(p.fault) {
      const fs::path out = dir / "killed";
      const CliResult killed = RunCli(run + " --out " + out.string(), 600, Fault(p.fault));
      INFO(killed.output);
      CHECK(killed.exit_code == 128 + SIGKILL);
      // the job's identity and the completed runs' records are there
      const sb::ResultsDoc left = sb::LoadResultsFile((out / "summary.json").string());
      CHECK_FALSE(left.complete);
      CHECK(left.missing_runs.size() == 12);
      const sb::JournalContents journal = sb::ReadJournal(out.string());
      CHECK(journal.runs.size() == p.records);
      CHECK(journal.dropped.empty() == (std::string(p.fault).rfind("tear", 0) != 0));

      if (!journal.dropped.empty()) {
        // the torn record is dropped, and said, by the next resume
        const CliResult said = RunCli(run + " --resume " + out.string(), 600, Fault("kill-before-record:1"));
        CHECK(said.exit_code == 128 + SIGKILL);
        CHECK_THAT(said.output, Contains("dropped") && Contains(sb::kRunJournal) && Contains("runs again"));
        CHECK(sb::ReadJournal(out.string()).dropped.empty());
      }
      if (p.records < 12) {
        // a resume killed in turn, before its second record
        const CliResult again = RunCli(run + " --resume " + out.string(), 600, Fault("kill-before-record:2"));
        INFO(again.output);
        CHECK(again.exit_code == 128 + SIGKILL);
        CHECK(sb::ReadJournal(out.string()).runs.size() == p.records + 1);
      }
      ResumeToTheEnd(run, full, out);
    }
  }
}

TEST_CASE("a full disk stops the job with exit 1, naming the space needed, and the folder resumes", "[cli][durable]") {
  const fs::path dir = Scratch("durable_enospc");
  const std::string matrix = Matrix(dir);
  const std::string run = "run --matrix " + matrix + " --jobs 1";
  const fs::path full = dir / "full";
  REQUIRE(RunCli(run + " --out " + full.string()).exit_code == 0);
  const fs::path out = dir / "full_disk";
  const CliResult stopped = RunCli(run + " --out " + out.string(), 600, Fault("enospc-at-record:4"));
  INFO(stopped.output);
  CHECK(stopped.exit_code == 1);
  CHECK_THAT(stopped.output, Contains("disk is full") && Contains(out.string()) && Contains("MB are free") &&
                                 Contains("needs about") && Contains("--resume " + out.string()));
  CHECK_THAT(stopped.output, Contains("keeps the 3 of 12 runs"));
  // whole records only: the one the disk refused is not half there
  const sb::JournalContents journal = sb::ReadJournal(out.string());
  CHECK(journal.runs.size() == 3);
  CHECK(journal.dropped.empty());
  ResumeToTheEnd(run, full, out);
}

TEST_CASE("one writer per results folder: a second is refused naming the first, a dead one's lock taken over", "[cli][durable]") {
  const fs::path dir = Scratch("durable_lock");
  const std::string matrix = Matrix(dir);
  const fs::path out = dir / "out";
  const fs::path lock = dir / ".out.lock";
  // the first writer stops itself before its second record, holding the folder
  const pid_t first = Spawn({"run", "--matrix", matrix, "--jobs", "1", "--out", out.string()},
                            {"LD_PRELOAD=" + std::string(SEATBENCH_FAULT_INJECT), "ASAN_OPTIONS=verify_asan_link_order=0",
                             "SEATBENCH_FAULT=stop-before-record:2"},
                            dir / "first.log");
  int status = 0;
  REQUIRE(::waitpid(first, &status, WUNTRACED) == first);
  REQUIRE(WIFSTOPPED(status));
  REQUIRE(fs::exists(lock));

  const std::string pid = "pid " + std::to_string(first);
  const CliResult second = RunCli("run --matrix " + matrix + " --jobs 1 --out " + out.string());
  INFO(second.output);
  CHECK(second.exit_code == 2);
  CHECK_THAT(second.output, Contains("another seatbench is writing") && Contains(pid) && Contains("--out " + out.string()));
  const CliResult resume = RunCli("run --matrix " + matrix + " --jobs 1 --resume " + out.string());
  CHECK(resume.exit_code == 2);
  CHECK_THAT(resume.output, Contains(pid));
  fs::create_directories(dir / "shard");
  const CliResult merge = RunCli("merge " + (dir / "shard").string() + " --out " + out.string());
  CHECK(merge.exit_code == 2);
  CHECK_THAT(merge.output, Contains(pid));
  // the first writer's folder is as it left it
  CHECK(sb::ReadJournal(out.string()).runs.size() == 1);

  // killed, it leaves its lock file; the next writer takes it over and says so
  ::kill(first, SIGKILL);
  REQUIRE(::waitpid(first, &status, 0) == first);
  REQUIRE(fs::exists(lock));
  const CliResult taken = RunCli("run --matrix " + matrix + " --jobs 1 --resume " + out.string());
  INFO(taken.output);
  REQUIRE(taken.exit_code == 0);
  CHECK_THAT(taken.output, Contains("took over the folder's lock from " + pid) && Contains("no longer runs"));
  CHECK_FALSE(fs::exists(lock));
  CHECK(sb::LoadResultsFile((out / "summary.json").string()).complete);

  // a file of the user's where the lock goes is neither rewritten nor removed
  WriteFile(dir / ".mine.lock", "my notes\n");
  const CliResult mine = RunCli("run --matrix " + matrix + " --jobs 1 --out " + (dir / "mine").string());
  CHECK(mine.exit_code == 2);
  CHECK_THAT(mine.output, Contains("is not a seatbench lock"));
  CHECK(sb::ReadTextFile((dir / ".mine.lock").string()) == "my notes\n");
  CHECK_FALSE(fs::exists(dir / "mine"));
}
