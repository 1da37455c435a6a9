#pragma once
// Calibration of the Assumed parameters against reported values (docs/model.md §9-10): a bounded
// particle swarm (damper/pso.hpp, the identification's optimiser) over fields of the
// parameter JSON, minimising a weighted sum of squared relative residuals
//   J(θ) = Σ_i w_i ((ours_i(θ) − target_i) / |target_i|)² + w_rank · (pairs out of order)
// where ours_i is a metric of one controller on one scenario and layer (mean over the
// road seeds, which stay fixed during the search: common random numbers), and a pair out
// of order is two controllers adjacent in the target ranking whose RMS of a signal does
// not decrease. A point the parameter checks refuse, or a diverged run, scores +inf.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "bench/engine/config.hpp"
#include "damper/pso.hpp"

namespace seatbench::bench {

// one free dimension: a numeric field of the parameter JSON and its search bounds
struct CalibrationDim {
  std::string path;  // "plant.m_s_kg", "controllers.smc.c1_per_s2", "scenarios.paper_road.intensity_q"
  double lower = 0.0;
  double upper = 0.0;
  bool log_scale = false;  // searched in log10 (the bounds span decades)
};

// the Assumed parameters of docs/model.md §10 within its literature bounds, the road intensity q
// (G_q enters the road only through the product q·G_q, so it stays fixed) and the
// controller gains (Assumed bounds around the paper's values)
std::vector<CalibrationDim> PaperCalibrationSpace();

// one reported value to match: a metric of a controller
struct TargetValue {
  std::string controller;
  std::string metric;  // a metric name ("seat_vel_rms_m_per_s", "..._reduction_pct")
  double value = 0.0;
  double weight = 1.0;
};

struct CalibrationTarget {
  std::vector<TargetValue> values;
  std::vector<std::string> ranking;  // controllers, highest RMS first (empty: not scored)
  std::vector<std::string> ranking_metrics;  // the signals ranked ("seat_accel_rms_m_per_s2", ...)
  double ranking_weight = 0.0;               // per adjacent pair out of order
};

// docs/model.md §9: Table 4 velocity RMS per controller, the velocity, acceleration and displacement
// RMS reductions, and the ranking by the three RMS values (weight 0.1 per inverted pair)
CalibrationTarget PaperCalibrationTarget();

struct CalibrationSetup {
  Config base;  // the fixed parameters (and discrete choices such as the switching function)
  std::vector<CalibrationDim> dims;
  CalibrationTarget target;
  std::string scenario = "paper_road";
  controllers::ActuationLayer layer = controllers::ActuationLayer::kMr;
  int repetitions = 1;  // road seeds averaged per evaluation
  int jobs = 1;         // runs of one evaluation simulated in parallel (results do not depend on it)
};

struct CalibrationEvaluation {
  double objective = 0.0;             // +inf when the point is refused or a run diverged
  std::string message;                // why it is +inf
  std::vector<double> ours;           // per target value
  std::vector<int> ranking_inversions;  // per ranking metric
  std::map<std::string, Metrics> metrics;  // per controller, mean over seeds
};

// the parameter JSON of the setup's base overrides with `values` (one per dim) set
Json CalibrationPointJson(const std::vector<CalibrationDim>& dims, const std::vector<double>& values);

// the setup's base config with `values` applied, marked Calibrated with `source`
Config CalibratedConfig(const CalibrationSetup& setup, const std::vector<double>& values,
                        const std::string& source);

// runs the target's controllers at `values` and scores them
CalibrationEvaluation EvaluateCalibration(const CalibrationSetup& setup, const std::vector<double>& values);

struct CalibrationSensitivity {
  std::string path;
  double minus = 0.0, plus = 0.0;  // objective at the value −5 % and +5 % (clamped into the bounds)
  double normalised_gradient = 0.0;  // ∂J/∂ln θ by central difference over the clamped interval
};

struct CalibrationResult {
  std::vector<double> best;  // one value per dim
  CalibrationEvaluation at_best;
  std::vector<CalibrationSensitivity> sensitivity;
  std::vector<bool> at_bound;  // best within 1 % of the bound width from a bound
  std::int64_t evaluations = 0;
  int iterations = 0;
};

// evaluations done, the budget, and the best objective so far
using CalibrationProgressFn = std::function<void(std::int64_t done, std::int64_t budget, double best)>;

// PSO over setup.dims with `budget` evaluations (swarm × (iterations + 1)), seeded; then the
// ±5 % sensitivity at the best point. Deterministic for a given seed, any jobs.
CalibrationResult Calibrate(const CalibrationSetup& setup, int budget, int swarm_size, std::uint64_t seed,
                            const CalibrationProgressFn& progress = {});

// one search of `seatbench calibrate`: a layer and a switching function, its setup and result
struct CalibrationSweep {
  std::string layer, switching;
  CalibrationSetup setup;
  CalibrationResult result;
};

// how the best point of a sweep meets the paper (docs/model.md §9 tolerances): values within
// tolerance, ranking pairs out of order; reproduced when every value is within and none is
struct CalibrationAgreement {
  std::size_t within = 0, values = 0;
  int inversions = 0;
  bool reproduced = false;
};
CalibrationAgreement Agreement(const CalibrationSweep& s);

// the sweep's best parameters with their sensitivity and its residuals, as JSON
Json CalibrationSweepJson(const CalibrationSweep& s);

}  // namespace seatbench::bench
