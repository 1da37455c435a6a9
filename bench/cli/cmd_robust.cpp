// seatbench robust: Monte Carlo over plant and damper parameters, every controller on the
// same road per sample, metric spreads and worst cases.
#include <iostream>
#include <memory>

#include "bench/results/atomic_output.hpp"
#include "bench/cli/cli.hpp"
#include "bench/studies/robust.hpp"

namespace seatbench::bench {

CliCommand AddRobustCommand(CLI::App& app) {
  struct State {
    StudyOptions study;
    std::string distributions_file;
    RobustSpec spec;
  };
  auto st = std::make_shared<State>();
  CLI::App* cmd = app.add_subcommand(
      "robust", "Monte Carlo robustness: draw plant and damper parameters (default: m_s 55-110 kg, "
                "stiffnesses +-15 %, damping and MR damper coefficients +-10 %), run every controller "
                "on the same road per sample, and report each metric's median, 5-95 % and worst case.");
  AddStudyOptions(*cmd, st->study, "results/out/robust", "samples run in parallel");
  RobustSpec& s = st->spec;
  cmd->add_option("--distributions", st->distributions_file,
                  "JSON file of parameter distributions over the defaults (see README)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--controllers", s.controllers, "controllers (comma separated; default: all)")->delimiter(',');
  cmd->add_option("--scenario", s.scenario, "the road every sample runs on")->capture_default_str();
  cmd->add_option("--samples", s.samples, "parameter samples")->capture_default_str();
  return {cmd, [st] {
            const Config config = LoadStudyConfig(st->study);
            RobustSpec spec = st->spec;
            spec.layer = ParseLayers({st->study.layer}).front();
            spec.seed = config.seed;
            spec.jobs = st->study.job.jobs;
            const auto distributions = st->distributions_file.empty()
                                           ? DefaultDistributions(config)
                                           : LoadDistributionFile(st->distributions_file, config);
            const RobustResult result =
                RunRobust(config, spec, distributions, [](const std::string& line) { std::cerr << line << "\n"; });
            const std::string tables = RobustTables(result, spec);
            std::cout << tables;
            WriteResultsDir(st->study.job.out_dir, {{"robust.json", RobustJson(result, spec).dump(2) + "\n"},
                                                    {"tables.md", "# seatbench robust\n\n" + tables}});
            std::cerr << "wrote " << st->study.job.out_dir << "\n";
            int diverged = 0;
            for (const auto& [name, count] : result.diverged) diverged += count;
            return diverged > 0 ? 1 : 0;
          }};
}

}  // namespace seatbench::bench
