#pragma once
// The metric history (results/history.jsonl): one JSON line per git revision with the
// key metrics of a result set, appended by `seatbench history append` and shown as a
// trend table by `seatbench history show`. Appending a revision that is already there
// merges into its line (the job's runs replace their earlier values, another job's stay), so
// re-running a revision does not grow the file and a second job at it loses nothing.
#include <map>
#include <string>
#include <vector>

#include "bench/results/results_io.hpp"

namespace seatbench::bench {

struct HistoryEntry {
  std::string revision;
  bool dirty = false;
  std::string recorded_utc;  // "2025-01-31T12:00:00Z"
  std::string compiler;
  std::string build_type;
  std::string host;
  std::string source;  // the results it was taken from
  // run label ("ci: paper_road/smc/mr/rep0") → metric → value
  std::map<std::string, Metrics> runs;
};

// the headline metrics kept in the history: seat acceleration, velocity and displacement
// RMS (Tables 3–5) and ISO 2631-1 a_w with their reductions against passive, VDV, the
// 4–12 Hz band RMS, and diverged_count
bool IsKeyMetric(const std::string& metric);

// the key metrics of every run of `results`, stamped with their build and `recorded_utc`
HistoryEntry MakeHistoryEntry(const ResultSet& results, const std::string& source,
                              const std::string& recorded_utc);

Json HistoryEntryJson(const HistoryEntry& e);
// strict; errors name `where` ("results/history.jsonl:3")
HistoryEntry ParseHistoryEntry(const Json& j, const std::string& where);

// every entry of the file in order; a missing file is an empty history
std::vector<HistoryEntry> LoadHistory(const std::string& path);

// `entries` with `e` appended, or merged into the entry of the same revision (e's runs
// replace the same runs there; the runs of another job are kept)
std::vector<HistoryEntry> UpsertHistory(std::vector<HistoryEntry> entries, HistoryEntry e);

// rewrites the file atomically (temporary sibling, then rename)
void SaveHistory(const std::string& path, const std::vector<HistoryEntry>& entries);

// the trend of every (run, metric) matching the globs over the last `last` entries:
// one row per series, one column per revision, and the change first → last in %
std::string HistoryTable(const std::vector<HistoryEntry>& entries, const std::string& metric_glob,
                         const std::string& run_glob, std::size_t last);

}  // namespace seatbench::bench
