#include "bench/regression/regression_jobs.hpp"

#include <filesystem>
#include <iostream>

#include "bench/engine/build_info.hpp"
#include "bench/jobs/job.hpp"
#include "bench/regression/baseline.hpp"
#include "bench/results/atomic_output.hpp"

namespace seatbench::bench {

namespace {

// runs the baseline jobs over `settings`; a diverged run makes the results unusable as a baseline
BaselineRun RunJobsOrThrow(const JobSettings& settings, bool quiet, int jobs) {
  BaselineRun run = RunBaseline(ApplyJobSettings(Config{}, settings), quiet ? ProgressFn{} : StderrProgress(), jobs);
  if (run.diverged > 0) {
    std::cerr << run.diverged << " run(s) diverged; their messages:\n";
    for (const auto& [job, doc] : run.results) {
      for (const auto& r : doc.runs) {
        if (r.status != "ok") std::cerr << "  " << job << ": " << r.key.Label() << ": " << r.message << "\n";
      }
    }
  }
  return run;
}

// the repository's baseline when run from another folder
std::string BaselineDir(const std::string& dir) {
  return dir == kDefaultBaselineDir ? RepositoryPath(dir) : dir;
}

}  // namespace

std::string RepositoryPath(const std::string& relative) {
  std::error_code ec;
  if (std::filesystem::exists(relative, ec)) return relative;
  const std::filesystem::path in_repository = std::filesystem::path(kSourceDir) / relative;
  return std::filesystem::exists(in_repository, ec) ? in_repository.string() : relative;
}

Tolerances LoadComparisonTolerances(const ComparisonOptions& o) {
  if (o.exact) return ExactTolerances();
  return LoadTolerancesFile(o.tolerances_file == kDefaultTolerancesFile ? RepositoryPath(o.tolerances_file)
                                                                        : o.tolerances_file);
}

int ReportComparison(const Comparison& c, const ComparisonOptions& o) {
  if (o.json) {
    std::cout << ComparisonJson(c).dump(2) << "\n";
  } else {
    std::cout << ComparisonText(c, o.all);
  }
  if (!o.markdown_file.empty()) {
    WriteFileAtomic(o.markdown_file, ComparisonMarkdown(c));
  }
  return c.Regressed() ? 1 : 0;
}

int RunCompareJob(const std::string& baseline_path, const std::string& current_path,
                  const ComparisonOptions& options, const std::string& html_file) {
  // where the pages go, before anything is read
  for (const std::string* file : {&html_file, &options.markdown_file}) {
    if (!file->empty()) CheckOutputFile(*file);
  }
  // the folders first: a missing one is the likelier mistake
  const ResultSet baseline = LoadResultSet(baseline_path);
  const ResultSet current = LoadResultSet(current_path);
  // jobs matched by subfolder name: a jobs folder against one results folder matches nothing
  if (IsJobsFolder(baseline) != IsJobsFolder(current)) {
    const bool jobs_first = IsJobsFolder(baseline);
    const std::string& jobs_path = jobs_first ? baseline_path : current_path;
    const std::string one_job = (std::filesystem::path(jobs_path) / (jobs_first ? baseline : current).begin()->first).string();
    throw std::invalid_argument(
        "BASELINE " + baseline_path + " is " + ResultSetShape(baseline, baseline_path) + ", CURRENT " + current_path +
        " is " + ResultSetShape(current, current_path) + ": runs are matched job by job, so nothing would match. Pass "
        "one job's folder of " + (jobs_first ? "BASELINE" : "CURRENT") + " instead (e.g. " + one_job +
        "), or a jobs folder on both sides");
  }
  const Tolerances tolerances = LoadComparisonTolerances(options);
  const Comparison c = Compare(baseline, current, tolerances, options.only_common);
  if (!html_file.empty()) WriteFileAtomic(html_file, ComparisonHtml(baseline, current, c));
  return ReportComparison(c, options);
}

int RunBaselineJob(const std::string& out_dir, const JobSettings& settings, bool quiet, int jobs) {
  // where the results go, before the jobs run
  CheckResultsDirReplaceable(out_dir);
  const BaselineRun r = RunJobsOrThrow(settings, quiet, jobs);
  WriteResultsDir(out_dir, r.files);
  std::cerr << "wrote " << out_dir << "\n";
  return r.diverged > 0 ? 1 : 0;
}

int UpdateBaselineJob(std::string baseline_dir, const ComparisonOptions& options, bool quiet, int jobs) {
  baseline_dir = BaselineDir(baseline_dir);
  CheckResultsDirReplaceable(baseline_dir);
  if (!options.markdown_file.empty()) CheckOutputFile(options.markdown_file);
  const Tolerances tolerances = LoadComparisonTolerances(options);
  const BaselineRun r = RunJobsOrThrow({}, quiet, jobs);
  if (r.diverged > 0) {
    std::cerr << "baseline not written: a baseline must not contain diverged runs\n";
    return 1;
  }
  std::error_code ec;
  if (std::filesystem::exists(baseline_dir, ec) && !std::filesystem::is_empty(baseline_dir, ec)) {
    const Comparison changes = Compare(LoadResultSet(baseline_dir), r.results, tolerances);
    std::cout << "changes against the previous baseline:\n\n" << ComparisonText(changes);
  } else {
    std::cout << "no previous baseline at " << baseline_dir << "\n";
  }
  WriteResultsDir(baseline_dir, r.files);
  std::cerr << "wrote " << baseline_dir << "; review the changes and commit it\n";
  return 0;
}

int CheckBaselineJob(std::string baseline_dir, const std::string& out_dir, const JobSettings& settings,
                     const ComparisonOptions& options, bool quiet, int jobs) {
  baseline_dir = BaselineDir(baseline_dir);
  if (!out_dir.empty()) CheckResultsDirReplaceable(out_dir);
  if (!options.markdown_file.empty()) CheckOutputFile(options.markdown_file);
  const Tolerances tolerances = LoadComparisonTolerances(options);
  const ResultSet baseline = LoadResultSet(baseline_dir);
  if (!IsJobsFolder(baseline)) {
    throw std::invalid_argument("--baseline " + baseline_dir + " is " + ResultSetShape(baseline, baseline_dir) +
                                ", the baseline jobs are a jobs folder (one subfolder per job): pass a folder that "
                                "`seatbench baseline update` or `baseline run` wrote");
  }
  const BaselineRun r = RunJobsOrThrow(settings, quiet, jobs);
  if (!out_dir.empty()) WriteResultsDir(out_dir, r.files);
  const int status = ReportComparison(Compare(baseline, r.results, tolerances, options.only_common), options);
  if (status != 0 && !options.json) {
    if (settings.preset.empty() && settings.params_files.empty()) {
      std::cout << "\nIf the change is intended: seatbench baseline update, review, commit " << baseline_dir << ".\n";
    } else {
      std::cout << "\nThe jobs ran with --preset/--params over the embedded defaults, which the baseline is not: "
                   "the changes are theirs as well as the code's.\n";
    }
  }
  return status;
}

}  // namespace seatbench::bench
