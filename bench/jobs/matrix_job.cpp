#include "bench/jobs/matrix_job.hpp"

#include <algorithm>
#include <iostream>

#include "bench/engine/preset.hpp"
#include "bench/jobs/interrupt.hpp"
#include "bench/jobs/resume.hpp"
#include "bench/jobs/shard.hpp"
#include "bench/results/atomic_output.hpp"
#include "bench/results/folder_lock.hpp"
#include "bench/report/html_report.hpp"
#include "bench/report/tables.hpp"
#include "bench/studies/tune.hpp"
#include "io/format.hpp"

namespace seatbench::bench {

void SelectRuns(MatrixDefinition& m, const MatrixSelection& s, std::optional<int> repetitions) {
  std::optional<std::vector<controllers::ActuationLayer>> layers;
  if (!s.layers.empty()) layers = ParseLayers(s.layers);
  FilterMatrix(m, s.controllers, s.scenarios, layers, repetitions);
  AddControllers(m, s.add_controllers);
}

PreparedMatrixJob PrepareMatrixJob(const MatrixSource& source, const std::function<Config(Config)>& apply,
                                    const MatrixSelection& selection, std::optional<int> repetitions) {
  PreparedMatrixJob job;
  if (source.json != nullptr) {
    job.matrix = ParseMatrix(*source.json, source.json_source, job.config);
  } else if (source.file.empty()) {
    job.matrix = DefaultMatrixDefinition(job.config);
  } else {
    job.matrix = LoadMatrixFile(source.file, job.config);
  }
  job.config = apply(std::move(job.config));
  SelectRuns(job.matrix, selection, repetitions);
  return job;
}

int RunMatrixJob(MatrixJobRequest r) {
  // a resumed job writes where it was interrupted: that folder is the one checked
  if (!r.resume_dir.empty()) r.job.out_dir = r.resume_dir;
  PreparedMatrixJob prepared = PrepareMatrixJob(
      {.file = r.matrix_file}, [&](Config base) { return LoadJobConfig(r.job, std::move(base)); }, r.selection,
      r.job.repetitions);
  Config& config = prepared.config;
  MatrixDefinition& matrix = prepared.matrix;
  if (r.tune_budget > 0) {
    const auto lines = TuneMatrixBlocks(config, matrix, r.tune_budget, r.job.jobs,
                                        [](const std::string& line) { std::cerr << line << "\n"; });
    for (const auto& line : lines) std::cerr << line << "\n";
  }
  r.job.block_names = matrix.block_names;
  std::optional<Shard> shard;
  if (!r.shard.empty()) {
    shard = ParseShard(r.shard);
    ApplyShard(matrix, *shard);
    r.job.controller_order = MatrixControllerOrder(matrix);
  }
  // one writer per folder, from here to the end
  std::string took_over;
  const FolderLock lock(r.job.out_dir, ProcessCommandLine(), &took_over);
  if (!took_over.empty()) std::cerr << took_over << "\n";
  // the job's runs without running any: every run missing
  JobIdentity job;
  {
    const std::atomic<int> stopped{1};
    RunControl none;
    none.stop = &stopped;
    job.plan = RunMatrixDefinition(config, matrix, false, 1, {}, none);
  }
  job.save_series = r.job.save_series;
  if (shard) job.shard = ShardJson(config, matrix, *shard, job.plan);
  InterruptedJob resumed;
  bool started = !r.resume_dir.empty();  // the folder is this job's (a run's record may be there)
  std::function<void()> start;
  if (!r.resume_dir.empty()) {
    job.parameters = JobParameters(r.job, config, Flatten(matrix), job.plan);
    resumed = LoadInterruptedJob(r.resume_dir, job);
    for (const std::string& note : resumed.notes) std::cerr << "--resume: " << note << "\n";
  } else {
    // the job's identity before the first run's record: a folder that `--resume` can finish
    // whenever the job stops (until then, the folder is as it was)
    start = [&] {
      started = true;
      JobOptions o = r.job;
      o.shard = job.shard;
      WriteJobStart(o, config, Flatten(matrix), job.plan, matrix.blocks);
    };
  }
  std::vector<RunRecord> records;
  std::vector<RunPlot> plots;
  const std::atomic<int>& signal = InstallInterruptHandler();
  try {
    RunControl control;
    control.stop = &signal;
    control.done = &resumed.done;
    control.isolate = r.isolate;
    records = RunMatrixDefinition(
        config, matrix, r.job.save_series, r.job.jobs,
        JournalRuns(r.job, config, start, resumed.journal_bytes, CollectRunPlots(config, plots, StderrProgress())),
        control);
    if (shard) r.job.shard = ShardJson(config, matrix, *shard, records);
    const auto missing = std::count_if(records.begin(), records.end(), [](const RunRecord& x) { return x.missing; });
    if (missing > 0) {
      WriteJob(r.job, config, Flatten(matrix), records, resumed.series_files, matrix.blocks);
      std::cerr << "interrupted (signal " << signal.load() << "): " << missing << " of " << records.size()
                << " runs not run; finish them with the same command and --resume " << r.job.out_dir << "\n";
      return 128 + signal.load();
    }
    // a shard's headline is over its roads only: its title says so
    const std::string part =
        shard ? "shard " + std::to_string(shard->index) + "/" + std::to_string(shard->count) + " (partial roads)" : "";
    MatrixReport report = MakeMatrixReport(config, records, plots, "seatbench run: " + matrix.name, r.job.jobs,
                                           HeadlineBlocks(config, matrix), &std::cerr, part);
    std::cout << report.text;
    std::map<std::string, std::string> files = resumed.series_files;
    files.merge(report.files);
    return WriteJob(r.job, config, Flatten(matrix), records, files, matrix.blocks) > 0 ? 1 : 0;
  } catch (const DiskFullError& e) {
    std::cerr << "error: " << e.what() << "\n" << DiskFullAdvice(r.job.out_dir, job.plan.size()) << "\n";
    return 1;
  } catch (const std::exception& e) {
    // a law that failed, a file that went away: the runs that completed stay
    if (!started) throw;
    throw std::invalid_argument(std::string(e.what()) + "\n" + KeptRunsNote(r.job.out_dir, job.plan.size()) +
                                "; once the cause is fixed, finish the job with the same command and --resume " +
                                r.job.out_dir);
  }
}

int RunReproduceJob(const JobOptions& job, bool with_presets) {
  const Config config = LoadJobConfig(job);
  MatrixSpec matrix = ReproduceMatrix();
  matrix.repetitions = job.repetitions.value_or(std::max(3, matrix.repetitions));
  matrix.keep_series = job.save_series;
  matrix.jobs = job.jobs;
  std::vector<RunPlot> plots;
  const auto records = RunMatrix(config, matrix, CollectRunPlots(config, plots, StderrProgress()));
  // the same roads under every embedded preset (the job's other options over each)
  std::vector<std::pair<std::string, std::vector<ReproduceScore>>> presets;
  if (with_presets) {
    MatrixSpec same = matrix;
    same.keep_series = false;
    for (const Preset& p : EmbeddedPresets()) {
      std::cerr << "preset " << p.name << ": the same " << records.size() << " runs" << std::endl;
      JobOptions o = job;
      o.preset = p.name;
      presets.emplace_back(p.name, ScoreReproduction(RunMatrix(LoadJobConfig(o), same), "paper_road"));
    }
  }
  const std::string given = ParametersDoc(job);
  const std::string parameters = (given.empty() ? std::string("default parameters") : given) + ", " +
      std::to_string(matrix.repetitions) + " seeds × " + io::FormatNumber(config.spec.sim.duration_s, 6) + " s";
  // Feng et al. 2025's seat rig (docs/model.md §12.8): 0 A passive and on-off skyhook on the
  // seat preset under the ISO 7096 input that matches theirs
  MatrixSpec rig;
  rig.controllers = {"passive", "skyhook_onoff"};
  rig.scenarios = {kSeatRigScenario};
  rig.layers = {controllers::ActuationLayer::kMr};
  rig.repetitions = matrix.repetitions;
  rig.preset = "seat";
  rig.jobs = job.jobs;
  std::cerr << "seat rig: passive and skyhook_onoff on " << kSeatRigScenario << " (preset seat)" << std::endl;
  const auto rig_records = RunMatrix(config, rig, StderrProgress());
  const std::string rig_parameters =
      "Preset seat, " + std::string(kSeatRigScenario) + " (ISO 7096 EM1: the class whose 1.5-2.5 Hz band is centred on "
      "their dominant 2 Hz; the other classes peak higher or are for other machines), " +
      std::to_string(rig.repetitions) + " seeds × " + io::FormatNumber(BlockConfig(config, rig).spec.sim.duration_s, 6) +
      " s, skyhook_onoff at its own gains, the seat's 10 ms command lag and no loop delay";
  std::string text = ReproduceVerdict(ScoreReproduction(records, "paper_road"), parameters, presets) +
                     ReproduceTables(records, "paper_road") +
                     SeatRigSection(ScoreSeatRig(rig_records, kSeatRigScenario), rig_parameters);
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
}

}  // namespace seatbench::bench
