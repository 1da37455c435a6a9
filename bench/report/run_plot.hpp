#pragma once
// What report.html draws of a run: its seat-acceleration PSD and a window of its time
// histories, collected while a job runs so that no run's full series is kept.
#include <string>
#include <vector>

#include "analysis/welch_psd.hpp"
#include "bench/engine/config.hpp"
#include "bench/engine/run_record.hpp"
#include "bench/engine/simulation.hpp"

namespace seatbench::bench {

// what the figures of one run need: its seat-acceleration PSD and a window of its
// time histories (a few thousand samples, so every plotted run can be kept)
struct RunPlot {
  std::string controller;
  std::string scenario;
  controllers::ActuationLayer layer = controllers::ActuationLayer::kMr;
  analysis::Psd seat_accel_psd;
  std::vector<double> time_s;
  std::vector<double> seat_accel_m_per_s2, seat_vel_m_per_s, seat_disp_m;
  std::vector<double> ref_seat_accel_m_per_s2, ref_seat_vel_m_per_s, ref_seat_disp_m;
  std::vector<double> e1_m_s, e2_m, e3_m_per_s;
  std::vector<double> demanded_force_n, produced_force_n;  // demanded: NaN for voltage laws
};

// time-history window of the figures, from settle_s on
inline constexpr double kPlotWindow_s = 5.0;

// the PSD over t ≥ settle_s (SeatAccelPsd) and the window [settle_s, settle_s + window_s)
// of a record with series; throws std::invalid_argument when the record has no series
RunPlot MakeRunPlot(const RunRecord& record, const Config& config, double window_s = kPlotWindow_s);

// a progress callback for RunMatrix / RunMatrixDefinition that appends the plot data
// of every first-repetition run to `plots` (in completion order; RunMatrix makes one call
// at a time) and then calls `next`, so the report needs no run's full series kept.
// `config` and `plots` must outlive the job.
ProgressFn CollectRunPlots(const Config& config, std::vector<RunPlot>& plots, ProgressFn next = {});

}  // namespace seatbench::bench
