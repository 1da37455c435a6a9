#pragma once
// ISO 2631-1:1997 whole-body vibration (docs/model.md §8): frequency weightings Wk and Wd as
// cascades of bilinear-transformed biquads, the weighted r.m.s. a_w, the running
// r.m.s. and MTVV, the fourth-power vibration dose value VDV, the Annex C comfort
// reading, and the SEAT transmissibility of ISO 10326-1.
#include <complex>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "analysis/biquad.hpp"

namespace seatbench::analysis {

/// ISO 2631-1 Table 3 weightings: Wk (vertical z, seated, health and comfort) and
/// Wd (horizontal x/y).
enum class Weighting { kWk, kWd };

/// "wk" or "wd".
std::string_view WeightingName(Weighting w);

/// Corner frequencies and quality factors of one weighting (ISO 2631-1 Annex A,
/// docs/model.md §8). Band limiting: high-pass at f1 and low-pass at f2, both Butterworth
/// (q1 = q2 = 1/√2); a–v transition (1 + s/ω3)/(1 + s/(q4 ω4) + s²/ω4²); upward
/// step (1 + s/(q5 ω5) + s²/ω5²)/(1 + s/(q6 ω6) + s²/ω6²)·(ω5/ω6)², Wk only. ω = 2πf.
struct WeightingConstants {
  double f1_hz;
  double q1;
  double f2_hz;
  double q2;
  double f3_hz;
  double f4_hz;
  double q4;
  bool has_upward_step;
  double f5_hz;
  double q5;
  double f6_hz;
  double q6;
};

/// Wk: f1 0.4, f2 100, f3 = f4 = 12.5, q4 0.63, f5 2.37, q5 0.91, f6 3.35, q6 0.91.
/// Wd: f1 0.4, f2 100, f3 = f4 = 2.0, q4 0.63, no upward step.
WeightingConstants GetWeightingConstants(Weighting w);

/// The analogue factors of the weighting in cascade order: high-pass at f1, low-pass at
/// f2, the a–v transition and (Wk) the upward step, each with d2 = 1. Their product is
/// AnalogResponse; DigitalResponse is each one bilinear-transformed.
std::vector<AnalogBiquad> AnalogSections(Weighting w);

/// The analogue weighting H(j·2πf) (product of the band-limiting, transition and step
/// factors). |Wk| ≈ 0.482 at 1 Hz, 0.967 at 4 Hz, 0.405 at 31.5 Hz.
std::complex<double> AnalogResponse(Weighting w, double f_hz);

/// Response at frequency f of the digital filter that ApplyWeighting runs at
/// sample_rate_hz: each factor of the analogue weighting becomes one biquad by the
/// bilinear transform pre-warped at that factor's own corner (high-pass at f1,
/// low-pass at f2, transition at f4, step at √(f5·f6)), so each section matches its
/// analogue factor exactly there and closely around it. Throws std::invalid_argument
/// unless sample_rate_hz > 2·f2 (200 Hz): the band limit must lie below Nyquist.
std::complex<double> DigitalResponse(Weighting w, double f_hz, double sample_rate_hz);

/// The frequency-weighted signal, same length as x: one causal forward pass through the
/// biquad cascade of DigitalResponse, started from the steady state of a constant
/// input x[0] (the zero state for a signal starting at 0; the weighting has no DC
/// gain, so an offset leaves no transient). The 0.4 Hz high-pass still needs a few
/// seconds to settle on other start-up content. Same throws as DigitalResponse.
std::vector<double> ApplyWeighting(Weighting w, std::span<const double> x, double sample_rate_hz);

/// Linear running r.m.s. of ISO 2631-1 eq. 2, a(t0) = [1/τ ∫_{t0−τ}^{t0} a²(t) dt]^½,
/// with τ rounded to n = round(τ·fs) samples and evaluated at every sample that ends a
/// full window: N − n + 1 values (a single window of all N samples when N < n).
/// Throws std::invalid_argument on an empty span, fs ≤ 0 or tau_s ≤ 0.
std::vector<double> RunningRms(std::span<const double> a, double sample_rate_hz, double tau_s = 1.0);

/// Weighted comfort and health metrics of one acceleration record (ISO 2631-1 §6).
struct WeightedMetrics {
  double a_w_m_per_s2;       // r.m.s. of the weighted acceleration (eq. 1)
  double mtvv_m_per_s2;      // maximum transient vibration value: max of the running r.m.s., τ = 1 s (eq. 2–3)
  double vdv_m_per_s1_75;    // (∫ a_w⁴ dt)^¼, not divided by T (eq. 4)
  double crest_factor;       // max|a_w| / a_w
  double mtvv_ratio;         // MTVV / a_w (eq. 5)
  double vdv_ratio;          // VDV / (a_w·T^¼) (eq. 6)
  bool additional_methods_advised;  // mtvv_ratio > 1.5 or vdv_ratio > 1.75 (§6.3.3)
  std::string comfort_class;        // ComfortClass(a_w)
};

/// Weights the whole record (so filter transients have settled), then evaluates over
/// the samples at t ≥ settle_s (SettledTail): a_w, MTVV from the linear running r.m.s.
/// with τ = 1 s (windows lie entirely after settle_s), VDV over that span of duration
/// T = N/fs, crest factor and the two ratios. With a_w = 0 the crest factor and both
/// ratios are 0. Throws std::invalid_argument on an empty record, a sample rate not
/// above 200 Hz, or a settle_s that leaves no sample.
WeightedMetrics ComputeWeightedMetrics(std::span<const double> accel_m_per_s2, double sample_rate_hz,
                                       Weighting w = Weighting::kWk, double settle_s = 0.0);

/// ISO 2631-1 Annex C reading of a_w (public transport comfort). The standard's ranges
/// overlap (0.315–0.63, 0.5–1, 0.8–1.6, 1.25–2.5, > 2); this reading lets each class
/// start where the standard first names it, so in an overlap the more severe class
/// wins: [0, 0.315) "not uncomfortable", [0.315, 0.5) "a little uncomfortable",
/// [0.5, 0.8) "fairly uncomfortable", [0.8, 1.25) "uncomfortable", [1.25, 2.0)
/// "very uncomfortable", ≥ 2.0 "extremely uncomfortable". Throws
/// std::invalid_argument for a negative or NaN a_w.
std::string_view ComfortClass(double a_w_m_per_s2);

/// Position of ComfortClass(a_w) on that scale: the number of class boundaries
/// (0.315, 0.5, 0.8, 1.25, 2.0 m/s²) that a_w reaches, 0 "not uncomfortable" …
/// 5 "extremely uncomfortable". Same throws as ComfortClass.
int ComfortClassIndex(double a_w_m_per_s2);

/// The class name of a ComfortClassIndex value. Throws std::invalid_argument outside 0…5.
std::string_view ComfortClassName(int index);

/// SEAT (ISO 10326-1) in %: 100·a_w(seat)/a_w(body); below 100 the seat isolates.
/// Returns 0 when a_w_body_m_per_s2 == 0.
double SeatEffectiveAmplitudeTransmissibility(double a_w_seat_m_per_s2, double a_w_body_m_per_s2);

}  // namespace seatbench::analysis
