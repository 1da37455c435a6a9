#pragma once
// The regression commands, whole: compare two result sets and report (terminal, JSON,
// Markdown, HTML), and the committed baseline run, updated and checked (the CI gate).
#include <string>

#include "bench/jobs/job.hpp"
#include "bench/regression/compare.hpp"

namespace seatbench::bench {

// a default path of the repository (results/tolerances.json, results/baseline): as given when
// it exists from the working folder, else the same path in the repository the binary was built
// from (kSourceDir), so that the commands work from any folder
std::string RepositoryPath(const std::string& relative);

inline constexpr const char* kDefaultTolerancesFile = "results/tolerances.json";
inline constexpr const char* kDefaultBaselineDir = "results/baseline";

// output options shared by the commands that compare results (compare, baseline)
struct ComparisonOptions {
  std::string tolerances_file = kDefaultTolerancesFile;
  bool exact = false;
  bool json = false;
  bool all = false;  // list every moved metric (default: grouped beyond kListMovedUpTo)
  bool only_common = false;  // compare only the runs on both sides (Compare)
  std::string markdown_file;
};
Tolerances LoadComparisonTolerances(const ComparisonOptions& o);
// prints the comparison (table or JSON), writes the Markdown file; returns 1 on a regression
int ReportComparison(const Comparison& c, const ComparisonOptions& o);

// `seatbench compare BASELINE CURRENT`: 0 within tolerance, 1 on a regression
int RunCompareJob(const std::string& baseline, const std::string& current, const ComparisonOptions& options,
                  const std::string& html_file);

// `seatbench baseline run|update|check`: the baseline jobs (bench/regression/baseline.hpp)
// into `out_dir`; run afresh and compared with `baseline_dir`, which then takes them (update,
// refused when a run diverged: 1); or compared with it, the CI gate (check: 1 on a regression;
// `out_dir` may be empty). `baseline_dir` "results/baseline" is the repository's from any folder.
// `settings` (run, check: --preset, --params) go over the embedded defaults; each job keeps its
// duration. The baseline itself is always written from the embedded defaults.
int RunBaselineJob(const std::string& out_dir, const JobSettings& settings, bool quiet, int jobs);
int UpdateBaselineJob(std::string baseline_dir, const ComparisonOptions& options, bool quiet, int jobs);
int CheckBaselineJob(std::string baseline_dir, const std::string& out_dir, const JobSettings& settings,
                     const ComparisonOptions& options, bool quiet, int jobs);

}  // namespace seatbench::bench
