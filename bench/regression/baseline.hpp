#pragma once
// The regression baseline (README "Regression tracking"): the one definition of the CI
// matrix and of the short `reproduce` job, used both by `seatbench baseline update`
// (which regenerates results/baseline/) and by the CI gate `seatbench baseline check`.
// Both jobs use the embedded default parameters and seed 1, so the baseline depends on
// nothing but the code.
#include <map>
#include <string>
#include <vector>

#include "bench/studies/matrix.hpp"
#include "bench/results/results_io.hpp"

namespace seatbench::bench {

struct BaselineJob {
  std::string name;               // subfolder of the baseline: "ci", "reproduce"
  std::vector<MatrixSpec> parts;  // run one after the other into one summary (shared runs once)
  double duration_s = 10.0;
  bool paper_comparison = false;  // also write reproduce.md (ours beside the paper's tables)
};

// "ci": the paper's five controllers on paper_road (2 seeds) and hil_sine under mr, and
// on paper_road under ideal_active, every other registered controller on paper_road
// (2 seeds) under mr, 10 s; "reproduce": ReproduceMatrix(), 20 s (so that no run repeats
// one of "ci")
const std::vector<BaselineJob>& BaselineJobs();

struct BaselineRun {
  std::map<std::string, std::string> files;  // for WriteResultsDir: "ci/summary.json", …
  ResultSet results;                         // the same summaries, read back strictly
  int diverged = 0;
};

// runs every job (a few seconds in Release) over `base` (the embedded defaults for the baseline
// itself), each with its own duration; `jobs` runs in parallel (the results do not depend on it)
BaselineRun RunBaseline(const Config& base = {}, const ProgressFn& progress = {}, int jobs = 1);

}  // namespace seatbench::bench
