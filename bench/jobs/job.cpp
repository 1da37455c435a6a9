#include "bench/jobs/job.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <iostream>

#include "bench/engine/parallel.hpp"
#include "bench/engine/preset.hpp"
#include "bench/report/listing.hpp"
#include "bench/results/atomic_output.hpp"
#include "bench/results/results_io.hpp"
#include "bench/studies/frontier.hpp"
#include "bench/studies/passive_seat.hpp"
#include "io/format.hpp"

namespace seatbench::bench {

namespace fs = std::filesystem;

namespace sc = controllers;

Config ApplyJobSettings(Config base, const JobSettings& s) {
  Config config = s.preset.empty() ? std::move(base) : ApplyPreset(FindPreset(s.preset), std::move(base));
  for (const std::string& file : s.params_files) config = LoadConfigFile(file, std::move(config));
  if (s.params != nullptr) {
    config = ParseConfig(*s.params, std::move(config), {plant::Provenance::kAssumed, s.params_source});
  }
  if (s.seed) config.seed = *s.seed;
  if (s.duration_s != 0.0) {  // also nan, which CLI11's PositiveNumber lets through
    config.spec.sim.duration_s = s.duration_s;
    try {
      config.spec.Validate();
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(s.duration_name + ": " + e.what());
    }
    config.origins["simulation.duration_s"] = {plant::Provenance::kAssumed, s.duration_source};
  }
  return config;
}

Config LoadJobConfig(const JobOptions& o, Config base) {
  // refuse a folder of the user's before the job runs, not after
  if (!o.out_dir.empty()) CheckResultsDirReplaceable(o.out_dir);
  JobSettings settings;
  settings.preset = o.preset;
  settings.params_files = o.params_files;
  settings.seed = o.seed;
  settings.duration_s = o.duration_s;
  Config config = ApplyJobSettings(std::move(base), settings);
  const double control_hz = 1.0 / config.spec.sim.dt_ctrl_s;
  if (o.series_rate_hz > control_hz * (1.0 + 1e-9)) {
    throw std::invalid_argument("--series-rate " + std::to_string(o.series_rate_hz) +
                                " Hz is above the control rate " + std::to_string(control_hz) +
                                " Hz (simulation.dt_ctrl_s); give at most that");
  }
  const std::string short_window = AnalysisWindowWarning(config.spec.sim, config.analysis);
  if (!short_window.empty()) std::cerr << "warning: " << short_window << "\n";
  return config;
}

Preset JobParametersPreset(const JobOptions& o, const Config& config, const std::string& name,
                           const std::string& doc) {
  Preset p;
  p.name = name;
  p.doc = doc;
  if (!o.preset.empty()) p.parameters = FindPreset(o.preset).parameters;
  for (const std::string& file : o.params_files) p.parameters.merge_patch(ReadJsonFile(file));
  for (const std::string& path : ParameterPaths(p.parameters)) {
    const auto origin = config.origins.find(path);
    p.provenance[path] = origin != config.origins.end() ? origin->second.provenance : plant::Provenance::kAssumed;
  }
  return p;
}

std::string ParametersDoc(const JobOptions& o) {
  std::string files;
  for (const std::string& file : o.params_files) files += (files.empty() ? "" : ", ") + file;
  if (o.preset.empty()) return files;
  return "preset " + o.preset + (files.empty() ? "" : " and " + files);
}

std::string ParameterOptionsText(const JobOptions& o) {
  std::string text = o.preset.empty() ? "" : " --preset " + o.preset;
  for (const std::string& file : o.params_files) text += " --params " + file;
  return text;
}

std::vector<sc::ActuationLayer> ParseLayers(const std::vector<std::string>& names) {
  std::vector<sc::ActuationLayer> layers;
  for (const auto& n : names) {
    sc::ActuationLayer layer{};
    if (!plant::EnumFromString(n, layer)) {
      throw std::invalid_argument("unknown actuation layer '" + n +
                                  "'; known layers: " + plant::EnumChoices<sc::ActuationLayer>());
    }
    layers.push_back(layer);
  }
  return layers;
}

ProgressFn StderrProgress() {
  const auto start = std::chrono::steady_clock::now();
  return [start, remaining = RemainingTime()](std::size_t done, std::size_t total, const RunRecord& r) mutable {
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const std::optional<double> eta = remaining(done, total, elapsed);
    const std::string left = eta ? "~" + io::FormatFixed(*eta, 1) + " s left" : std::string("estimating the time left");
    std::fprintf(stderr, "[%zu/%zu] %s on %s (%s, seed %llu): %.2f s%s | elapsed %.1f s, %s\n",
                 done, total, r.controller.c_str(), r.scenario.c_str(),
                 std::string(plant::EnumToString(r.layer)).c_str(),
                 static_cast<unsigned long long>(r.seed), r.wall_s,
                 r.status == RunStatus::kOk ? "" : (" DIVERGED: " + r.message).c_str(), elapsed,
                 left.c_str());
  };
}

Json JobParameters(const JobOptions& o, const Config& config, const MatrixSpec& matrix,
                   const std::vector<RunRecord>& records) {
  std::vector<std::string> controllers = o.controller_order;
  for (const auto& r : records) {
    if (std::find(controllers.begin(), controllers.end(), r.controller) == controllers.end()) {
      controllers.push_back(r.controller);
    }
  }
  return DescribeConfig(config, controllers, matrix.scenarios);
}

namespace {

Json JobSummary(const Json& parameters, const JobOptions& o, const std::vector<RunRecord>& records,
                const std::vector<MatrixSpec>& blocks) {
  Json summary = MatrixSummaryJson(parameters, records, blocks, o.block_names);
  if (!o.shard.is_null()) summary["shard"] = o.shard;
  return summary;
}

}  // namespace

std::size_t SeriesEvery(const JobOptions& o, const Config& config) {
  // checked against the control rate by LoadJobConfig
  const double control_hz = 1.0 / config.spec.sim.dt_ctrl_s;
  return static_cast<std::size_t>(o.series_rate_hz > 0.0 ? std::max(1.0, std::round(control_hz / o.series_rate_hz))
                                                         : 1.0);
}

void WriteJobStart(const JobOptions& o, const Config& config, const MatrixSpec& matrix,
                   const std::vector<RunRecord>& plan, const std::vector<MatrixSpec>& blocks) {
  const Json summary = JobSummary(JobParameters(o, config, matrix, plan), o, plan, blocks);
  WriteResultsDir(o.out_dir, {{"summary.json", summary.dump(2) + "\n"}});
}

ProgressFn JournalRuns(const JobOptions& o, const Config& config, std::function<void()> start,
                       std::uintmax_t keep_bytes, ProgressFn next) {
  const std::size_t every = SeriesEvery(o, config);
  // opened with the first completed run (and closed, synced, with the last copy of the function)
  auto journal = std::make_shared<std::unique_ptr<RunJournal>>();
  return [journal, o, every, start = std::move(start), keep_bytes, next = std::move(next)](
             std::size_t done, std::size_t total, const RunRecord& r) {
    if (!*journal) {
      if (start) start();
      *journal = std::make_unique<RunJournal>(o.out_dir, keep_bytes);
    }
    // the series first: a record in the journal is a run whose files are all there
    if (o.save_series && r.series.size() > 0) {
      WriteFileAtomic((fs::path(o.out_dir) / "series" / (RunFileStem(r) + ".csv")).string(), SeriesCsv(r.series, every));
    }
    (*journal)->Append(RunEntryJson(r));
    if (next) next(done, total, r);
  };
}

std::string KeptRunsNote(const std::string& dir, std::size_t runs) {
  const ResultsDoc doc = LoadResultsFile((fs::path(dir) / "summary.json").string());
  return dir + " keeps the " + std::to_string(doc.runs.size() + ReadJournal(dir).runs.size()) + " of " +
         std::to_string(runs) + " runs that completed";
}

std::string DiskFullAdvice(const std::string& dir, std::size_t runs) {
  const JournalContents journal = ReadJournal(dir);
  std::error_code ec;
  const double journal_mb = static_cast<double>(journal.intact_bytes) / 1e6;
  // a finished folder holds about kFolderPerJournalByte bytes per byte of journal, and the
  // report (measured on the default job: 4.4 MB of records for 1 330 runs, a folder of 42.8 MB
  // of which the report is 1.9 MB)
  constexpr double kFolderPerJournalByte = 9.5, kReportMb = 2.0;
  const double per_run_mb = journal.runs.empty() ? 0.005 : journal_mb / static_cast<double>(journal.runs.size());
  const double rest_mb = per_run_mb * static_cast<double>(runs - std::min(runs, journal.runs.size()));
  const double final_mb = per_run_mb * static_cast<double>(runs) * kFolderPerJournalByte + kReportMb;
  const fs::space_info space = fs::space(fs::absolute(dir).parent_path(), ec);
  const double free_mb = ec ? std::nan("") : static_cast<double>(space.available) / 1e6;
  return KeptRunsNote(dir, runs) + ". " + (std::isnan(free_mb) ? std::string("The free space is unknown") :
                                     io::FormatNumber(free_mb, 3) + " MB are free there") +
         "; the rest of the job needs about " + io::FormatNumber(rest_mb + final_mb, 3) + " MB (" +
         io::FormatNumber(rest_mb, 3) + " MB of run records, and the final results folder of about " +
         io::FormatNumber(final_mb, 3) + " MB, written beside it before it is replaced). Free the space and finish "
         "the job with the same command and --resume " + dir;
}

int WriteJob(const JobOptions& o, const Config& config, const MatrixSpec& matrix,
             const std::vector<RunRecord>& records, const std::map<std::string, std::string>& extra,
             const std::vector<MatrixSpec>& blocks) {
  const Json parameters = JobParameters(o, config, matrix, records);
  std::map<std::string, std::string> files = extra;
  files["summary.json"] = JobSummary(parameters, o, records, blocks).dump(2) + "\n";
  // blocks with parameters of their own: their runs are described with them
  const std::map<int, Json> own = OwnBlockParameters(config, blocks, records);
  files["metrics.csv"] = MetricsCsv(records, o.block_names);
  files["runs.csv"] = RunsCsv(records, o.block_names);
  const std::size_t every = SeriesEvery(o, config);
  // one JSON (and CSV) per run, formatted on o.jobs threads
  std::vector<std::string> run_json(records.size()), series_csv(records.size());
  ParallelFor(records.size(), o.jobs, [&](std::size_t i) {
    const RunRecord& r = records[i];
    if (r.missing) return;
    const auto block = own.find(r.block);
    run_json[i] = RunJson(r, block == own.end() ? parameters : block->second).dump(2) + "\n";
    // a run kept from an interrupted job has its series in `extra`
    if (o.save_series && r.series.size() > 0) series_csv[i] = SeriesCsv(r.series, every);
  });
  int diverged = 0;
  std::size_t done = 0;
  for (std::size_t i = 0; i < records.size(); ++i) {
    const RunRecord& r = records[i];
    if (r.missing) continue;
    ++done;
    const std::string stem = RunFileStem(r);
    // two runs never share a file (names are checked where they are parsed; this is the last guard)
    if (!files.emplace("runs/" + stem + ".json", std::move(run_json[i])).second) {
      throw std::logic_error("two runs would write runs/" + stem + ".json");
    }
    if (!series_csv[i].empty()) files["series/" + stem + ".csv"] = std::move(series_csv[i]);
    diverged += r.status == RunStatus::kOk ? 0 : 1;
  }
  WriteResultsDir(o.out_dir, files);
  std::cerr << "wrote " << o.out_dir << " (" << done << " runs";
  if (done < records.size()) std::cerr << "; " << records.size() - done << " not run, listed in summary.json";
  std::cerr << ")\n";
  if (diverged > 0) std::cerr << diverged << " run(s) diverged; see their message in summary.json\n";
  return diverged;
}

void SetDerivedSummaryFields(Json& summary, const std::vector<RunRecord>& records) {
  summary.erase("frontiers");
  summary.erase("passive_seats");
  const std::vector<Frontier> computed = ComputeFrontiers(records);
  const Json frontiers = FrontiersJson(computed);
  if (!frontiers.empty()) summary["frontiers"] = frontiers;
  const Json seats = PassiveSeatsJson(ComputePassiveSeats(records, computed));
  if (!seats.empty()) summary["passive_seats"] = seats;
}

Json MatrixSummaryJson(const Json& parameters, const std::vector<RunRecord>& records,
                       const std::vector<MatrixSpec>& blocks, const std::vector<std::string>& names) {
  Json summary = SummaryJson(parameters, records);
  SetDerivedSummaryFields(summary, records);
  for (std::size_t b = 0; b < blocks.size(); ++b) {
    Json layers = Json::array();
    for (const auto layer : blocks[b].layers) layers.push_back(std::string(plant::EnumToString(layer)));
    summary["blocks"].push_back({{"block", b},
                                 {"name", b < names.size() ? names[b] : ""},
                                 {"preset", blocks[b].preset},
                                 {"parameters", blocks[b].parameters},
                                 {"scenarios", blocks[b].scenarios},
                                 {"layers", layers}});
  }
  return summary;
}

std::map<int, Json> OwnBlockParameters(const Config& job, const std::vector<MatrixSpec>& blocks,
                                       const std::vector<RunRecord>& records) {
  std::map<int, Json> own;
  for (std::size_t b = 0; b < blocks.size(); ++b) {
    if (!blocks[b].HasOwnParameters()) continue;
    std::vector<std::string> controllers;
    for (const RunRecord& r : records) {
      if (r.block == static_cast<int>(b) &&
          std::find(controllers.begin(), controllers.end(), r.controller) == controllers.end()) {
        controllers.push_back(r.controller);
      }
    }
    own[static_cast<int>(b)] = DescribeConfig(BlockConfig(job, blocks[b]), controllers, blocks[b].scenarios);
  }
  return own;
}

int RunListJob(const std::string& what, const JobOptions& job) {
  std::cout << ListText(what, LoadJobConfig(job));
  return 0;
}

Config LoadStudyConfig(const StudyOptions& o) {
  Config config;
  if (o.matrix_file.empty()) {
    DefaultMatrixDefinition(config);
  } else {
    LoadMatrixFile(o.matrix_file, config);
  }
  return LoadJobConfig(o.job, std::move(config));
}

}  // namespace seatbench::bench
