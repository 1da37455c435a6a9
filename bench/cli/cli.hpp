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

#include "bench/jobs/job.hpp"
#include "bench/jobs/realtime_job.hpp"
#include "bench/regression/regression_jobs.hpp"

namespace seatbench::bench {

// the whole command line: parses argv, loads --plugin files, runs the command; the exit status
// (0 done, 1 a result to look at, 2 unusable input, 128 + signal when interrupted)
int Main(int argc, char** argv);

struct CliCommand {
  CLI::App* app;
  std::function<int()> action;  // exit status; may throw std::invalid_argument (exit 2)
};

void AddJobOptions(CLI::App& cmd, JobOptions& o, const std::string& default_out);

// the check of every --seed option: an unsigned 64-bit integer (CLI11 alone would wrap -1 to
// 2^64 - 1, and CLI::NonNegativeNumber's message prints DBL_MAX in full)
CLI::Validator SeedValidator();
// --preset: an embedded preset's name or a preset file, applied before --params
void AddPresetOption(CLI::App& cmd, std::string& preset);
// --params as `run` takes it: a JSON parameter file, the option repeated for several, applied in
// order (ApplyJobSettings); `doc` says what the files hold
void AddParamsOption(CLI::App& cmd, std::vector<std::string>& params_files, const std::string& doc);
// --preset and --params as `run` takes them (ApplyJobSettings applies them): the preset, then
// every --params file in order
void AddParameterOptions(CLI::App& cmd, std::string& preset, std::vector<std::string>& params_files,
                         const std::string& params_doc);

// the check of a real-valued option: a number in [min, max] (`min_open`: above min, not at
// it; max = infinity: any finite number); unlike CLI::Range and CLI::PositiveNumber, it refuses nan
CLI::Validator NumberIn(double min, double max, bool min_open = false);

// --model: a damper model of the registry (damper/registry.hpp), or also "all" (`with_all`);
// DamperModelChoices() is "bingham | bouc_wen | tanh" for the help
CLI::Validator DamperModelValidator(bool with_all);
std::string DamperModelChoices();
// the fits identify runs, in fit order: "tanh | bouc_wen | bingham | bouc_wen_n | ..."
std::string DamperFitChoices();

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

// the options of the studies over one configuration (tune, robust): --params, --matrix (scenario
// definitions), --layer, --duration (default 20 s), --seed, --jobs (`jobs_doc` says what runs in
// parallel), --out
void AddStudyOptions(CLI::App& cmd, StudyOptions& o, const std::string& default_out, const std::string& jobs_doc);

// the options both ends of a plant link take alike (realtime, plant-server)
void AddPlantOptions(CLI::App& cmd, PlantOptions& o);

// the options shared by the commands that compare results (compare, baseline check)
void AddComparisonOptions(CLI::App& cmd, ComparisonOptions& o);

}  // namespace seatbench::bench
