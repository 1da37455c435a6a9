// seatbench baseline run | update | check: the committed regression baseline and the CI
// gate. The CI matrix is defined once, in bench/baseline.cpp.
#include <filesystem>
#include <iostream>
#include <memory>
#include <thread>

#include "bench/results/atomic_output.hpp"
#include "bench/regression/baseline.hpp"
#include "bench/cli/cli.hpp"
#include "bench/regression/compare.hpp"

namespace seatbench::bench {

namespace {

// runs the baseline jobs; a diverged run makes the results unusable as a baseline
BaselineRun RunJobsOrThrow(bool quiet, int jobs) {
  BaselineRun run = RunBaseline(quiet ? ProgressFn{} : StderrProgress(), jobs);
  if (run.diverged > 0) {
    std::cerr << run.diverged << " run(s) diverged; their messages:\n";
    for (const auto& [job, doc] : run.results) {
      for (const auto& r : doc.runs) {
        if (r.status != "ok") std::cerr << "  " << job << ": " << r.key.Label() << ": " << r.message << "\n";
      }
    }
  }
  return run;
}

}  // namespace

CliCommand AddBaselineCommand(CLI::App& app) {
  struct State {
    std::string out_dir;
    std::string baseline_dir = kDefaultBaselineDir;
    ComparisonOptions options;
    bool quiet = false;
    int jobs = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  };
  auto st = std::make_shared<State>();
  CLI::App* cmd = app.add_subcommand(
      "baseline",
      "The regression baseline: the CI matrix (paper controllers on paper_road x2 seeds and "
      "hil_sine under mr, and on paper_road under ideal_active, 10 s) and `reproduce` (20 s), "
      "default parameters, seed 1.");
  cmd->require_subcommand(1);

  CLI::App* run = cmd->add_subcommand("run", "Run the baseline jobs into --out (nothing is compared).");
  run->add_option("--out", st->out_dir, "results folder (one subfolder per job)")->required();

  CLI::App* update = cmd->add_subcommand(
      "update", "Regenerate the baseline deliberately: run the jobs, print what changed against the "
                "previous baseline, write --out. Refuses to write when a run diverged (exit 1).");
  update->add_option("--out", st->baseline_dir, "baseline folder")->capture_default_str();
  update->add_option("--tolerances", st->options.tolerances_file,
                     "tolerance file used to report the changes")
      ->capture_default_str();

  CLI::App* check = cmd->add_subcommand(
      "check", "The CI gate: run the jobs and compare them with the baseline. Exit 0 within "
               "tolerance, 1 on a regression, 2 on unusable input.");
  check->add_option("--baseline", st->baseline_dir, "baseline folder")->capture_default_str();
  check->add_option("--out", st->out_dir, "also write the fresh results here");
  AddComparisonOptions(*check, st->options);

  for (CLI::App* sub : {run, update, check}) {
    sub->add_flag("--quiet", st->quiet, "no progress lines");
    sub->add_option("--jobs", st->jobs, "runs simulated in parallel (results do not depend on it)")
        ->check(CLI::Range(1, 256))
        ->capture_default_str();
  }

  return {cmd, [st, run, update]() -> int {
            // the repository's baseline when run from another folder
            if (st->baseline_dir == kDefaultBaselineDir) st->baseline_dir = RepositoryPath(st->baseline_dir);
            if (run->parsed()) {
              const BaselineRun r = RunJobsOrThrow(st->quiet, st->jobs);
              WriteResultsDir(st->out_dir, r.files);
              std::cerr << "wrote " << st->out_dir << "\n";
              return r.diverged > 0 ? 1 : 0;
            }
            if (update->parsed()) {
              const Tolerances tolerances = LoadComparisonTolerances(st->options);
              const BaselineRun r = RunJobsOrThrow(st->quiet, st->jobs);
              if (r.diverged > 0) {
                std::cerr << "baseline not written: a baseline must not contain diverged runs\n";
                return 1;
              }
              std::error_code ec;
              if (std::filesystem::exists(st->baseline_dir, ec) && !std::filesystem::is_empty(st->baseline_dir, ec)) {
                const Comparison changes = Compare(LoadResultSet(st->baseline_dir), r.results, tolerances);
                std::cout << "changes against the previous baseline:\n\n" << ComparisonText(changes);
              } else {
                std::cout << "no previous baseline at " << st->baseline_dir << "\n";
              }
              WriteResultsDir(st->baseline_dir, r.files);
              std::cerr << "wrote " << st->baseline_dir << "; review the changes and commit it\n";
              return 0;
            }
            // check
            const Tolerances tolerances = LoadComparisonTolerances(st->options);
            const ResultSet baseline = LoadResultSet(st->baseline_dir);
            const BaselineRun r = RunJobsOrThrow(st->quiet, st->jobs);
            if (!st->out_dir.empty()) WriteResultsDir(st->out_dir, r.files);
            const int status = ReportComparison(Compare(baseline, r.results, tolerances), st->options);
            if (status != 0 && !st->options.json) {
              std::cout << "\nIf the change is intended: seatbench baseline update, review, commit "
                        << st->baseline_dir << ".\n";
            }
            return status;
          }};
}

}  // namespace seatbench::bench
