#pragma once
// Resuming an interrupted matrix (`seatbench run --resume DIR`): the folder a job wrote
// when SIGINT or SIGTERM stopped it holds summary.json with "complete": false and the
// names of its missing runs, and the files of its completed runs. Only the same job may
// finish it: same binary (revision, dirty flag, compiler, build type), same resolved
// parameters, same runs (matrix, filters, seed, repetitions, shard) and the same
// --save-series; anything else is refused, naming what differs.
#include <map>
#include <string>
#include <vector>

#include "bench/studies/matrix.hpp"
#include "bench/results/results_io.hpp"

namespace seatbench::bench {

struct InterruptedJob {
  std::vector<RunRecord> done;                      // its completed runs, metrics as written
  std::map<std::string, std::string> series_files;  // "series/<stem>.csv" → text
};

// what this invocation would write: its parameters block, its "shard" object (null
// unsharded), and every run of the job in order (RunMatrixDefinition with the stop flag
// raised before the first run: keys only, all missing)
struct JobIdentity {
  Json parameters;
  Json shard;
  std::vector<RunRecord> plan;
  bool save_series = false;
};

// reads DIR/summary.json and the completed runs' series; throws std::invalid_argument
// naming DIR when it is missing, not a results folder, complete, or of another job
InterruptedJob LoadInterruptedJob(const std::string& dir, const JobIdentity& job);

// a run read back from a results file: `identity` (names, layer, repetition, seed, block,
// group) with the file's outcome (status, message, failure, metrics, timing)
RunRecord WithResult(RunRecord identity, const RunResult& r);

}  // namespace seatbench::bench
