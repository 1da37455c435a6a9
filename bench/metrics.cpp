#include "bench/metrics.hpp"

#include <cmath>
#include <span>
#include <vector>

#include "analysis/iso2631.hpp"
#include "analysis/statistics.hpp"
#include "analysis/welch_psd.hpp"

namespace seatbench::bench {

namespace {

// samples from settle_s on
std::span<const double> Tail(const std::vector<double>& x, double fs, double settle_s) {
  return analysis::SettledTail(x, fs, settle_s);
}

void AddStats(Metrics& m, const std::string& prefix, const std::string& unit,
              std::span<const double> x) {
  const analysis::SignalStats st = analysis::ComputeStats(x);
  m[prefix + "_max_" + unit] = st.max;
  m[prefix + "_min_" + unit] = st.min;
  m[prefix + "_mean_abs_" + unit] = st.mean_abs;
  m[prefix + "_rms_" + unit] = st.rms;
}

void AddRmsMax(Metrics& m, const std::string& prefix, const std::string& unit,
               std::span<const double> x) {
  const analysis::SignalStats st = analysis::ComputeStats(x);
  m[prefix + "_rms_" + unit] = st.rms;
  m[prefix + "_max_abs_" + unit] = std::max(std::abs(st.max), std::abs(st.min));
}

// the finite entries of x (NaN marks "not applicable" in the series)
std::vector<double> Finite(std::span<const double> x) {
  std::vector<double> out;
  out.reserve(x.size());
  for (double v : x) {
    if (std::isfinite(v)) out.push_back(v);
  }
  return out;
}

}  // namespace

const std::vector<std::string>& ReductionKeys() {
  static const std::vector<std::string> keys{
      "seat_accel_rms_m_per_s2", "seat_vel_rms_m_per_s", "seat_disp_rms_m",
      "seat_accel_band_4_12hz_rms_m_per_s2", "seat_a_w_m_per_s2", "seat_vdv_m_per_s1_75"};
  return keys;
}

Metrics ComputeRunMetrics(const RunOutput& run, const SimulationParams& sim, double phi_max_v) {
  const Series& s = run.series;
  const double fs = 1.0 / sim.dt_ctrl_s;
  const double settle = sim.settle_s;
  Metrics m;
  m["diverged_count"] = run.status == RunStatus::kDiverged ? 1.0 : 0.0;
  if (s.size() == 0 || static_cast<double>(s.size()) / fs <= settle) return m;

  AddStats(m, "seat_accel", "m_per_s2", Tail(s.seat_accel_m_per_s2, fs, settle));
  AddStats(m, "seat_vel", "m_per_s", Tail(s.seat_vel_m_per_s, fs, settle));
  AddStats(m, "seat_disp", "m", Tail(s.seat_disp_m, fs, settle));
  AddRmsMax(m, "body_accel", "m_per_s2", Tail(s.body_accel_m_per_s2, fs, settle));
  AddRmsMax(m, "stroke", "m", Tail(s.stroke_m, fs, settle));
  AddRmsMax(m, "tyre_load", "n", Tail(s.tyre_load_n, fs, settle));
  AddRmsMax(m, "e1", "m_s", Tail(s.e1_m_s, fs, settle));
  AddRmsMax(m, "e2", "m", Tail(s.e2_m, fs, settle));
  AddRmsMax(m, "e3", "m_per_s", Tail(s.e3_m_per_s, fs, settle));
  const std::vector<double> surface = Finite(Tail(s.sliding_surface, fs, settle));
  if (!surface.empty()) AddRmsMax(m, "s", "si", surface);

  const auto force = Tail(s.damper_force_n, fs, settle);
  AddRmsMax(m, "damper_force", "n", force);
  // dissipated power F_d·ẋ (positive: the damper takes energy out)
  const auto xd = Tail(s.stroke_vel_m_per_s, fs, settle);
  double power = 0.0;
  for (std::size_t i = 0; i < force.size(); ++i) power += force[i] * xd[i];
  m["damper_power_mean_w"] = power / static_cast<double>(force.size());

  // force-tracking error of the actuation path, where a force was demanded
  const auto demanded = Tail(s.demanded_force_n, fs, settle);
  std::vector<double> error;
  error.reserve(demanded.size());
  for (std::size_t i = 0; i < demanded.size(); ++i) {
    if (std::isfinite(demanded[i])) error.push_back(force[i] - demanded[i]);
  }
  if (!error.empty()) {
    AddRmsMax(m, "demanded_force", "n", Finite(demanded));
    AddRmsMax(m, "force_error", "n", error);
  }

  const std::vector<double> voltage = Finite(Tail(s.voltage_v, fs, settle));
  if (!voltage.empty()) {
    const analysis::SignalStats st = analysis::ComputeStats(voltage);
    m["voltage_mean_v"] = st.mean_abs;
    m["voltage_rms_v"] = st.rms;
    std::size_t saturated = 0;
    for (double v : voltage) saturated += (v >= phi_max_v * (1.0 - 1e-9)) ? 1 : 0;
    m["voltage_saturation_ratio"] = static_cast<double>(saturated) / static_cast<double>(voltage.size());
  }
  if (run.inverse_calls > 0) {
    m["inverse_fallback_ratio"] =
        static_cast<double>(run.inverse_fallbacks) / static_cast<double>(run.inverse_calls);
  }

  // comfort: ISO 2631-1 Wk on the seat, Wk on the body (for SEAT), 4–12 Hz band
  const analysis::WeightedMetrics seat =
      analysis::ComputeWeightedMetrics(s.seat_accel_m_per_s2, fs, analysis::Weighting::kWk, settle);
  const analysis::WeightedMetrics body =
      analysis::ComputeWeightedMetrics(s.body_accel_m_per_s2, fs, analysis::Weighting::kWk, settle);
  m["seat_a_w_m_per_s2"] = seat.a_w_m_per_s2;
  m["seat_vdv_m_per_s1_75"] = seat.vdv_m_per_s1_75;
  m["seat_mtvv_m_per_s2"] = seat.mtvv_m_per_s2;
  m["seat_crest_factor_ratio"] = seat.crest_factor;
  m["body_a_w_m_per_s2"] = body.a_w_m_per_s2;
  m["seat_seat_pct"] = analysis::SeatEffectiveAmplitudeTransmissibility(seat.a_w_m_per_s2, body.a_w_m_per_s2);

  const auto accel = Tail(s.seat_accel_m_per_s2, fs, settle);
  const std::size_t segment = std::min<std::size_t>(4096, accel.size());
  if (segment >= 2) {
    const analysis::WelchPsd welch(segment);
    const analysis::Psd psd = welch.Compute(accel, fs);
    m["seat_accel_band_4_12hz_rms_m_per_s2"] = analysis::BandRms(psd, 4.0, 12.0);
  }
  return m;
}

void AddReductions(Metrics& run, const Metrics& passive) {
  for (const std::string& key : ReductionKeys()) {
    const auto a = run.find(key);
    const auto b = passive.find(key);
    if (a == run.end() || b == passive.end()) continue;
    run[key + "_reduction_pct"] = analysis::ReductionPercent(a->second, b->second);
  }
}

}  // namespace seatbench::bench
