#pragma once
// The tables of the studies over many runs: `tune`'s tuned gains with their held-out
// intervals and paired tests, `robust`'s spread over the parameter samples, `calibrate`'s
// closest set, residuals and verdict. The studies
// compute (bench/studies/tune.hpp, robust.hpp); these render.
#include <string>

#include <vector>

#include "bench/studies/calibration.hpp"
#include "bench/studies/robust.hpp"
#include "bench/studies/tune.hpp"

namespace seatbench::bench {

// tables: tuned gains; mean ± 95 % CI of every headline metric over the held-out seeds,
// default and tuned, per scenario; paired t-tests between the tuned controllers (Holm)
std::string TuneTables(const TuneResult& result, const TuneSpec& spec);

// the spread table (per controller and headline metric: median, 5–95 %, worst case and its
// sample), the worst samples' plant parameters and the rejected samples (Markdown)
std::string RobustTables(const RobustResult& result, const RobustSpec& spec);

// calibrate: the closest set's parameters (bounds, sensitivity), its residual per reported
// value, and the verdict with what the paper's figures would need (Markdown)
std::string CalibrationParameterTable(const CalibrationSweep& s);
std::string CalibrationResidualTable(const CalibrationSweep& s);
std::string CalibrationVerdict(const std::vector<CalibrationSweep>& sweeps, const CalibrationSweep& best);

}  // namespace seatbench::bench
