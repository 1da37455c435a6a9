// seatbench run and seatbench reproduce: a matrix of runs, Tables 3–5, and the
// comparison with the paper.
#include <algorithm>
#include <iostream>
#include <memory>

#include "bench/cli/cli.hpp"
#include "bench/jobs/matrix_job.hpp"

namespace seatbench::bench {

CliCommand AddRunCommand(CLI::App& app) {
  auto st = std::make_shared<MatrixJobRequest>();
  CLI::App* run = app.add_subcommand(
      "run", "Run a scenario matrix (default: the embedded matrix — the paper's configuration: its five "
             "controllers and seven baselines on the paper road (3 seeds) and the HIL sine, layer mr, 50 s, "
             "plus paper_hil on the emulated bench; and a realistic seat (preset seat, end stops) on ISO 7096 "
             "EM1/3/5/6/8 and ISO 8608 C/D/E roads, 5 seeds x 50 s, judged against the passive frontier), "
             "print the headline (a table per block: the gain over passive with 95 % intervals) and write "
             "summary.json, tables.md (every table), report.html, metrics.csv, runs.csv and one JSON per run.");
  AddJobOptions(*run, st->job, "results/out/run");
  run->add_option("--matrix", st->matrix_file, "scenario matrix file (JSON; see README)")
      ->check(CLI::ExistingFile);
  run->add_option("--controllers", st->selection.controllers, "only these controllers (comma separated): those of the matrix, and any other registered law, "
                  "which joins every block")
      ->delimiter(',');
  run->add_option("--add-controllers", st->selection.add_controllers,
                  "run these registered controllers too, in every block of the matrix (comma separated; "
                  "`seatbench list controllers`)")
      ->delimiter(',');
  run->add_option("--scenarios", st->selection.scenarios, "only these scenarios of the matrix (comma separated)")
      ->delimiter(',');
  run->add_option("--layers", st->selection.layers,
                  "replace every block's layers: ideal_active, ideal_semiactive, mr, hil")
      ->delimiter(',');
  run->add_option("--tune", st->tune_budget,
                  "first tune, in each block with a passive frontier, every law with gains that has no tuned gains "
                  "there (e.g. yours), with this many evaluations and the settings of the block's committed tuned "
                  "laws; it then runs as <law>@tuned beside <law>")
      ->check(CLI::Range(2, 100000));
  run->add_flag_callback(
      "--isolate", [st] { st->isolate = std::max(st->isolate, RunControl::Isolate::kOutsideLaws); },
      "run each run of a plug-in or Python law in a child process: a law that crashes (a signal, abort, exit) "
      "fails its run, named in summary.json, and the job goes on");
  run->add_flag_callback("--isolate-all", [st] { st->isolate = RunControl::Isolate::kAll; },
                         "run every run in a child process of its own, like --isolate");
  run->add_option("--shard", st->shard,
                  "run only shard K of N (0 <= K < N): the road instances of every block with "
                  "index % N == K; combine the shards with `seatbench merge`");
  run->add_option("--resume", st->resume_dir,
                  "finish the job that stopped in this results folder (SIGINT, SIGTERM, SIGKILL, a crash, a full "
                  "disk): run only its missing runs (same matrix, options and parameter files as that job)")
      ->excludes("--out");
  return {run, [st] { return RunMatrixJob(*st); }};
}

CliCommand AddReproduceCommand(CLI::App& app) {
  struct State {
    JobOptions job;
    bool presets = true;
  };
  auto st = std::make_shared<State>();
  CLI::App* reproduce = app.add_subcommand(
      "reproduce", "Compare with the paper: the five controllers on paper_road under the layers "
                   "ideal_active, ideal_semiactive and mr (3 seeds unless --repetitions), the verdict first "
                   "(how many of the paper's values are within tolerance per layer, which embedded preset comes "
                   "closest), then our Tables 3-5 in full beside the paper's values with the gap, and whether "
                   "the paper's ranking holds.");
  AddJobOptions(*reproduce, st->job, "results/out/reproduce");
  reproduce->add_flag("!--no-presets", st->presets,
                      "do not run the same roads under every embedded preset (the verdict's closest preset)");
  return {reproduce, [st] { return RunReproduceJob(st->job, st->presets); }};
}

}  // namespace seatbench::bench
