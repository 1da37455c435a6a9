// seatbench tune: every controller's gains tuned by the same swarm and budget on training
// seeds, compared with the defaults on held-out seeds.
#include <iostream>
#include <memory>

#include "bench/results/atomic_output.hpp"
#include "bench/cli/cli.hpp"
#include "bench/results/results_io.hpp"
#include "bench/studies/tune.hpp"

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
  cmd->add_option("--budget", s.budget, "objective evaluations per controller (particles x iterations)")
      ->capture_default_str();
  cmd->add_option("--swarm", s.swarm_size, "particles (at most the budget)")->capture_default_str();
  cmd->add_option("--training-seeds", s.training_seeds, "training roads per scenario")->capture_default_str();
  cmd->add_option("--holdout-seeds", s.holdout_seeds, "held-out roads per scenario")->capture_default_str();
  cmd->add_option("--objective", s.objective.metric, "metric minimised (mean over the training runs)")
      ->capture_default_str();
  cmd->add_option("--max-stroke", s.objective.max_stroke_m, "working-space limit on stroke_max_abs_m, m")
      ->capture_default_str();
  cmd->add_option("--max-saturation", s.objective.max_saturation_ratio,
                  "limit on voltage_saturation_ratio (fraction of time at phi_max)")
      ->capture_default_str();
  cmd->add_option("--penalty-weight", s.objective.penalty_weight,
                  "objective x (1 + weight x relative constraint excess)")
      ->capture_default_str();
  return {cmd, [st] {
            const Config config = LoadStudyConfig(st->study);
            TuneSpec spec = st->spec;
            spec.layer = ParseLayers({st->study.layer}).front();
            spec.seed = config.seed;
            spec.jobs = st->study.job.jobs;
            const TuneResult result = Tune(config, spec, [](const std::string& line) { std::cerr << line << "\n"; });
            const std::string tables = TuneTables(result, spec);
            std::cout << tables;
            std::vector<std::string> names;
            for (const auto& t : result.controllers) names.push_back(t.name);
            int diverged = 0;
            for (const auto* records : {&result.default_holdout, &result.tuned_holdout}) {
              for (const auto& r : *records) diverged += r.status == RunStatus::kOk ? 0 : 1;
            }
            auto summary = [&](const Config& c, const std::vector<RunRecord>& records) {
              return SummaryJson(DescribeConfig(c, names, spec.scenarios), records).dump(2) + "\n";
            };
            WriteResultsDir(st->study.job.out_dir,
                            {{"tune.json", TuneJson(result, spec).dump(2) + "\n"},
                             {"tuned_params.json", TunedParamsJson(result).dump(2) + "\n"},
                             {"tuned_preset.json", PresetJson(TunedPreset(result, spec)).dump(2) + "\n"},
                             {"tables.md", "# seatbench tune\n\n" + tables},
                             {"holdout_default/summary.json", summary(config, result.default_holdout)},
                             {"holdout_tuned/summary.json", summary(result.tuned_config, result.tuned_holdout)}});
            std::cerr << "wrote " << st->study.job.out_dir
                      << " (seatbench run --params tuned_params.json, or --preset tuned_preset.json)\n";
            if (diverged > 0) std::cerr << diverged << " held-out run(s) diverged; see the summaries\n";
            return diverged > 0 ? 1 : 0;
          }};
}

}  // namespace seatbench::bench
