#pragma once
// The versioned results schema (README "Results schema"): writing a run's and a matrix's
// JSON and a run's series CSV, and the strict loader that reads them back. A file of
// another major version is refused, an older minor version is migrated to the current
// one, a newer minor version is refused (this binary cannot know what its new keys mean).
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "bench/engine/metrics.hpp"
#include "bench/engine/run_record.hpp"
#include "plant/param_json.hpp"

namespace seatbench::bench {

using Json = plant::Json;

// results schema (README "Results schema"); a new key is a minor bump with a migration
// in bench/results/results_io.cpp, a changed meaning a major bump
inline constexpr int kSchemaVersionMajor = 1;
inline constexpr int kSchemaVersionMinor = 5;

// "paper_road__smc__mr__rep0": the name of its files in runs/ and series/
std::string RunFileStem(const RunRecord& record);

// one JSON document for a run (schema, build, parameters, seed, metrics with units)
Json RunJson(const RunRecord& record, const Json& parameters);

// a run's entry in a summary's "runs" (names, seed, status, metrics, timing): what a run
// JSON holds under "run" and a record of the run journal
Json RunEntryJson(const RunRecord& record);

// the whole matrix: schema, build, parameters, every run's metrics; "complete" (false
// when runs are missing, listed in "missing_runs") and "failed_runs" (the diverged ones)
Json SummaryJson(const Json& parameters, const std::vector<RunRecord>& records);

// one CSV of a run's series (time, road, states, reference, errors, forces, voltage), every
// `every`-th sample from the first (decimated without a filter: for plotting, not for spectra)
std::string SeriesCsv(const Series& series, std::size_t every = 1);

// the unit of a metric from its name's suffix ("seat_a_w_m_per_s2" → "m/s^2", "_pct" → "%",
// a count or ratio → "1"); empty when the name carries none
std::string_view MetricUnit(std::string_view metric);

// a run's block as the tables and the Python module name it: the block's name (`names` by block
// index, summary.json "blocks"), or its index where it has none (the baseline's jobs, which name
// no block; folders written before the names, whose CSV files hold indices)
std::string BlockLabel(const std::vector<std::string>& names, int block);

// tidy tables of a job's runs (not-run ones left out), for pandas or R without flattening:
// metrics.csv, long: block, scenario, controller, layer, repetition, seed, metric, value, unit
// (one row per run and metric; a non-finite value is empty);
// runs.csv, wide: the same keys, status and wall_time_s, then one column per metric (sorted).
// `block` is BlockLabel of `block_names` (quoted as CSV where a name holds a comma or a quote).
std::string MetricsCsv(const std::vector<RunRecord>& records, const std::vector<std::string>& block_names = {});
std::string RunsCsv(const std::vector<RunRecord>& records, const std::vector<std::string>& block_names = {});

// what identifies a run across two results files
struct RunKey {
  std::string scenario;
  std::string controller;
  std::string layer;
  int repetition = 0;
  std::uint64_t seed = 0;
  auto operator<=>(const RunKey&) const = default;

  // "paper_road/smc/mr/rep0"
  std::string Label() const;
};

struct RunResult {
  RunKey key;
  std::string status;   // "ok" or "diverged"
  std::string message;  // why it diverged
  RunFailure failure;   // where a diverged run stopped (1.2; zero in older files)
  Metrics metrics;      // null in the file (a non-finite value) reads as NaN
  double wall_time_s = 0.0;
  RunTiming timing;     // zero when the file has none
};

// one results document (a matrix summary.json or a single run's JSON), migrated to the
// current schema
struct ResultsDoc {
  std::string source;               // the file it came from
  std::string schema_version_read;  // as written in the file, before migration
  std::string kind;                 // "matrix" or "run"
  Json build;                       // git_revision, git_dirty, compiler, build_type, host
  Json parameters;                  // resolved parameters with unit and provenance
  std::vector<RunResult> runs;
  Json shard;                             // a shard's "shard" object; null otherwise
  Json blocks = Json::array();            // "blocks": every block, named (1.5); before, those with parameters of their own
  bool complete = true;                   // false: an interrupted matrix (1.2)
  std::vector<std::string> missing_runs;  // its runs not done, as RunKey::Label
};

// a set of jobs: one summary.json (job ""), a results folder holding summary.json (job
// ""), or a folder of jobs DIR/<job>/summary.json (results/baseline: "ci", "reproduce")
using ResultSet = std::map<std::string, ResultsDoc>;

// one upgrade step of the schema: turns a document of minor version `from_minor` into
// one of `from_minor + 1`
struct Migration {
  int from_minor;
  void (*apply)(Json& doc);
  const char* what;
};

// the migrations of the current major version, oldest first
const std::vector<Migration>& SchemaMigrations();

// "major.minor" → {major, minor}; throws naming `source` on anything else
std::pair<int, int> ParseSchemaVersion(const Json& version, const std::string& source);

// checks the version against (current_major, current_minor) and applies `migrations`
// from the document's minor version up; throws std::invalid_argument naming `source`
Json MigrateResults(Json doc, const std::string& source, int current_major, int current_minor,
                    const std::vector<Migration>& migrations);

// a run entry (RunEntryJson) read back, strictly; errors name the JSON path `path`
RunResult ParseRunEntry(const Json& entry, const std::string& path);

// strict: unknown keys, wrong types and missing fields throw std::invalid_argument
// "<source>: $.runs[3].metrics.x: ..."
ResultsDoc ParseResults(const Json& doc, const std::string& source);

// reads a file; a syntax error names the file and the byte position
ResultsDoc LoadResultsFile(const std::string& path);

// a file, a results folder or a folder of jobs (see ResultSet); throws when nothing
// readable is there
ResultSet LoadResultSet(const std::string& path);


}  // namespace seatbench::bench
