// seatbench robust: Monte Carlo over plant and damper parameters, every controller on the
// same road per sample, metric spreads and worst cases.
#include <memory>

#include "bench/cli/cli.hpp"
#include "bench/jobs/study_jobs.hpp"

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
  cmd->add_option("--samples", s.samples, "parameter samples")->check(CLI::Range(1, 1'000'000))->capture_default_str();
  return {cmd, [st] { return RunRobustJob(st->study, st->spec, st->distributions_file); }};
}

}  // namespace seatbench::bench
