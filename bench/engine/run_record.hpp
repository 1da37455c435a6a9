#pragma once
// The outcome of one run (a controller on a road instance and an actuation layer) as the
// engine returns it, and the averages over repetitions that every table is built from.
#include <compare>
#include <cstdint>
#include <functional>
#include <optional>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "bench/engine/metrics.hpp"
#include "bench/engine/simulation.hpp"

namespace seatbench::bench {

struct RunRecord {
  std::string controller;
  std::string scenario;
  controllers::ActuationLayer layer = controllers::ActuationLayer::kMr;
  int repetition = 0;
  int block = 0;  // index of the matrix block (RunMatrixDefinition)
  int group = 0;  // index of the road instance (scenario, repetition) in its block
  std::uint64_t seed = 0;
  RunStatus status = RunStatus::kOk;
  std::string message;
  RunFailure failure;  // when status is kDiverged
  Metrics metrics;
  double wall_s = 0.0;
  RunTiming timing;  // loop latency (not a metric: it varies from run to run)
  Series series;  // empty unless MatrixSpec::keep_series
  bool missing = false;  // not run: the job was interrupted before it (RunControl::stop)

  // the run's status, message, failure, metrics (ComputeRunMetrics under `spec` and `analysis`)
  // and timing; wall_s and the series are the caller's (a batch shares its wall time)
  void Take(const RunOutput& out, const RunSpec& spec, const AnalysisParams& analysis);
};

// metrics averaged over repetitions, keyed by (scenario, layer, controller)
struct GroupKey {
  std::string scenario;
  controllers::ActuationLayer layer;
  std::string controller;
  auto operator<=>(const GroupKey&) const = default;
};
std::map<GroupKey, Metrics> MeanOverRepetitions(const std::vector<RunRecord>& records);

// "paper_road/smc/mr/rep0": how a run is named in messages and results files
std::string RunLabel(std::string_view scenario, std::string_view controller, std::string_view layer,
                     int repetition);
std::string RunLabel(const RunRecord& record);

// called after each run, one call at a time (in completion order when runs are
// parallel); `last` carries the run's series even when the matrix does not keep them
// (they are dropped after the call)
using ProgressFn = std::function<void(std::size_t done, std::size_t total, const RunRecord& last)>;

// the seconds a job has left at this process's pace: the runs already done at the first
// report but the one just finished (kept by --resume) took none of the elapsed time. No
// estimate (nullopt) until this process has completed at least kMinRuns runs and either
// kMinFraction of its runs or kMinSeconds of wall time: the first runs complete in bursts (a
// batch of runs per thread ends at once) after the start-up, so one or two of them extrapolated
// to the whole job read tens of times too long.
class RemainingTime {
 public:
  static constexpr std::size_t kMinRuns = 2;
  static constexpr double kMinFraction = 0.05;
  static constexpr double kMinSeconds = 5.0;

  std::optional<double> operator()(std::size_t done, std::size_t total, double elapsed_s) {
    if (!before_) before_ = done - 1;
    const std::size_t here = done - *before_;
    const double share = static_cast<double>(here) / static_cast<double>(total - *before_);
    if (here < kMinRuns || (share < kMinFraction && elapsed_s < kMinSeconds)) return std::nullopt;
    return elapsed_s / static_cast<double>(here) * static_cast<double>(total - done);
  }

 private:
  std::optional<std::size_t> before_;
};

}  // namespace seatbench::bench
