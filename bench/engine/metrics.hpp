#pragma once
// Per-run metrics over t ≥ settle_s (docs/model.md §8). Every metric name carries its unit
// suffix; dimensionless ones end in _ratio, _pct or _count. seat_comfort_class_count
// counts the ISO 2631-1 Annex C class boundaries a_w reaches (analysis::ComfortClassIndex:
// 0 "not uncomfortable" … 5 "extremely uncomfortable").
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "analysis/welch_psd.hpp"
#include "bench/engine/simulation.hpp"
#include "plant/param_json.hpp"

namespace seatbench::bench {

using Metrics = std::map<std::string, double>;

// frequency band [lo_hz, hi_hz]
struct Band {
  double lo_hz;
  double hi_hz;
  auto operator<=>(const Band&) const = default;
};

// the 4–12 Hz band of Fig. 14's zoom (human organ resonances), always reported
inline constexpr Band kOrganBand{4.0, 12.0};

// spectral analysis settings: the `analysis` section of a parameter file
struct AnalysisParams {
  // bands whose seat-acceleration RMS (and reduction vs passive) is reported besides
  // 4–12 Hz: the 0.5–80 Hz ISO 2631-1 range and 1–4, 4–8, 8–12 Hz
  std::vector<Band> bands_hz{{0.5, 80.0}, {1.0, 4.0}, {4.0, 8.0}, {8.0, 12.0}};
  int psd_segment_length = 4096;      // Welch segment, samples (shortened to a short record)
  double chattering_cutoff_hz = 50.0;  // high-pass corner of the chattering index

  template <class V>
  void VisitFields(V& v) {
    constexpr auto A = plant::Provenance::kAssumed;
    v("psd_segment_length", psd_segment_length,
      plant::FieldMeta{.unit = "samples", .provenance = A, .min = 16.0, .max = 1048576.0, .doc = "Welch segment length (Hann, 50 % overlap)"});
    v("chattering_cutoff_hz", chattering_cutoff_hz,
      plant::FieldMeta{.unit = "Hz",
                       .provenance = A,
                       .min = 0.0,
                       .max = plant::kInf,
                       .min_open = true,
                       .doc = "high-pass corner of the damper-force chattering index (below fs/2)"});
  }
  // ranges; every band finite with 0 <= lo_hz < hi_hz; at most 32 bands
  void Validate() const;
};

// strict reader of the `analysis` section: {"bands_hz": [[lo, hi], ...],
// "psd_segment_length": 4096, "chattering_cutoff_hz": 50}; errors name the JSON path
AnalysisParams ReadAnalysisParams(const plant::Json& j, const std::string& path,
                                  AnalysisParams defaults = {});

// every field with unit and provenance, as the other sections of DescribeConfig
plant::Json DescribeAnalysisParams(const AnalysisParams& params);

// "seat_accel_band_4_12hz_rms_m_per_s2"; a fractional edge is written with p: 0p5
std::string BandRmsKey(const Band& band);

// Welch PSD of the seat acceleration over t ≥ settle_s, segment length
// min(psd_segment_length, samples); throws std::invalid_argument when fewer than 2
// samples are left
analysis::Psd SeatAccelPsd(const Series& series, const SimulationParams& sim,
                           const AnalysisParams& analysis);

// seat acceleration / velocity / displacement Max, Min, Mean (of |x|), RMS; body
// acceleration; working space; tyre load; e1–e3 and s RMS/max and s sign-change rate;
// damper force and voltage statistics, chattering index; inverse-model force-tracking
// error; ISO 2631-1 a_w, VDV, MTVV, crest factor, the additional-methods ratios and the
// comfort class index; band RMS in 4–12 Hz and the configured bands; with end stops on,
// their impact count (entries into a stop), peak force, contact time (% of t ≥ settle_s)
// and the peak stroke in % of the free stroke, all from the stroke at the controller rate
// what a short analysis window (duration − settle) does to the metrics, or empty: below one
// PSD segment the PSD and band r.m.s. come from one shortened segment (coarser Δf); below
// 1 s MTVV's 1 s running r.m.s. never fills
std::string AnalysisWindowWarning(const SimulationParams& sim, const AnalysisParams& analysis);

Metrics ComputeRunMetrics(const RunOutput& run, const SimulationParams& sim, double phi_max_v,
                          const AnalysisParams& analysis = {}, const plant::EndStopParams& end_stops = {});

// adds "<key>_reduction_pct" = 100 (passive − value)/passive for the ReductionKeys()
// and every band RMS present in both
void AddReductions(Metrics& run, const Metrics& passive);

// the metrics that get a reduction against passive (Tables 3–5, comfort and the
// default bands)
const std::vector<std::string>& ReductionKeys();

}  // namespace seatbench::bench
