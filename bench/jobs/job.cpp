#include "bench/jobs/job.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>

#include "bench/engine/parallel.hpp"
#include "bench/engine/preset.hpp"
#include "bench/report/listing.hpp"
#include "bench/results/atomic_output.hpp"
#include "bench/results/results_io.hpp"
#include "bench/studies/frontier.hpp"
#include "bench/studies/passive_seat.hpp"

namespace seatbench::bench {

namespace sc = controllers;

Config ApplyJobSettings(Config base, const JobSettings& s) {
  Config config = s.preset.empty() ? std::move(base) : ApplyPreset(FindPreset(s.preset), std::move(base));
  if (!s.params_file.empty()) config = LoadConfigFile(s.params_file, std::move(config));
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
  settings.params_file = o.params_file;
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
    const double eta = remaining(done, total, elapsed);
    std::fprintf(stderr, "[%zu/%zu] %s on %s (%s, seed %llu): %.2f s%s | elapsed %.1f s, ~%.1f s left\n",
                 done, total, r.controller.c_str(), r.scenario.c_str(),
                 std::string(plant::EnumToString(r.layer)).c_str(),
                 static_cast<unsigned long long>(r.seed), r.wall_s,
                 r.status == RunStatus::kOk ? "" : (" DIVERGED: " + r.message).c_str(), elapsed,
                 eta);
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

int WriteJob(const JobOptions& o, const Config& config, const MatrixSpec& matrix,
             const std::vector<RunRecord>& records, const std::map<std::string, std::string>& extra,
             const std::vector<MatrixSpec>& blocks) {
  const Json parameters = JobParameters(o, config, matrix, records);
  std::map<std::string, std::string> files = extra;
  Json summary = MatrixSummaryJson(parameters, records, blocks);
  if (!o.shard.is_null()) summary["shard"] = o.shard;
  // blocks with parameters of their own: their runs are described with them
  const std::map<int, Json> own = OwnBlockParameters(config, blocks, records);
  files["summary.json"] = summary.dump(2) + "\n";
  files["metrics.csv"] = MetricsCsv(records);
  files["runs.csv"] = RunsCsv(records);
  // the saved series' decimation (checked against the control rate by LoadJobConfig)
  const double control_hz = 1.0 / config.spec.sim.dt_ctrl_s;
  const auto every = static_cast<std::size_t>(
      o.series_rate_hz > 0.0 ? std::max(1.0, std::round(control_hz / o.series_rate_hz)) : 1.0);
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
                       const std::vector<MatrixSpec>& blocks) {
  Json summary = SummaryJson(parameters, records);
  SetDerivedSummaryFields(summary, records);
  for (std::size_t b = 0; b < blocks.size(); ++b) {
    if (!blocks[b].HasOwnParameters()) continue;
    summary["blocks"].push_back({{"block", b}, {"preset", blocks[b].preset}, {"parameters", blocks[b].parameters},
                                 {"scenarios", blocks[b].scenarios}});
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
