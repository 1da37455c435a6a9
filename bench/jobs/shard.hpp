#pragma once
// Sharding a matrix for clusters (issue 6): `seatbench run --shard K/N` runs the road
// instances (scenario, repetition) of every block whose index i has i % N == K — each a
// complete group with its passive reference — and records in summary.json which groups
// it holds; `seatbench merge` puts the shards' runs back into the unsharded order.
#include <string>
#include <vector>

#include "bench/engine/config.hpp"
#include "bench/studies/matrix.hpp"
#include "bench/results/results_io.hpp"
#include "bench/studies/matrix_file.hpp"

namespace seatbench::bench {

struct Shard {
  int index = 0;
  int count = 1;
};

// "K/N" with 0 <= K < N; throws std::invalid_argument otherwise
Shard ParseShard(const std::string& text);

// sets the shard on every block
void ApplyShard(MatrixDefinition& m, const Shard& shard);

// controllers in the order an unsharded run of `m` first meets them (passive first in a
// block that does not name it), so the shards describe the same parameters
std::vector<std::string> MatrixControllerOrder(const MatrixDefinition& m);

// the "shard" object of a shard's summary.json: index, count, the road instances of
// every block, and the groups this shard holds with their number of runs, in run order
Json ShardJson(const Config& config, const MatrixDefinition& m, const Shard& shard,
               const std::vector<RunRecord>& records);

// one summary from shard summaries (any order): checks that they are shards of one job
// (same count and parameters, every index once, every group once) and returns the
// summary an unsharded run writes (same runs in the same order, no "shard" key);
// throws std::invalid_argument naming `sources`. `run_blocks`, when given, gets each merged
// run's block index (summary.json does not hold it; the report's headline groups by it).
Json MergeShardSummaries(const std::vector<Json>& summaries, const std::vector<std::string>& sources,
                         std::vector<int>* run_blocks = nullptr);

// the runs of a results document as the report reads them; a run's block is the first block
// of "blocks" that lists its scenario and layer, else 0
std::vector<RunRecord> ReportRecords(const ResultsDoc& doc);
// each block's name by its index, as "blocks" gives them ("" for a block without one)
std::vector<std::string> BlockNames(const ResultsDoc& doc);
// the settings the report shows (simulation, analysis, seed) from a summary's resolved
// parameters: each field's "value"
Config ReportSettings(const Json& parameters);
// the blocks of the records as the headline knows them from the document: their names and
// their own parameters (HeadlineBlocks)
std::vector<HeadlineBlock> ReportBlocks(const Config& settings, const ResultsDoc& doc,
                                        const std::vector<RunRecord>& records);

// reads DIR/summary.json of every shard folder (validated by the strict results loader),
// merges them, and writes `out_dir` with the merged summary.json, metrics.csv, runs.csv,
// tables.md and report.html, and the shards' runs/ and series/ files; prints the job's
// headline on stdout; returns the number of runs
std::size_t MergeShardDirs(const std::vector<std::string>& dirs, const std::string& out_dir);

}  // namespace seatbench::bench
