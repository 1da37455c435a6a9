#include "bench/jobs/resume.hpp"

#include <filesystem>
#include <set>
#include <stdexcept>

#include "bench/engine/build_info.hpp"
#include "bench/results/results_io.hpp"
#include "bench/results/run_journal.hpp"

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
  // the runs: done (in the summary, then in the journal) + missing must be this job's runs, exactly
  std::map<std::string, const RunRecord*> planned;
  for (const auto& r : job.plan) planned.emplace(RunLabel(r), &r);
  std::set<std::string> seen;
  InterruptedJob out;
  const auto take = [&](const RunResult& r) {
    const auto it = planned.find(r.key.Label());
    if (it == planned.end() || it->second->seed != r.key.seed) {
      refuse("the runs differ (run " + r.key.Label() + " seed " + std::to_string(r.key.seed) +
             " is not one of this job's: another matrix, filter, seed or repetition count)");
    }
    if (seen.insert(it->first).second) out.done.push_back(WithResult(*it->second, r));
  };
  for (const RunResult& r : doc.runs) take(r);
  const std::size_t in_summary = out.done.size();
  JournalContents journal = ReadJournal(dir);
  if (!journal.dropped.empty()) out.notes.push_back(journal.dropped);
  out.journal_bytes = journal.intact_bytes;
  for (const RunResult& r : journal.runs) take(r);
  std::set<std::string> missing;
  for (const std::string& label : doc.missing_runs) {
    if (planned.count(label) == 0) refuse("the runs differ (missing run " + label + " is not one of this job's)");
    if (!missing.insert(label).second) refuse("summary.json lists " + label + " as missing twice");
  }
  for (std::size_t i = 0; i < in_summary; ++i) {
    if (missing.count(RunLabel(out.done[i])) != 0) refuse("summary.json lists " + RunLabel(out.done[i]) + " as done and missing");
  }
  for (const auto& [label, r] : planned) {
    if (seen.count(label) == 0 && missing.count(label) == 0) {
      refuse("the runs differ (this job's run " + label + " is not in the folder: another matrix, filter or repetition count)");
    }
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

  // series of the completed runs, when the job saves them: a run whose series file is not
  // there (power loss between the two) runs again
  const fs::path series = fs::path(dir) / "series";
  if (fs::is_directory(series, ec) != job.save_series && !out.done.empty()) {
    refuse(job.save_series ? "the interrupted job ran without --save-series" : "the interrupted job ran with --save-series");
  }
  if (job.save_series) {
    std::vector<RunRecord> kept;
    for (RunRecord& r : out.done) {
      const std::string name = "series/" + RunFileStem(r) + ".csv";
      const fs::path file = fs::path(dir) / name;
      if (!fs::is_regular_file(file, ec)) {
        out.notes.push_back(file.string() + ": not there; its run runs again");
        continue;
      }
      out.series_files[name] = ReadTextFile(file.string());
      kept.push_back(std::move(r));
    }
    out.done = std::move(kept);
  }
  return out;
}

}  // namespace seatbench::bench
