#include "analysis/iso2631.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string>

#include "analysis/biquad.hpp"
#include "analysis/statistics.hpp"

namespace seatbench::analysis {
namespace {

constexpr double kButterworthQ = 0.70710678118654752440;  // 1/√2
constexpr double kMtvvTau_s = 1.0;
constexpr double kMtvvRatioLimit = 1.5;
constexpr double kVdvRatioLimit = 1.75;

constexpr WeightingConstants kWkConstants{0.4, kButterworthQ, 100.0, kButterworthQ, 12.5, 12.5, 0.63,
                                          true, 2.37, 0.91, 3.35, 0.91};
constexpr WeightingConstants kWdConstants{0.4, kButterworthQ, 100.0, kButterworthQ, 2.0, 2.0, 0.63,
                                          false, 0.0, 0.0, 0.0, 0.0};

double Omega(double f_hz) { return 2.0 * std::numbers::pi * f_hz; }

// one analogue factor of the weighting and the frequency its bilinear transform is warped at
struct Factor {
  AnalogBiquad h;
  double warp_hz;
};

std::vector<Factor> Factors(Weighting w) {
  const WeightingConstants c = GetWeightingConstants(w);
  const double w1 = Omega(c.f1_hz);
  const double w2 = Omega(c.f2_hz);
  const double w3 = Omega(c.f3_hz);
  const double w4 = Omega(c.f4_hz);
  std::vector<Factor> factors{
      {AnalogBiquad{1.0, 0.0, 0.0, 1.0, w1 / c.q1, w1 * w1}, c.f1_hz},
      {AnalogBiquad{0.0, 0.0, w2 * w2, 1.0, w2 / c.q2, w2 * w2}, c.f2_hz},
      // (1 + s/w3) / (1 + s/(q4 w4) + s²/w4²) scaled by w4²
      {AnalogBiquad{0.0, w4 * w4 / w3, w4 * w4, 1.0, w4 / c.q4, w4 * w4}, c.f4_hz},
  };
  if (c.has_upward_step) {
    const double w5 = Omega(c.f5_hz);
    const double w6 = Omega(c.f6_hz);
    // (1 + s/(q5 w5) + s²/w5²)/(1 + s/(q6 w6) + s²/w6²)·(w5/w6)² in monic form
    factors.push_back({AnalogBiquad{1.0, w5 / c.q5, w5 * w5, 1.0, w6 / c.q6, w6 * w6}, std::sqrt(c.f5_hz * c.f6_hz)});
  }
  return factors;
}

std::vector<Biquad> Sections(Weighting w, double sample_rate_hz) {
  const WeightingConstants c = GetWeightingConstants(w);
  if (!(sample_rate_hz > 2.0 * c.f2_hz)) {
    std::ostringstream msg;
    msg << "ISO 2631-1 weighting " << WeightingName(w) << ": sample_rate_hz = " << sample_rate_hz
        << " must exceed 2·f2 = " << 2.0 * c.f2_hz << " Hz";
    throw std::invalid_argument(msg.str());
  }
  std::vector<Biquad> sections;
  for (const Factor& f : Factors(w)) sections.push_back(BilinearTransform(f.h, sample_rate_hz, f.warp_hz));
  return sections;
}

}  // namespace

std::string_view WeightingName(Weighting w) { return w == Weighting::kWk ? "wk" : "wd"; }

WeightingConstants GetWeightingConstants(Weighting w) { return w == Weighting::kWk ? kWkConstants : kWdConstants; }

std::vector<AnalogBiquad> AnalogSections(Weighting w) {
  std::vector<AnalogBiquad> sections;
  for (const Factor& f : Factors(w)) sections.push_back(f.h);
  return sections;
}

std::complex<double> AnalogResponse(Weighting w, double f_hz) {
  std::complex<double> h = 1.0;
  for (const AnalogBiquad& s : AnalogSections(w)) h *= AnalogBiquadResponse(s, f_hz);
  return h;
}

std::complex<double> DigitalResponse(Weighting w, double f_hz, double sample_rate_hz) {
  std::complex<double> h = 1.0;
  for (const Biquad& s : Sections(w, sample_rate_hz)) h *= BiquadResponse(s, f_hz, sample_rate_hz);
  return h;
}

std::vector<double> ApplyWeighting(Weighting w, std::span<const double> x, double sample_rate_hz) {
  return FilterCascade(Sections(w, sample_rate_hz), x);
}

std::vector<double> RunningRms(std::span<const double> a, double sample_rate_hz, double tau_s) {
  if (a.empty()) throw std::invalid_argument("RunningRms: empty signal");
  if (!(sample_rate_hz > 0.0) || !(tau_s > 0.0)) {
    std::ostringstream msg;
    msg << "RunningRms: sample_rate_hz = " << sample_rate_hz << " and tau_s = " << tau_s << " must both be > 0";
    throw std::invalid_argument(msg.str());
  }
  const auto rounded = static_cast<std::size_t>(std::llround(tau_s * sample_rate_hz));
  const std::size_t n = std::clamp<std::size_t>(rounded, 1, a.size());
  std::vector<double> out(a.size() - n + 1);
  double sum_sq = 0.0;
  for (std::size_t i = 0; i < n; ++i) sum_sq += a[i] * a[i];
  const double inv_n = 1.0 / static_cast<double>(n);
  out[0] = std::sqrt(sum_sq * inv_n);
  for (std::size_t i = 1; i < out.size(); ++i) {
    sum_sq += a[i + n - 1] * a[i + n - 1] - a[i - 1] * a[i - 1];
    out[i] = std::sqrt(std::max(sum_sq, 0.0) * inv_n);
  }
  return out;
}

WeightedMetrics ComputeWeightedMetrics(std::span<const double> accel_m_per_s2, double sample_rate_hz, Weighting w,
                                       double settle_s) {
  if (accel_m_per_s2.empty()) throw std::invalid_argument("ComputeWeightedMetrics: empty signal");
  const std::vector<double> weighted = ApplyWeighting(w, accel_m_per_s2, sample_rate_hz);
  const std::span<const double> a_w = SettledTail(weighted, sample_rate_hz, settle_s);

  double peak = 0.0;
  double sum_fourth = 0.0;
  for (const double v : a_w) {
    peak = std::max(peak, std::abs(v));
    const double v2 = v * v;
    sum_fourth += v2 * v2;
  }
  const double duration_s = static_cast<double>(a_w.size()) / sample_rate_hz;
  const std::vector<double> running = RunningRms(a_w, sample_rate_hz, kMtvvTau_s);

  WeightedMetrics m{};
  m.a_w_m_per_s2 = Rms(a_w);
  m.mtvv_m_per_s2 = *std::max_element(running.begin(), running.end());
  m.vdv_m_per_s1_75 = std::pow(sum_fourth / sample_rate_hz, 0.25);
  if (m.a_w_m_per_s2 > 0.0) {
    m.crest_factor = peak / m.a_w_m_per_s2;
    m.mtvv_ratio = m.mtvv_m_per_s2 / m.a_w_m_per_s2;
    m.vdv_ratio = m.vdv_m_per_s1_75 / (m.a_w_m_per_s2 * std::pow(duration_s, 0.25));
  }
  m.additional_methods_advised = m.mtvv_ratio > kMtvvRatioLimit || m.vdv_ratio > kVdvRatioLimit;
  m.comfort_class = std::string(ComfortClass(m.a_w_m_per_s2));
  return m;
}

namespace {

// lower bound of each class above the first (ISO 2631-1 Annex C, lower-bound reading)
constexpr double kComfortBounds_m_per_s2[] = {0.315, 0.5, 0.8, 1.25, 2.0};
constexpr std::string_view kComfortNames[] = {"not uncomfortable",   "a little uncomfortable",
                                              "fairly uncomfortable", "uncomfortable",
                                              "very uncomfortable",   "extremely uncomfortable"};

}  // namespace

int ComfortClassIndex(double a_w_m_per_s2) {
  if (!(a_w_m_per_s2 >= 0.0)) {
    std::ostringstream msg;
    msg << "ComfortClass: a_w_m_per_s2 = " << a_w_m_per_s2 << " must be >= 0";
    throw std::invalid_argument(msg.str());
  }
  int index = 0;
  for (const double bound : kComfortBounds_m_per_s2) index += a_w_m_per_s2 >= bound ? 1 : 0;
  return index;
}

std::string_view ComfortClassName(int index) {
  if (index < 0 || index >= static_cast<int>(std::size(kComfortNames))) {
    throw std::invalid_argument("ComfortClassName: index " + std::to_string(index) + " is outside [0, 5]");
  }
  return kComfortNames[index];
}

std::string_view ComfortClass(double a_w_m_per_s2) { return ComfortClassName(ComfortClassIndex(a_w_m_per_s2)); }

double SeatEffectiveAmplitudeTransmissibility(double a_w_seat_m_per_s2, double a_w_body_m_per_s2) {
  if (a_w_body_m_per_s2 == 0.0) return 0.0;
  return 100.0 * a_w_seat_m_per_s2 / a_w_body_m_per_s2;
}

}  // namespace seatbench::analysis
