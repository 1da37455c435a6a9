#pragma once
// Human- and machine-readable output of a matrix: the paper's Tables 3–5, the
// side-by-side comparison with the paper's values (SPEC §9), the summary JSON.
#include <map>
#include <span>
#include <string>
#include <vector>

#include "bench/config.hpp"
#include "bench/matrix.hpp"

namespace seatbench::bench {

// results schema (README "Results schema"); a new key is a minor bump with a migration
// in bench/results_io.cpp, a changed meaning a major bump
inline constexpr int kSchemaVersionMajor = 1;
inline constexpr int kSchemaVersionMinor = 2;

// git revision, dirty flag, compiler, build type and host name of this binary
Json BuildInfo();

// metrics averaged over repetitions, keyed by (scenario, layer, controller)
struct GroupKey {
  std::string scenario;
  controllers::ActuationLayer layer;
  std::string controller;
  auto operator<=>(const GroupKey&) const = default;
};
std::map<GroupKey, Metrics> MeanOverRepetitions(const std::vector<RunRecord>& records);

// Tables 3 (acceleration), 4 (velocity), 5 (displacement) per scenario and layer
std::string PaperTables(const std::vector<RunRecord>& records);

// SPEC §9 (Paper): Table 4 (seat velocity) and the acceleration and displacement RMS
// reductions (%), in the paper's controller order
struct PaperRow {
  const char* controller;
  double vel_max, vel_min, vel_mean, vel_rms, vel_red;
  double acc_red, disp_red;
};
std::span<const PaperRow> PaperRows();

// our Tables 3–5 for the paper road beside the paper's values with a gap column,
// per layer, and whether the paper's ranking holds
std::string ReproduceTables(const std::vector<RunRecord>& records, const std::string& scenario);

// per scenario and layer: each controller's seat-acceleration RMS (mean ± sample
// standard deviation over seeds) and its reduction vs passive
std::string MatrixSummaryTable(const std::vector<RunRecord>& records);

// the paper's HIL quantities for every scenario run on the hil layer: demanded vs
// produced force, cylinder vs model stroke, passive − backstepping_smc seat RMS
std::string HilTables(const std::vector<RunRecord>& records);

// "paper_road__smc__mr__rep0": the name of its files in runs/ and series/
std::string RunFileStem(const RunRecord& record);

// "paper_road/smc/mr/rep0", as RunKey::Label
std::string RunLabel(const RunRecord& record);

// "## Failed runs": every diverged run with its message (time and state at failure);
// empty when none failed
std::string FailedRunsTable(const std::vector<RunRecord>& records);

// one JSON document for a run (schema, build, parameters, seed, metrics with units)
Json RunJson(const RunRecord& record, const Json& parameters);

// the whole matrix: schema, build, parameters, every run's metrics; "complete" (false
// when runs are missing, listed in "missing_runs") and "failed_runs" (the diverged ones)
Json SummaryJson(const Json& parameters, const std::vector<RunRecord>& records);

// one CSV of a run's series (time, road, states, reference, errors, forces, voltage)
std::string SeriesCsv(const Series& series);

}  // namespace seatbench::bench
