#pragma once
// Scenario matrix files (JSON, strict). A matrix is one or more blocks, each a
// MatrixSpec (controllers × scenarios × layers × repetitions):
//   {
//     "name": "default", "duration_s": 50, "settle_s": 1, "seed": 1, "repetitions": 3,
//     "parameters": { ...same layout as a --params file... },
//     "scenarios": { "iso": { "generator": "iso_filtered", "params": {...},
//                             "sweep": { "iso_class": ["B", "C"], "speed_m_per_s": [10, 20] } } },
//     "blocks": [ { "name": "roads", "controllers": [...], "scenarios": ["paper_road", "iso"],
//                   "layers": ["mr"], "repetitions": 3,
//                   "preset": "seat", "parameters": {...}, "frontier": 11 } ]
//   }
// Instead of "blocks", the top level may carry one block's keys. A sweep expands a
// scenario into the cartesian product of its values, named <name>_<value>_<value>
// (e.g. iso_C_20); a block naming the scenario runs every member.
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "bench/engine/config.hpp"
#include "bench/studies/headline_ranking.hpp"
#include "bench/studies/matrix.hpp"

namespace seatbench::bench {

struct MatrixDefinition {
  std::string name;
  std::vector<std::string> block_names;
  std::vector<MatrixSpec> blocks;
};

// parses a matrix document; its parameters, seed, duration and scenario definitions are
// applied to `config`. Errors name `source` and the JSON path.
MatrixDefinition ParseMatrix(const Json& j, const std::string& source, Config& config);

// reads a matrix file (ParseMatrix with the file as source)
MatrixDefinition LoadMatrixFile(const std::string& path, Config& config);

// the embedded default matrix: "paper", the paper's configuration (its five laws and the
// seven baselines × {paper road, 3 seeds; HIL sine} × mr, 50 s); "paper_hil" (passive vs
// backstepping_smc on the HIL bench); "seat", the realistic seat (preset seat: Bouc–Wen
// plant damper, identified tanh model damper, end stops) on ISO 7096 EM1, EM3, EM5, EM6,
// EM8 and ISO 8608 C, D, E roads at 20 m/s, 5 seeds × 50 s, with the passive frontier of
// 11 voltages. The former road grid is examples/matrices/paper_roads.json.
MatrixDefinition DefaultMatrixDefinition(Config& config);

// the embedded default matrix document
const char* DefaultMatrixJson();

// keeps only the named controllers / scenarios (scenarios must occur in the matrix; a
// controller the matrix does not run but the registry has joins every block) and
// replaces every block's layers or repetitions when given; empty blocks are dropped
void FilterMatrix(MatrixDefinition& m, const std::vector<std::string>& controllers,
                  const std::vector<std::string>& scenarios,
                  const std::optional<std::vector<controllers::ActuationLayer>>& layers,
                  std::optional<int> repetitions);

// `controllers` (any registered law or controller label) added to every block that does not
// run it yet; throws std::invalid_argument naming an unknown one and the known ones
void AddControllers(MatrixDefinition& m, const std::vector<std::string>& controllers);

// one MatrixSpec with the union of the blocks' controllers, scenarios and layers and
// their largest repetition count (for descriptions of the whole matrix)
MatrixSpec Flatten(const MatrixDefinition& m);

// what the headline shows of each block: its name, its preset, the 0 V yield force of its
// model damper (BlockConfig)
std::vector<HeadlineBlock> HeadlineBlocks(const Config& config, const MatrixDefinition& m);

// every block as one job (RunBlocks: one pool, one progress count, a run shared by two
// blocks kept with the first); `control` as in RunMatrix (interruption, runs kept from an
// interrupted job)
std::vector<RunRecord> RunMatrixDefinition(const Config& config, const MatrixDefinition& m,
                                           bool keep_series, int jobs = 1,
                                           const ProgressFn& progress = {}, const RunControl& control = {});

}  // namespace seatbench::bench
