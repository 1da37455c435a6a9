#pragma once
// The matrix jobs of `seatbench run` and `seatbench reproduce`, whole: the matrix and the
// selection of its runs, an interrupted job resumed, a shard, the runs, the headline on
// stdout, the report and the results folder.
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "bench/jobs/job.hpp"

namespace seatbench::bench {

// which runs of a matrix a job keeps: --controllers (a registered law the matrix does not run
// joins every block), --add-controllers (to every block), --scenarios, --layers (replace)
struct MatrixSelection {
  std::vector<std::string> controllers, add_controllers, scenarios, layers;
};
// applies the selection (and `repetitions`, when given) to `m`; throws naming an unknown name
void SelectRuns(MatrixDefinition& m, const MatrixSelection& s, std::optional<int> repetitions = {});

// where a matrix job's matrix comes from: the embedded default (neither given), a matrix file,
// or a matrix given as JSON (`json`; `json_source` names it in errors)
struct MatrixSource {
  std::string file;
  const Json* json = nullptr;
  std::string json_source = "matrix";
};
// a matrix job before its first run, as `seatbench run` and the Python module's run_matrix
// build it: the matrix of `source` over the embedded defaults, the job's settings applied to the
// configuration that leaves (`apply`: LoadJobConfig or ApplyJobSettings), then the selection
struct PreparedMatrixJob {
  Config config;
  MatrixDefinition matrix;
};
PreparedMatrixJob PrepareMatrixJob(const MatrixSource& source, const std::function<Config(Config)>& apply,
                                    const MatrixSelection& selection, std::optional<int> repetitions);

struct MatrixJobRequest {
  JobOptions job;
  std::string matrix_file;  // empty: the embedded default matrix
  MatrixSelection selection;
  std::string shard;       // "K/N", empty: the whole matrix
  std::string resume_dir;  // an interrupted job's folder to finish
  int tune_budget = 0;     // run --tune: tune the untuned laws of each frontier block first (0: no)
  RunControl::Isolate isolate = RunControl::Isolate::kNone;  // run --isolate, --isolate-all
};
// runs the job; returns the exit status (0, 1 when a run diverged, 128 + signal when
// interrupted); throws std::invalid_argument on unusable input before any run
int RunMatrixJob(MatrixJobRequest r);

// `seatbench reproduce`: the paper's five laws on the paper road under three layers, the
// verdict and Tables 3–5 beside the paper's; `with_presets`: the same roads under every
// embedded preset for the closest one
int RunReproduceJob(const JobOptions& job, bool with_presets);

}  // namespace seatbench::bench
