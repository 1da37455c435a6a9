// seatbench tune: every controller's gains tuned by the same swarm and budget on training
// seeds, compared with the defaults on held-out seeds.
#include <limits>
#include <memory>

#include "bench/cli/cli.hpp"
#include "bench/jobs/study_jobs.hpp"

namespace seatbench::bench {

CliCommand AddTuneCommand(CLI::App& app) {
  struct State {
    StudyOptions study;
    TuneSpec spec;
  };
  auto st = std::make_shared<State>();
  CLI::App* cmd = app.add_subcommand(
      "tune", "Tune every controller's gains with the same particle swarm and evaluation budget on "
              "training seeds, then compare default and tuned gains on held-out seeds (mean and 95 % "
              "confidence interval of every headline metric, paired t-tests with Holm correction).");
  AddStudyOptions(*cmd, st->study, "results/out/tune", "controllers tuned in parallel");
  TuneSpec& s = st->spec;
  cmd->add_option("--controllers", s.controllers, "controllers to tune (comma separated; default: all)")
      ->delimiter(',');
  cmd->add_option("--scenarios", s.scenarios, "scenario set of training and held-out roads")
      ->delimiter(',')
      ->capture_default_str();
  constexpr int kMany = 1'000'000;
  cmd->add_option("--budget", s.budget, "objective evaluations per controller (particles x iterations)")
      ->check(CLI::Range(2, kMany))
      ->capture_default_str();
  cmd->add_option("--swarm", s.swarm_size, "particles (at most the budget)")
      ->check(CLI::Range(2, kMany))
      ->capture_default_str();
  cmd->add_option("--training-seeds", s.training_seeds, "training roads per scenario")
      ->check(CLI::Range(1, kMany))
      ->capture_default_str();
  cmd->add_option("--holdout-seeds", s.holdout_seeds, "held-out roads per scenario (a confidence interval needs 2)")
      ->check(CLI::Range(2, kMany))
      ->capture_default_str();
  cmd->add_option("--objective", s.objective.metric, "metric minimised (mean over the training runs)")
      ->capture_default_str();
  cmd->add_flag("--relative", s.objective.relative_to_passive,
                "minimise the mean of the metric over 0 V passive's on the same road (the block-mean ratio) "
                "instead of the metric's mean");
  constexpr double kAny = std::numeric_limits<double>::infinity();
  cmd->add_option("--max-stroke", s.objective.max_stroke_m, "working-space limit on stroke_max_abs_m, m")
      ->check(NumberIn(0.0, kAny, true))
      ->capture_default_str();
  cmd->add_option("--max-saturation", s.objective.max_saturation_ratio,
                  "limit on voltage_saturation_ratio (fraction of time at phi_max)")
      ->check(NumberIn(0.0, 1.0, true))
      ->capture_default_str();
  cmd->add_option("--penalty-weight", s.objective.penalty_weight,
                  "objective x (1 + weight x (relative constraint excess + end-stop impacts per run))")
      ->check(NumberIn(0.0, kAny))
      ->capture_default_str();
  return {cmd, [st] { return RunTuneJob(st->study, st->spec); }};
}

}  // namespace seatbench::bench
