#include "bench/engine/metrics.hpp"

#include <algorithm>
#include <sstream>
#include <cmath>
#include <limits>
#include <cstdio>
#include <span>
#include <stdexcept>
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

// the delay (0–100 ms) at which `produced` best matches `demanded` (cross-correlation
// peak over the samples where a force was demanded; a gated 0 N demand counts as one)
double ForceLag(std::span<const double> demanded, std::span<const double> produced, double fs) {
  const auto max_lag = static_cast<std::size_t>(0.1 * fs);
  double best = -std::numeric_limits<double>::infinity();
  std::size_t best_lag = 0;
  for (std::size_t lag = 0; lag <= max_lag; ++lag) {
    double sum = 0.0;
    for (std::size_t i = 0; i + lag < demanded.size(); ++i) {
      if (std::isfinite(demanded[i])) sum += demanded[i] * produced[i + lag];
    }
    if (sum > best) {
      best = sum;
      best_lag = lag;
    }
  }
  return static_cast<double>(best_lag) / fs;
}

}  // namespace

void AnalysisParams::Validate() const {
  plant::ValidateFields(*this, "analysis.");
  if (bands_hz.size() > 32) {
    throw std::invalid_argument("analysis.bands_hz has " + std::to_string(bands_hz.size()) +
                                " bands; at most 32 are allowed");
  }
  for (std::size_t i = 0; i < bands_hz.size(); ++i) {
    const Band& b = bands_hz[i];
    if (!(std::isfinite(b.lo_hz) && std::isfinite(b.hi_hz) && b.lo_hz >= 0.0 && b.lo_hz < b.hi_hz)) {
      throw std::invalid_argument("analysis.bands_hz[" + std::to_string(i) + "] = [" +
                                  std::to_string(b.lo_hz) + ", " + std::to_string(b.hi_hz) +
                                  "] must satisfy 0 <= lo_hz < hi_hz (finite)");
    }
  }
}

AnalysisParams ReadAnalysisParams(const plant::Json& j, const std::string& path,
                                  AnalysisParams defaults) {
  plant::RequireObject(j, path);
  plant::Json scalars = j;
  if (j.contains("bands_hz")) {
    const std::string list_path = plant::JsonPath(path, "bands_hz");
    const plant::Json& list = j["bands_hz"];
    if (!list.is_array()) plant::ThrowAtPath(list_path, "expected a list of [lo_hz, hi_hz] pairs, got " + plant::ValueText(list));
    defaults.bands_hz.clear();
    for (std::size_t i = 0; i < list.size(); ++i) {
      const plant::Json& pair = list[i];
      const std::string item_path = list_path + "[" + std::to_string(i) + "]";
      if (!pair.is_array() || pair.size() != 2 || !pair[0].is_number() || !pair[1].is_number()) {
        plant::ThrowAtPath(item_path, "expected [lo_hz, hi_hz], got " + plant::ValueText(pair));
      }
      defaults.bands_hz.push_back({pair[0].get<double>(), pair[1].get<double>()});
    }
    scalars.erase("bands_hz");
  }
  return plant::ReadParams(scalars, path, defaults);
}

plant::Json DescribeAnalysisParams(const AnalysisParams& params) {
  plant::Json out = plant::WriteParamsWithProvenance(params);
  plant::Json bands = plant::Json::array();
  for (const Band& b : params.bands_hz) bands.push_back({b.lo_hz, b.hi_hz});
  out["bands_hz"] = {{"value", bands},
                     {"unit", "Hz"},
                     {"provenance", std::string(plant::ToString(plant::Provenance::kAssumed))},
                     {"doc", "seat-acceleration bands [lo, hi] reported besides 4-12 Hz"}};
  return out;
}

std::string BandRmsKey(const Band& band) {
  auto edge = [](double f_hz) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g", f_hz);
    std::string text = buf;
    std::replace(text.begin(), text.end(), '.', 'p');
    return text;
  };
  return "seat_accel_band_" + edge(band.lo_hz) + "_" + edge(band.hi_hz) + "hz_rms_m_per_s2";
}

std::string AnalysisWindowWarning(const SimulationParams& sim, const AnalysisParams& analysis) {
  const double window = sim.duration_s - sim.settle_s;
  const double segment = analysis.psd_segment_length * sim.dt_ctrl_s;
  if (window >= segment) return {};
  std::ostringstream out;
  out << "the analysis window is " << window << " s (duration_s " << sim.duration_s << " - settle_s "
      << sim.settle_s << "), shorter than one PSD segment (" << analysis.psd_segment_length << " samples = "
      << segment << " s): the PSD and the band r.m.s. (4-12 Hz) come from one " << window
      << " s segment, df = " << 1.0 / std::max(window, sim.dt_ctrl_s) << " Hz";
  if (window < 1.0) out << "; MTVV (1 s running r.m.s.) is taken over less than its 1 s window";
  out << ". A duration of at least " << sim.settle_s + segment << " s gives the full resolution.";
  return out.str();
}

analysis::Psd SeatAccelPsd(const Series& series, const SimulationParams& sim,
                           const AnalysisParams& analysis) {
  const double fs = 1.0 / sim.dt_ctrl_s;
  const auto accel = Tail(series.seat_accel_m_per_s2, fs, sim.settle_s);
  const std::size_t segment =
      std::min(static_cast<std::size_t>(analysis.psd_segment_length), accel.size());
  return analysis::WelchPsd(segment).Compute(accel, fs);
}

const std::vector<std::string>& ReductionKeys() {
  static const std::vector<std::string> keys = [] {
    std::vector<std::string> k{"seat_accel_rms_m_per_s2", "seat_vel_rms_m_per_s", "seat_disp_rms_m",
                               BandRmsKey(kOrganBand),    "seat_a_w_m_per_s2",    "seat_vdv_m_per_s1_75",
                               "seat_mtvv_m_per_s2"};
    for (const Band& b : AnalysisParams{}.bands_hz) k.push_back(BandRmsKey(b));
    return k;
  }();
  return keys;
}

namespace {

// travel limits (docs/model.md §12.1) from the stroke at the controller rate: entries into a stop,
// the largest stop force, the peak stroke against the free stroke, the time in contact
void AddEndStopMetrics(Metrics& m, std::span<const double> stroke, std::span<const double> rate,
                       const plant::EndStopParams& stops) {
  std::size_t impacts = 0;
  std::size_t in_contact = 0;
  double peak_force = 0.0;
  bool was_in = false;
  for (std::size_t i = 0; i < stroke.size(); ++i) {
    const bool in = plant::EndStopPenetration(stops, stroke[i]) > 0.0;
    impacts += (in && !was_in) ? 1 : 0;
    in_contact += in ? 1 : 0;
    was_in = in;
    peak_force = std::max(peak_force, std::abs(plant::EndStopForce(stops, stroke[i], rate[i])));
  }
  m["end_stop_impact_count"] = static_cast<double>(impacts);
  m["end_stop_peak_force_n"] = peak_force;
  m["end_stop_contact_time_pct"] = 100.0 * static_cast<double>(in_contact) / static_cast<double>(stroke.size());
  // the peak stroke is the working-space metric already computed
  m["stroke_peak_free_travel_pct"] = 100.0 * m.at("stroke_max_abs_m") / stops.free_stroke_m;
}

}  // namespace

Metrics ComputeRunMetrics(const RunOutput& run, const SimulationParams& sim, double phi_max_v,
                          const AnalysisParams& analysis, const plant::EndStopParams& end_stops) {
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
  if (end_stops.enabled) {
    AddEndStopMetrics(m, Tail(s.stroke_m, fs, settle), Tail(s.stroke_vel_m_per_s, fs, settle), end_stops);
  }
  // no tyre on a seat test rig (logged as NaN)
  const auto tyre = Tail(s.tyre_load_n, fs, settle);
  if (std::isfinite(tyre[0])) AddRmsMax(m, "tyre_load", "n", tyre);
  AddRmsMax(m, "e1", "m_s", Tail(s.e1_m_s, fs, settle));
  AddRmsMax(m, "e2", "m", Tail(s.e2_m, fs, settle));
  AddRmsMax(m, "e3", "m_per_s", Tail(s.e3_m_per_s, fs, settle));
  // switching laws: how often s changes sign (the sgn term's switching rate)
  const std::vector<double> surface = Finite(Tail(s.sliding_surface, fs, settle));
  if (!surface.empty()) {
    AddRmsMax(m, "s", "si", surface);
    m["s_sign_change_rate_hz"] = analysis::SignChangesPerSecond(surface, fs);
  }

  const auto force = Tail(s.damper_force_n, fs, settle);
  AddRmsMax(m, "damper_force", "n", force);
  if (analysis.chattering_cutoff_hz < 0.5 * fs) {
    m["damper_force_chattering_n"] = analysis::ChatteringIndex(force, fs, analysis.chattering_cutoff_hz);
  }
  // dissipated power F_d·ẋ (positive: the damper takes energy out)
  const auto xd = Tail(s.stroke_vel_m_per_s, fs, settle);
  double power = 0.0;
  for (std::size_t i = 0; i < force.size(); ++i) power += force[i] * xd[i];
  m["damper_power_mean_w"] = power / static_cast<double>(force.size());

  // force-tracking error of the actuation path (produced − demanded, Fig. 18), where a
  // force was demanded; on the hil layer "produced" is the bench damper's force
  const auto demanded = Tail(s.demanded_force_n, fs, settle);
  const auto produced = Tail(s.produced_force_n, fs, settle);
  std::vector<double> error;
  error.reserve(demanded.size());
  for (std::size_t i = 0; i < demanded.size(); ++i) {
    if (std::isfinite(demanded[i])) error.push_back(produced[i] - demanded[i]);
  }
  if (!error.empty()) {
    AddRmsMax(m, "demanded_force", "n", Finite(demanded));
    AddRmsMax(m, "force_error", "n", error);
    m["force_lag_s"] = ForceLag(demanded, produced, fs);
  }
  // hil: cylinder displacement against the model's stroke (Fig. 19)
  const auto cylinder = Tail(s.cylinder_disp_m, fs, settle);
  if (!cylinder.empty() && std::isfinite(cylinder[0])) {
    const auto stroke = Tail(s.stroke_m, fs, settle);
    std::vector<double> diff(cylinder.size());
    for (std::size_t i = 0; i < diff.size(); ++i) diff[i] = cylinder[i] - stroke[i];
    AddRmsMax(m, "cylinder_stroke_diff", "m", diff);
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
  // ISO 2631-1 §6.3.3: the additional methods are advised above 1.5 and 1.75
  m["seat_mtvv_a_w_ratio"] = seat.mtvv_ratio;
  m["seat_vdv_a_w_t_ratio"] = seat.vdv_ratio;
  if (std::isfinite(seat.a_w_m_per_s2)) {
    m["seat_comfort_class_count"] = analysis::ComfortClassIndex(seat.a_w_m_per_s2);
  }
  m["body_a_w_m_per_s2"] = body.a_w_m_per_s2;
  m["seat_seat_pct"] = analysis::SeatEffectiveAmplitudeTransmissibility(seat.a_w_m_per_s2, body.a_w_m_per_s2);

  // band RMS of the seat acceleration from its Welch PSD
  if (Tail(s.seat_accel_m_per_s2, fs, settle).size() >= 2) {
    const analysis::Psd psd = SeatAccelPsd(s, sim, analysis);
    m[BandRmsKey(kOrganBand)] = analysis::BandRms(psd, kOrganBand.lo_hz, kOrganBand.hi_hz);
    for (const Band& b : analysis.bands_hz) m[BandRmsKey(b)] = analysis::BandRms(psd, b.lo_hz, b.hi_hz);
  }
  return m;
}

void AddReductions(Metrics& run, const Metrics& passive) {
  std::vector<std::string> keys = ReductionKeys();
  // every band present, configured or default
  const std::string band_prefix = "seat_accel_band_";
  const std::string band_suffix = "hz_rms_m_per_s2";
  for (const auto& [key, value] : run) {
    if (key.starts_with(band_prefix) && key.ends_with(band_suffix) &&
        std::find(keys.begin(), keys.end(), key) == keys.end()) {
      keys.push_back(key);
    }
  }
  for (const std::string& key : keys) {
    const auto a = run.find(key);
    const auto b = passive.find(key);
    if (a == run.end() || b == passive.end()) continue;
    run[key + "_reduction_pct"] = analysis::ReductionPercent(a->second, b->second);
  }
}

}  // namespace seatbench::bench
