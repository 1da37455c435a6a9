#pragma once
// A job's configuration and its results folder, for every command and the Python module:
// the settings a job applies over the embedded defaults, the progress it prints, the
// parameters block its results carry, and the folder it writes (summary, a JSON per run,
// series, CSV tables). The orchestration layer: it calls the studies, the store and the
// report, and the command line calls it.
#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "bench/engine/config.hpp"
#include "bench/engine/preset.hpp"
#include "bench/results/run_journal.hpp"
#include "bench/studies/matrix.hpp"
#include "bench/studies/matrix_file.hpp"

namespace seatbench::bench {

// options shared by the jobs that run a matrix (run, reproduce) and the studies and listings that
// read a configuration (tune, robust, calibrate, list)
struct JobOptions {
  std::string preset;  // embedded preset name or preset file, applied before params_files
  std::vector<std::string> params_files;  // --params, applied in order
  std::string out_dir;
  std::optional<std::uint64_t> seed;  // else the configured seed
  double duration_s = 0.0;            // 0: the configured duration
  bool save_series = false;
  double series_rate_hz = 0.0;  // --series-rate: the rate of the saved series (0: the control rate)
  std::optional<int> repetitions;     // else the matrix's
  int jobs = 1;                       // runs in parallel (set to the core count by AddJobOptions)
  Json shard;                         // run --shard: written to summary.json as "shard"
  std::vector<std::string> controller_order;  // else the records' order (shards: the matrix's)
  std::vector<std::string> block_names;       // the matrix's blocks' names (summary.json "blocks")
};

// what a job sets over the embedded defaults, in this order: an embedded preset (name or file),
// the parameters (each --params file in order, then the same JSON as `params`, labelled
// `params_source`), the seed, and the duration (`duration_name` prefixes its errors;
// `duration_source` is its origin). Shared by `run`'s options, `baseline run|check` and the
// Python module's arguments.
struct JobSettings {
  std::string preset;
  std::vector<std::string> params_files;
  const Json* params = nullptr;
  std::string params_source;
  std::optional<std::uint64_t> seed;
  double duration_s = 0.0;  // 0 (or NaN): the configured duration
  std::string duration_name = "--duration";
  std::string duration_source = "command line --duration";
};
Config ApplyJobSettings(Config base, const JobSettings& s);

// `base` with the preset, the parameter files (in order) and the command-line overrides applied
Config LoadJobConfig(const JobOptions& o, Config base = {});

// what the job's --preset and --params set over the embedded defaults, as one preset named
// `name`: the preset's fields, then each file's over them in order, every field labelled as
// `config` (the job's configuration) labels it; `run --preset` with it runs on the same plant
Preset JobParametersPreset(const JobOptions& o, const Config& config, const std::string& name, const std::string& doc);

// "preset seat and a.json, b.json", "a.json" (empty when the job has neither): the job's
// parameters in words
std::string ParametersDoc(const JobOptions& o);

// " --preset P --params A --params B" (empty when the job has neither): how the job's parameters
// were given, for the command a results file records
std::string ParameterOptionsText(const JobOptions& o);

// "ideal_active,mr" → layers; throws naming an unknown layer
std::vector<controllers::ActuationLayer> ParseLayers(const std::vector<std::string>& names);

// one line per finished run on stderr, with elapsed time and an estimate of the rest
ProgressFn StderrProgress();

// the summary's fields derived from all its runs: "frontiers" and "passive_seats" (absent when
// the runs have none), set or replaced
void SetDerivedSummaryFields(Json& summary, const std::vector<RunRecord>& records);

// the summary of a matrix job: SummaryJson (the runs), the passive frontiers and the passive
// seats derived from them (docs/model.md §12.4, §12.6) and "blocks": every block of `blocks`
// with its name (`names`; "" where none is given), preset, parameters and scenarios
Json MatrixSummaryJson(const Json& parameters, const std::vector<RunRecord>& records,
                       const std::vector<MatrixSpec>& blocks = {}, const std::vector<std::string>& names = {});

// the blocks that set parameters of their own (MatrixSpec::HasOwnParameters): each one's
// resolved parameters (DescribeConfig over its controllers and scenarios), by block index
std::map<int, Json> OwnBlockParameters(const Config& job, const std::vector<MatrixSpec>& blocks,
                                       const std::vector<RunRecord>& records);

// the results' parameters block: DescribeConfig over the job's controllers and scenarios
Json JobParameters(const JobOptions& o, const Config& config, const MatrixSpec& matrix,
                   const std::vector<RunRecord>& records);

// the saved series' decimation: every how many control periods a row is written (--series-rate)
std::size_t SeriesEvery(const JobOptions& o, const Config& config);

// the job's identity, before its first run: the results folder o.out_dir holding only
// summary.json ("complete": false, every run of `plan` missing), which `--resume` can finish
void WriteJobStart(const JobOptions& o, const Config& config, const MatrixSpec& matrix,
                   const std::vector<RunRecord>& plan, const std::vector<MatrixSpec>& blocks = {});

// `next` after each completed run is made durable in o.out_dir: before the first, `start`
// (WriteJobStart for a new job; empty for a resumed one) and the run journal opened (cut
// back to `keep_bytes`); then, run by run, its series file (with --save-series) and its
// record in the journal. Throws what RunJournal::Append throws.
ProgressFn JournalRuns(const JobOptions& o, const Config& config, std::function<void()> start,
                       std::uintmax_t keep_bytes, ProgressFn next);

// "DIR keeps the K of N runs that completed": the runs of a job of `runs` runs in its
// unfinished folder `dir` (its summary's and its run journal's)
std::string KeptRunsNote(const std::string& dir, std::size_t runs);

// what to do when a job of `runs` runs stopped on a full disk writing `dir`: the runs kept,
// the free space there and the space the rest of the job needs (estimated from its journal),
// and the --resume that finishes it
std::string DiskFullAdvice(const std::string& dir, std::size_t runs);

// writes the results folder (summary, one JSON per run, optional series, `extra` files)
// and returns the number of diverged runs; missing runs (an interrupted job) are listed
// in the summary only. The runs of a block in `blocks` that sets its own parameters are
// described with them (and the summary lists those blocks under "blocks").
int WriteJob(const JobOptions& o, const Config& config, const MatrixSpec& matrix,
             const std::vector<RunRecord>& records, const std::map<std::string, std::string>& extra,
             const std::vector<MatrixSpec>& blocks = {});

// `seatbench list WHAT` with the job's preset and parameter file applied: prints the listing,
// returns 0
int RunListJob(const std::string& what, const JobOptions& job);

// options shared by the studies over one configuration (tune, robust): --params, --matrix
// (scenario definitions), --layer, --duration (default 20 s), --seed, --jobs, --out
struct StudyOptions {
  JobOptions job;
  std::string matrix_file;
  std::string layer = "mr";
};
// the default matrix's (or the --matrix file's) scenario definitions, then the parameter
// file and the command-line overrides
Config LoadStudyConfig(const StudyOptions& o);

}  // namespace seatbench::bench
