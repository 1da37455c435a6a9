// seatbench run and seatbench reproduce: a matrix of runs, Tables 3–5, and the
// comparison with the paper.
#include <algorithm>
#include <iostream>
#include <memory>

#include "bench/cli/cli.hpp"
#include "bench/studies/matrix_file.hpp"
#include "bench/report/html_report.hpp"
#include "bench/cli/interrupt.hpp"
#include "bench/engine/preset.hpp"
#include "bench/report/tables.hpp"
#include "bench/report/text_table.hpp"
#include "bench/results/resume.hpp"
#include "bench/results/shard.hpp"

namespace seatbench::bench {

CliCommand AddRunCommand(CLI::App& app) {
  struct State {
    JobOptions job;
    std::string matrix_file;
    std::vector<std::string> controllers, add_controllers, scenarios, layers;
    std::string shard;
    std::string resume_dir;
  };
  auto st = std::make_shared<State>();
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
  run->add_option("--controllers", st->controllers, "only these controllers (comma separated): those of the matrix, and any other registered law, "
                  "which joins every block")
      ->delimiter(',');
  run->add_option("--add-controllers", st->add_controllers,
                  "run these registered controllers too, in every block of the matrix (comma separated; "
                  "`seatbench list controllers`)")
      ->delimiter(',');
  run->add_option("--scenarios", st->scenarios, "only these scenarios of the matrix (comma separated)")
      ->delimiter(',');
  run->add_option("--layers", st->layers,
                  "replace every block's layers: ideal_active, ideal_semiactive, mr, hil")
      ->delimiter(',');
  run->add_option("--shard", st->shard,
                  "run only shard K of N (0 <= K < N): the road instances of every block with "
                  "index % N == K; combine the shards with `seatbench merge`");
  run->add_option("--resume", st->resume_dir,
                  "finish the job that SIGINT/SIGTERM interrupted in this results folder: run only its "
                  "missing runs (same matrix, options and parameter files as the interrupted job)")
      ->excludes("--out");
  return {run, [st] {
            Config config;
            MatrixDefinition matrix = st->matrix_file.empty() ? DefaultMatrixDefinition(config)
                                                              : LoadMatrixFile(st->matrix_file, config);
            config = LoadJobConfig(st->job, std::move(config));
            std::optional<std::vector<controllers::ActuationLayer>> layers;
            if (!st->layers.empty()) layers = ParseLayers(st->layers);
            FilterMatrix(matrix, st->controllers, st->scenarios, layers, st->job.repetitions);
            AddControllers(matrix, st->add_controllers);
            std::optional<Shard> shard;
            if (!st->shard.empty()) {
              shard = ParseShard(st->shard);
              ApplyShard(matrix, *shard);
              st->job.controller_order = MatrixControllerOrder(matrix);
            }
            InterruptedJob resumed;
            if (!st->resume_dir.empty()) {
              st->job.out_dir = st->resume_dir;
              // the job's runs without running any: every run missing
              const std::atomic<int> stopped{1};
              RunControl none;
              none.stop = &stopped;
              JobIdentity job;
              job.plan = RunMatrixDefinition(config, matrix, false, 1, {}, none);
              job.save_series = st->job.save_series;
              job.parameters = JobParameters(st->job, config, Flatten(matrix), job.plan);
              if (shard) job.shard = ShardJson(config, matrix, *shard, job.plan);
              resumed = LoadInterruptedJob(st->resume_dir, job);
            }
            const std::atomic<int>& signal = InstallInterruptHandler();
            std::vector<RunPlot> plots;
            RunControl control;
            control.stop = &signal;
            control.done = &resumed.done;
            const auto records = RunMatrixDefinition(config, matrix, st->job.save_series, st->job.jobs,
                                                     CollectRunPlots(config, plots, StderrProgress()), control);
            if (shard) st->job.shard = ShardJson(config, matrix, *shard, records);
            const auto missing = std::count_if(records.begin(), records.end(), [](const RunRecord& r) { return r.missing; });
            if (missing > 0) {
              WriteJob(st->job, config, Flatten(matrix), records, resumed.series_files, matrix.blocks);
              std::cerr << "interrupted (signal " << signal.load() << "): " << missing << " of " << records.size()
                        << " runs not run; finish them with the same command and --resume " << st->job.out_dir << "\n";
              return 128 + signal.load();
            }
            MatrixReport report =
                MakeMatrixReport(config, records, plots, "seatbench run: " + matrix.name, st->job.jobs,
                                 HeadlineBlocks(config, matrix), &std::cerr);
            std::cout << report.text;
            std::map<std::string, std::string> files = resumed.series_files;
            files.merge(report.files);
            return WriteJob(st->job, config, Flatten(matrix), records, files, matrix.blocks) > 0
                       ? 1
                       : 0;
          }};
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
  return {reproduce, [st] {
            const JobOptions& job = st->job;
            const Config config = LoadJobConfig(job);
            MatrixSpec matrix = ReproduceMatrix();
            matrix.repetitions = job.repetitions.value_or(std::max(3, matrix.repetitions));
            matrix.keep_series = job.save_series;
            matrix.jobs = job.jobs;
            std::vector<RunPlot> plots;
            const auto records = RunMatrix(config, matrix, CollectRunPlots(config, plots, StderrProgress()));
            // the same roads under every embedded preset (the job's other options over each)
            std::vector<std::pair<std::string, std::vector<ReproduceScore>>> presets;
            if (st->presets) {
              MatrixSpec same = matrix;
              same.keep_series = false;
              for (const Preset& p : EmbeddedPresets()) {
                std::cerr << "preset " << p.name << ": the same " << records.size() << " runs" << std::endl;
                JobOptions o = job;
                o.preset = p.name;
                presets.emplace_back(p.name, ScoreReproduction(RunMatrix(LoadJobConfig(o), same), "paper_road"));
              }
            }
            const std::string parameters =
                (job.preset.empty() ? std::string("default parameters") : "preset " + job.preset) +
                (job.params_file.empty() ? "" : " and " + job.params_file) + ", " +
                std::to_string(matrix.repetitions) + " seeds × " + FormatNumber(config.spec.sim.duration_s, 6) + " s";
            std::string text = ReproduceVerdict(ScoreReproduction(records, "paper_road"), parameters, presets) +
                               ReproduceTables(records, "paper_road");
            if (!job.preset.empty()) {
              const Preset preset = FindPreset(job.preset);
              text += "Parameters: preset " + preset.name + " (" + preset.doc + ")\n\n";
            }
            std::cout << text;
            const std::string tables = PaperTables(records) + FailedRunsTable(records);
            const std::string comfort = ComfortTables(records, config.analysis);
            ReportSection verdict{"reproduce", "The paper's Tables 3-5 beside ours", text};
            verdict.open = true;
            const std::string report =
                JobHtmlReport(config, records, plots, "seatbench reproduce", {verdict, {"tables", "Tables 3-5", tables}},
                              job.jobs);
            return WriteJob(job, config, matrix, records,
                            {{"reproduce.md", "# seatbench reproduce\n\n" + text},
                             {"tables.md", "# seatbench reproduce\n\n" + tables + comfort},
                             {"report.html", report}}) > 0
                       ? 1
                       : 0;
          }};
}

}  // namespace seatbench::bench
