#pragma once
// ISO 7096 seat-test inputs EM1–EM9: platform acceleration of a seat test rig (docs/model.md §12.3).
//
// The platform acceleration a_p is Gaussian white noise through a Butterworth high-pass and a
// Butterworth low-pass, scaled so that its rms measured through an 8-pole band-pass (4-pole
// high-pass at 0.89 Hz × 4-pole low-pass at 11.22 or 17.78 Hz) equals the class's target.
// The class table holds the values as coded in the HVLab toolbox (ISVR Southampton,
// hvtestsignal.m); they are Assumed until checked against ISO 7096:2000.
#include <array>
#include <cstdint>
#include <optional>
#include <string_view>
#include <utility>
#include <vector>

#include "analysis/biquad.hpp"
#include "plant/parameter.hpp"
#include "scenarios/road.hpp"

namespace seatbench::scenarios {

/// ISO 7096 input spectral class (earth-moving machine group).
enum class EmClass { kEm1, kEm2, kEm3, kEm4, kEm5, kEm6, kEm7, kEm8, kEm9 };

/// Lower edge of every class's rms band, Hz.
inline constexpr double kEmRmsBandLowHz = 0.89;

/// One row of the docs/model.md §12.3 table (provenance Assumed: HVLab values).
struct EmClassSpec {
  int high_pass_order = 0;
  double high_pass_hz = 0.0;
  int low_pass_order = 0;
  double low_pass_hz = 0.0;
  double plateau_m2_per_s4_per_hz = 0.0;  // one-sided PSD plateau, (m/s²)²/Hz
  double rms_m_per_s2 = 0.0;              // rms target through the band-pass
  double rms_band_high_hz = 0.0;          // 11.22 or 17.78
  std::optional<double> seat_limit;       // SEAT limit of the class, if docs/model.md §12.3 gives one
};

/// The table row of `em_class`:
///   EM1 HP 4/1.5 LP 4/2.5 2.82 1.71 (0.89–11.22)   EM6 HP 2/6.5 LP 2/9.0 0.79 1.65 (0.89–17.78)
///   EM2 HP 4/1.5 LP 4/3.0 2.72 2.05 (0.89–11.22)   EM7 HP 8/3.0 LP 8/3.5 9.25 2.36 (0.89–11.22)
///   EM3 HP 4/1.5 LP 4/3.0 1.93 1.73 (0.89–11.22)   EM8 HP 4/3.0 LP 2/3.0 1.45 1.05 (0.89–17.78)
///   EM4 HP 4/1.5 LP 4/3.0 0.60 0.96 (0.89–11.22)   EM9 HP 4/3.5 LP 2/4.0 2.10 1.63 (0.89–17.78)
///   EM5 HP 4/1.5 LP 1/3.5 1.11 1.94 (0.89–17.78)
/// (order/corner Hz, plateau (m/s²)²/Hz, rms m/s² (band Hz)); EM6 has the SEAT limit 0.7.
/// Throws std::invalid_argument for a value outside the enumeration.
const EmClassSpec& GetEmClassSpec(EmClass em_class);

/// The band [0.89, 11.22] or [0.89, 17.78] Hz over which the class's rms target is measured.
std::pair<double, double> EmRmsBandHz(EmClass em_class);

/// The SEAT limit of the class (EM6: SEAT < 0.7, a manufacturer's seat declaration); none for
/// the other classes.
std::optional<double> EmSeatLimit(EmClass em_class);

/// Parameters of an ISO 7096 platform input.
struct Iso7096Params {
  EmClass em_class = EmClass::kEm1;
  double rms_scale = 1.0;

  /// Field table: name, value, unit, provenance, range, description.
  template <class V>
  void VisitFields(V& v) {
    using enum plant::Provenance;
    v("em_class", em_class,
      plant::FieldMeta{.unit = "",
                       .provenance = kAssumed,
                       .min = -plant::kInf,
                       .max = plant::kInf,
                       .doc = "ISO 7096 input class EM1-EM9 (HVLab values)"});
    v("rms_scale", rms_scale,
      plant::FieldMeta{.unit = "",
                       .provenance = kAssumed,
                       .min = 0.0,
                       .max = 100.0,
                       .min_open = true,
                       .doc = "factor on the class's rms target (1: the class input)"});
  }

  /// Throws std::invalid_argument naming the out-of-range field ("iso7096.rms_scale = ...").
  void Validate() const;
};

/// Analogue shaping filter of the class: its Butterworth high-pass sections, then its
/// low-pass sections (analysis::ButterworthSections).
std::vector<analysis::AnalogBiquad> Iso7096ShapingSections(EmClass em_class);

/// Analogue 8-pole band-pass of the rms band: 4-pole Butterworth high-pass at 0.89 Hz, then a
/// 4-pole Butterworth low-pass at the band's upper edge.
std::vector<analysis::AnalogBiquad> Iso7096BandPassSections(EmClass em_class);

/// Digital form of Iso7096ShapingSections or Iso7096BandPassSections at step dt_s: each
/// Butterworth filter by the bilinear transform pre-warped at its own corner, so the digital
/// corner gain equals the analogue one. Throws std::invalid_argument naming dt_s when the
/// class's highest corner (the band edge) is not below the Nyquist frequency 1/(2 dt_s).
std::vector<analysis::Biquad> Iso7096DigitalShaping(EmClass em_class, double dt_s);
std::vector<analysis::Biquad> Iso7096DigitalBandPass(EmClass em_class, double dt_s);

/// Target one-sided PSD of a_p at f_hz in (m/s²)²/Hz: |H_HP·H_LP|² × plateau × rms_scale²
/// (analogue responses). Validates `params`.
double Iso7096TargetPsd(const Iso7096Params& params, double f_hz);

/// The plateau in (m/s²)²/Hz that the rms target implies, rms² / ∫|H_HP H_LP H_BP|² df
/// (× rms_scale²): the level GenerateIso7096Platform produces. It agrees with the table's
/// plateau within 0.4 dB (EM7 +0.39 dB, EM6 +0.10 dB, the others ≤ 0.05 dB).
double Iso7096GeneratedPlateau(const Iso7096Params& params);

/// Platform acceleration a_p in m/s² (base kPlatform) sampled at k·dt_s over [0, duration_s]
/// (RoadSampleCount):
///   a_p = g · H_LP H_HP w,   w[0] = 0, w[k] ~ N(0, 1) (Rng(seed).StandardNormal, k ≥ 1),
/// the digital shaping of Iso7096DigitalShaping. The gain is set analytically, not per
/// realisation: discrete white noise of variance 1 has the one-sided PSD 2 dt, so
///   g² = (rms_scale · rms target)² / (2 dt ∫|H_HP H_LP H_BP|² df),
/// the integral of the analogue responses taken once on a fine logarithmic grid (Simpson in
/// ln f). The filters start at rest (zero state, a_p[0] = 0), as the platform does: every
/// high-pass has order ≥ 2, so the velocity and displacement the simulation integrates from
/// a_p, starting from 0, are stationary (no drift); a_p settles within a few periods of the
/// high-pass corner. Validates `params`; throws std::invalid_argument naming duration_s or
/// dt_s (see RoadSampleCount and Iso7096DigitalShaping).
RoadProfile GenerateIso7096Platform(const Iso7096Params& params, double duration_s, double dt_s,
                                    std::uint64_t seed);

}  // namespace seatbench::scenarios

namespace seatbench::plant {

/// ISO 7096 class names "EM1" … "EM9".
template <>
struct EnumNames<scenarios::EmClass> {
  static constexpr std::array<std::pair<scenarios::EmClass, std::string_view>, 9> kTable{{
      {scenarios::EmClass::kEm1, "EM1"},
      {scenarios::EmClass::kEm2, "EM2"},
      {scenarios::EmClass::kEm3, "EM3"},
      {scenarios::EmClass::kEm4, "EM4"},
      {scenarios::EmClass::kEm5, "EM5"},
      {scenarios::EmClass::kEm6, "EM6"},
      {scenarios::EmClass::kEm7, "EM7"},
      {scenarios::EmClass::kEm8, "EM8"},
      {scenarios::EmClass::kEm9, "EM9"},
  }};
};

}  // namespace seatbench::plant
