#pragma once
// Resuming an interrupted matrix (`seatbench run --resume DIR`): the folder of a job that
// did not complete holds summary.json with "complete": false (written before the first run,
// and again when SIGINT or SIGTERM stops the job) and the run journal (run_journal.hpp) of
// the runs completed since, so a job killed by anything can be finished. Only the same job may
// finish it: same binary (revision, dirty flag, compiler, build type), same resolved
// parameters, same runs (matrix, filters, seed, repetitions, shard) and the same
// --save-series; anything else is refused, naming what differs.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "bench/studies/matrix.hpp"
#include "bench/results/results_io.hpp"

namespace seatbench::bench {

struct InterruptedJob {
  std::vector<RunRecord> done;                      // its completed runs, metrics as written
  std::map<std::string, std::string> series_files;  // "series/<stem>.csv" → text
  std::uintmax_t journal_bytes = 0;                 // the run journal's intact prefix, kept
  std::vector<std::string> notes;                   // what was dropped (a torn record), to say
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

// reads DIR/summary.json, the run journal and the completed runs' series; throws std::invalid_argument
// naming DIR when it is missing, not a results folder, complete, or of another job
InterruptedJob LoadInterruptedJob(const std::string& dir, const JobIdentity& job);

// a run read back from a results file: `identity` (names, layer, repetition, seed, block,
// group) with the file's outcome (status, message, failure, metrics, timing)
RunRecord WithResult(RunRecord identity, const RunResult& r);

}  // namespace seatbench::bench
