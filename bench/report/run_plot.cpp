#include "bench/report/run_plot.hpp"

#include <cmath>
#include <stdexcept>

#include "bench/engine/metrics.hpp"
#include "bench/studies/frontier.hpp"

namespace seatbench::bench {

RunPlot MakeRunPlot(const RunRecord& record, const Config& config, double window_s) {
  const Series& s = record.series;
  if (s.size() == 0) {
    throw std::invalid_argument("MakeRunPlot: " + record.scenario + "/" + record.controller +
                                " has no series (MatrixSpec::keep_series was false)");
  }
  const SimulationParams& sim = config.spec.sim;
  const double fs = 1.0 / sim.dt_ctrl_s;
  RunPlot p;
  p.controller = record.controller;
  p.scenario = record.scenario;
  p.layer = record.layer;
  const auto settle_samples = static_cast<std::size_t>(std::llround(sim.settle_s * fs));
  if (s.size() >= settle_samples + 2) p.seat_accel_psd = SeatAccelPsd(s, sim, config.analysis);

  // the window, from settle_s (or from 0 when the run is not longer than that)
  const std::size_t first = s.size() > settle_samples ? settle_samples : 0;
  const std::size_t last =
      std::min(s.size(), first + static_cast<std::size_t>(std::llround(window_s * fs)));
  auto slice = [&](const std::vector<double>& v) {
    if (v.size() < last) return std::vector<double>(last - first, std::nan(""));
    return std::vector<double>(v.begin() + static_cast<std::ptrdiff_t>(first),
                               v.begin() + static_cast<std::ptrdiff_t>(last));
  };
  p.time_s = slice(s.time_s);
  p.seat_accel_m_per_s2 = slice(s.seat_accel_m_per_s2);
  p.seat_vel_m_per_s = slice(s.seat_vel_m_per_s);
  p.seat_disp_m = slice(s.seat_disp_m);
  p.ref_seat_accel_m_per_s2 = slice(s.ref_seat_accel_m_per_s2);
  p.ref_seat_vel_m_per_s = slice(s.ref_seat_vel_m_per_s);
  p.ref_seat_disp_m = slice(s.ref_seat_disp_m);
  p.e1_m_s = slice(s.e1_m_s);
  p.e2_m = slice(s.e2_m);
  p.e3_m_per_s = slice(s.e3_m_per_s);
  p.demanded_force_n = slice(s.demanded_force_n);
  p.produced_force_n = slice(s.produced_force_n.size() == s.size() ? s.produced_force_n : s.damper_force_n);
  return p;
}

ProgressFn CollectRunPlots(const Config& config, std::vector<RunPlot>& plots, ProgressFn next) {
  return [&config, &plots, next = std::move(next)](std::size_t done, std::size_t total, const RunRecord& last) {
    // a frontier's passive settings are not drawn (AddScenarioFigures), so not kept either
    double setting_v = 0.0;
    const bool setting = last.controller != "passive" && PassiveVoltage(last.controller, &setting_v);
    if (last.repetition == 0 && last.series.size() > 0 && !setting) plots.push_back(MakeRunPlot(last, config));
    if (next) next(done, total, last);
  };
}

}  // namespace seatbench::bench
