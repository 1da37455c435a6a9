// seatbench calibrate: the bounded search of docs/model.md §10 for the Assumed parameters and
// modelling choices that best match the paper's reported values (docs/model.md §9), its residuals,
// sensitivity and verdict, and the `paper_calibrated` preset.
#include <memory>

#include "bench/cli/cli.hpp"
#include "bench/jobs/study_jobs.hpp"

namespace seatbench::bench {

CliCommand AddCalibrateCommand(CLI::App& app) {
  auto o = std::make_shared<CalibrateRequest>();
  CLI::App* cmd = app.add_subcommand(
      "calibrate", "Search the Assumed parameters (docs/model.md §10 bounds), the road intensity and the gains by PSO for the "
                   "best match to the paper's Table 4, reductions and ranking; print the residuals, sensitivity and "
                   "verdict and write the paper_calibrated preset.");
  AddJobOptions(*cmd, o->job, "results/out/calibrate");
  // calibrate's own defaults, and no series: its runs are objective evaluations
  o->job.duration_s = 20.0;
  o->job.repetitions = 2;
  cmd->get_option("--duration")->description("simulated seconds per run")->capture_default_str();
  cmd->get_option("--repetitions")->description("seeds of the paper road per evaluation (default: 2)");
  cmd->remove_option(cmd->get_option("--save-series"));
  cmd->add_option("--budget", o->budget, "objective evaluations per sweep (each: the five controllers on the paper road)")
      ->check(CLI::Range(2, 1000000))
      ->capture_default_str();
  cmd->add_option("--swarm", o->swarm, "particles")->check(CLI::Range(2, 1000))->capture_default_str();
  cmd->add_option("--sweep-layers", o->layers, "actuation layers, one search each")->delimiter(',')->capture_default_str();
  cmd->add_option("--switching", o->switching, "switching functions (sgn, sat), one search each")
      ->delimiter(',')
      ->capture_default_str();
  cmd->add_option("--free", o->free, "only these parameters of the space (comma separated paths; default: all)")
      ->delimiter(',');
  return {cmd, [o] { return RunCalibrateJob(*o); }};
}

}  // namespace seatbench::bench
