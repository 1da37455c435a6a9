#include "bench/jobs/resume.hpp"

#include <filesystem>
#include <set>
#include <stdexcept>

#include "bench/engine/build_info.hpp"
#include "bench/results/results_io.hpp"

namespace seatbench::bench {

namespace fs = std::filesystem;

RunRecord WithResult(RunRecord identity, const RunResult& r) {
  identity.missing = false;
  identity.status = r.status == "ok" ? RunStatus::kOk : RunStatus::kDiverged;
  identity.message = r.message;
  identity.failure = r.failure;
  identity.metrics = r.metrics;
  identity.wall_s = r.wall_time_s;
  identity.timing = r.timing;
  return identity;
}

InterruptedJob LoadInterruptedJob(const std::string& dir, const JobIdentity& job) {
  const std::string where = "--resume " + dir;
  const fs::path summary = fs::path(dir) / "summary.json";
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw std::invalid_argument(where + ": no such folder");
  if (!fs::is_regular_file(summary, ec)) {
    throw std::invalid_argument(where + ": no summary.json; not a results folder of `seatbench run`");
  }
  const ResultsDoc doc = LoadResultsFile(summary.string());
  if (doc.kind != "matrix") throw std::invalid_argument(where + ": summary.json is not a matrix summary");
  if (doc.complete) {
    throw std::invalid_argument(where + ": the job is complete (summary.json \"complete\": true); nothing to resume");
  }
  const auto refuse = [&](const std::string& what) {
    throw std::invalid_argument(where + ": " + what +
                                "; resume with the binary, matrix, options and parameter files of the "
                                "interrupted job, or start it again without --resume");
  };
  // the binary: another revision or build could give other metrics
  const Json build = BuildInfo();
  for (const char* key : {"git_revision", "git_dirty", "compiler", "build_type"}) {
    if (doc.build.at(key) != build.at(key)) {
      refuse(std::string("written by another seatbench build (") + key + " " + doc.build.at(key).dump() +
             ", this binary " + build.at(key).dump() + ")");
    }
  }
  // the runs: done + missing must be this job's runs, exactly
  std::map<std::string, const RunRecord*> planned;
  for (const auto& r : job.plan) planned.emplace(RunLabel(r), &r);
  std::set<std::string> seen;
  InterruptedJob out;
  for (const RunResult& r : doc.runs) {
    const auto it = planned.find(r.key.Label());
    if (it == planned.end() || it->second->seed != r.key.seed) {
      refuse("the runs differ (run " + r.key.Label() + " seed " + std::to_string(r.key.seed) +
             " is not one of this job's: another matrix, filter, seed or repetition count)");
    }
    seen.insert(it->first);
    out.done.push_back(WithResult(*it->second, r));
  }
  for (const std::string& label : doc.missing_runs) {
    if (planned.count(label) == 0) refuse("the runs differ (missing run " + label + " is not one of this job's)");
    if (!seen.insert(label).second) refuse("summary.json lists " + label + " as done and missing");
  }
  for (const auto& [label, r] : planned) {
    if (seen.count(label) == 0) refuse("the runs differ (this job's run " + label + " is not in the folder: another matrix, filter or repetition count)");
  }

  // as written and read back (a non-finite value is null in the file)
  const Json parameters = Json::parse(job.parameters.dump());
  if (doc.parameters != parameters) {
    for (const auto& item : parameters.items()) {
      if (!doc.parameters.contains(item.key()) || doc.parameters.at(item.key()) != item.value()) {
        refuse("the parameters differ (block \"" + item.key() + "\")");
      }
    }
    refuse("the parameters differ (a block this job does not have)");
  }
  if (doc.shard != job.shard) refuse("another shard (--shard) of the matrix");

  // series of the completed runs, when the job saves them
  const fs::path series = fs::path(dir) / "series";
  if (fs::is_directory(series, ec) != job.save_series && !out.done.empty()) {
    refuse(job.save_series ? "the interrupted job ran without --save-series" : "the interrupted job ran with --save-series");
  }
  if (job.save_series) {
    for (const RunRecord& r : out.done) {
      const std::string name = "series/" + RunFileStem(r) + ".csv";
      out.series_files[name] = ReadTextFile((fs::path(dir) / name).string());
    }
  }
  return out;
}

}  // namespace seatbench::bench
