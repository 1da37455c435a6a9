// seatbench run and seatbench reproduce: a matrix of runs, Tables 3–5, and the
// comparison with the paper.
#include <iostream>
#include <memory>

#include "bench/cli.hpp"
#include "bench/html_report.hpp"
#include "bench/report.hpp"

namespace seatbench::bench {

CliCommand AddRunCommand(CLI::App& app) {
  struct State {
    JobOptions job;
    MatrixSpec matrix = DefaultMatrix();
    std::vector<std::string> layers{"mr"};
  };
  auto st = std::make_shared<State>();
  CLI::App* run = app.add_subcommand(
      "run", "Run a matrix of controllers x scenarios x layers (default: the paper's five "
             "controllers on paper_road and hil_sine, layer mr, 50 s each), print Tables 3-5 "
             "and write summary.json, tables.md and one JSON per run.");
  AddJobOptions(*run, st->job, "results/out/run");
  run->add_option("--controllers", st->matrix.controllers, "controllers to run (comma separated)")
      ->delimiter(',')
      ->capture_default_str();
  run->add_option("--scenarios", st->matrix.scenarios, "scenarios to run (comma separated)")
      ->delimiter(',')
      ->capture_default_str();
  run->add_option("--layers", st->layers, "actuation layers: ideal_active, ideal_semiactive, mr")
      ->delimiter(',')
      ->capture_default_str();
  return {run, [st] {
            const Config config = LoadJobConfig(st->job);
            MatrixSpec matrix = st->matrix;
            matrix.layers = ParseLayers(st->layers);
            matrix.repetitions = st->job.repetitions;
            matrix.keep_series = st->job.save_series;
            std::vector<RunPlot> plots;
            const auto records = RunMatrix(config, matrix, CollectRunPlots(config, plots, StderrProgress()));
            const std::string tables = PaperTables(records);
            const std::string comfort = ComfortTables(records, config.analysis);
            std::cout << tables << comfort;
            const std::string report =
                JobHtmlReport(config, records, plots, "seatbench run", {{"tables", "Tables", tables}});
            return WriteJob(st->job, config, matrix, records,
                            {{"tables.md", "# seatbench run\n\n" + tables + comfort},
                             {"report.html", report}}) > 0
                       ? 1
                       : 0;
          }};
}

CliCommand AddReproduceCommand(CLI::App& app) {
  auto job = std::make_shared<JobOptions>();
  CLI::App* reproduce = app.add_subcommand(
      "reproduce", "Compare with the paper: the five controllers on paper_road under the layers "
                   "ideal_active, ideal_semiactive and mr, our Tables 3-5 beside the paper's "
                   "values with the gap, and whether the paper's ranking holds.");
  AddJobOptions(*reproduce, *job, "results/out/reproduce");
  return {reproduce, [job] {
            const Config config = LoadJobConfig(*job);
            MatrixSpec matrix = ReproduceMatrix();
            matrix.repetitions = job->repetitions;
            matrix.keep_series = job->save_series;
            std::vector<RunPlot> plots;
            const auto records = RunMatrix(config, matrix, CollectRunPlots(config, plots, StderrProgress()));
            const std::string text = ReproduceTables(records, "paper_road");
            std::cout << text;
            const std::string tables = PaperTables(records);
            const std::string comfort = ComfortTables(records, config.analysis);
            const std::string report = JobHtmlReport(
                config, records, plots, "seatbench reproduce",
                {{"reproduce", "The paper's Tables 3-5 beside ours", text}, {"tables", "Tables 3-5", tables}});
            return WriteJob(*job, config, matrix, records,
                            {{"reproduce.md", "# seatbench reproduce\n\n" + text},
                             {"tables.md", "# seatbench reproduce\n\n" + tables + comfort},
                             {"report.html", report}}) > 0
                       ? 1
                       : 0;
          }};
}

}  // namespace seatbench::bench
