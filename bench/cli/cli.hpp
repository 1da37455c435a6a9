#pragma once
// Pieces shared by the seatbench subcommands. Each command lives in its own
// cmd_<name>.cpp with one Add<Name>Command() that declares its options on the app and
// returns the action to run when it is selected; main.cpp lists them.
#include <CLI/CLI.hpp>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "bench/engine/config.hpp"
#include "bench/studies/matrix.hpp"

namespace seatbench::bench {

// the whole command line: parses argv, loads --plugin files, runs the command; the exit status
// (0 done, 1 a result to look at, 2 unusable input, 128 + signal when interrupted)
int Main(int argc, char** argv);

struct CliCommand {
  CLI::App* app;
  std::function<int()> action;  // exit status; may throw std::invalid_argument (exit 2)
};

// options shared by the jobs that run a matrix (run, reproduce)
struct JobOptions {
  std::string preset;  // embedded preset name or preset file, applied before params_file
  std::string params_file;
  std::string out_dir;
  std::optional<std::uint64_t> seed;  // else the configured seed
  double duration_s = 0.0;            // 0: the configured duration
  bool save_series = false;
  double series_rate_hz = 0.0;  // --series-rate: the rate of the saved series (0: the control rate)
  std::optional<int> repetitions;     // else the matrix's
  int jobs = 1;                       // runs in parallel (set to the core count by AddJobOptions)
  Json shard;                         // run --shard: written to summary.json as "shard"
  std::vector<std::string> controller_order;  // else the records' order (shards: the matrix's)
};

void AddJobOptions(CLI::App& cmd, JobOptions& o, const std::string& default_out);

// the check of every --seed option: an unsigned 64-bit integer (CLI11 alone would wrap -1 to
// 2^64 - 1, and CLI::NonNegativeNumber's message prints DBL_MAX in full)
CLI::Validator SeedValidator();

// what a job sets over the embedded defaults, in this order: an embedded preset (name or file),
// the parameters (a --params file, or the same JSON as `params`, labelled `params_source`), the
// seed, and the duration (`duration_name` prefixes its errors; `duration_source` is its origin).
// Shared by `run`'s options and the Python module's arguments.
struct JobSettings {
  std::string preset;
  std::string params_file;
  const Json* params = nullptr;
  std::string params_source;
  std::optional<std::uint64_t> seed;
  double duration_s = 0.0;  // 0 (or NaN): the configured duration
  std::string duration_name = "--duration";
  std::string duration_source = "command line --duration";
};
Config ApplyJobSettings(Config base, const JobSettings& s);

// `base` with the preset, the parameter file (if any) and the command-line overrides applied
Config LoadJobConfig(const JobOptions& o, Config base = {});

// "ideal_active,mr" → layers; throws naming an unknown layer
std::vector<controllers::ActuationLayer> ParseLayers(const std::vector<std::string>& names);

// one line per finished run on stderr, with elapsed time and an estimate of the rest
ProgressFn StderrProgress();

// the results' parameters block: DescribeConfig over the job's controllers and scenarios
Json JobParameters(const JobOptions& o, const Config& config, const MatrixSpec& matrix,
                   const std::vector<RunRecord>& records);

// writes the results folder (summary, one JSON per run, optional series, `extra` files)
// and returns the number of diverged runs; missing runs (an interrupted job) are listed
// in the summary only. The runs of a block in `blocks` that sets its own parameters are
// described with them (and the summary lists those blocks under "blocks").
int WriteJob(const JobOptions& o, const Config& config, const MatrixSpec& matrix,
             const std::vector<RunRecord>& records, const std::map<std::string, std::string>& extra,
             const std::vector<MatrixSpec>& blocks = {});

CliCommand AddRunCommand(CLI::App& app);
CliCommand AddReproduceCommand(CLI::App& app);
CliCommand AddListCommand(CLI::App& app);
CliCommand AddIdentifyCommand(CLI::App& app);
CliCommand AddDamperCommand(CLI::App& app);
CliCommand AddCompareCommand(CLI::App& app);
CliCommand AddBaselineCommand(CLI::App& app);
CliCommand AddHistoryCommand(CLI::App& app);
CliCommand AddMergeCommand(CLI::App& app);
CliCommand AddCalibrateCommand(CLI::App& app);
CliCommand AddTuneCommand(CLI::App& app);
CliCommand AddRobustCommand(CLI::App& app);
CliCommand AddRealtimeCommand(CLI::App& app);
CliCommand AddPlantServerCommand(CLI::App& app);

// options shared by the studies over one configuration (tune, robust): --params, --matrix
// (scenario definitions), --layer, --duration (default 20 s), --seed, --jobs, --out
struct StudyOptions {
  JobOptions job;
  std::string matrix_file;
  std::string layer = "mr";
};
void AddStudyOptions(CLI::App& cmd, StudyOptions& o, const std::string& default_out,
                     const std::string& jobs_doc);
// the default matrix's (or the --matrix file's) scenario definitions, then the parameter
// file and the command-line overrides
Config LoadStudyConfig(const StudyOptions& o);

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
  std::string markdown_file;
};
struct Comparison;
struct Tolerances;
void AddComparisonOptions(CLI::App& cmd, ComparisonOptions& o);
Tolerances LoadComparisonTolerances(const ComparisonOptions& o);
// prints the comparison (table or JSON), writes the Markdown file; returns 1 on a regression
int ReportComparison(const Comparison& c, const ComparisonOptions& o);

}  // namespace seatbench::bench
