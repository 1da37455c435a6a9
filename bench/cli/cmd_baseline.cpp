// seatbench baseline run | update | check: the committed regression baseline and the CI
// gate. The CI matrix is defined once, in bench/baseline.cpp.
#include <algorithm>
#include <memory>
#include <thread>

#include "bench/cli/cli.hpp"

namespace seatbench::bench {

CliCommand AddBaselineCommand(CLI::App& app) {
  struct State {
    std::string out_dir;
    std::string baseline_dir = kDefaultBaselineDir;
    JobSettings settings;  // run, check: --preset, --params over the embedded defaults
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

  for (CLI::App* sub : {run, check}) {
    AddParameterOptions(*sub, st->settings.preset, st->settings.params_files,
                        "JSON parameter file over the embedded defaults (the jobs keep their durations)");
  }
  for (CLI::App* sub : {run, update, check}) {
    sub->add_flag("--quiet", st->quiet, "no progress lines");
    sub->add_option("--jobs", st->jobs, "runs simulated in parallel (results do not depend on it)")
        ->check(CLI::Range(1, 256))
        ->capture_default_str();
  }

  return {cmd, [st, run, update]() -> int {
            if (run->parsed()) return RunBaselineJob(st->out_dir, st->settings, st->quiet, st->jobs);
            if (update->parsed()) return UpdateBaselineJob(st->baseline_dir, st->options, st->quiet, st->jobs);
            return CheckBaselineJob(st->baseline_dir, st->out_dir, st->settings, st->options, st->quiet, st->jobs);
          }};
}

}  // namespace seatbench::bench
