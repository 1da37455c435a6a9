#include "scenarios/iso7096.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstddef>
#include <sstream>
#include <stdexcept>
#include <string>

#include "scenarios/rng.hpp"

namespace seatbench::scenarios {
namespace {

// docs/model.md §12.3, values as coded in HVLab's hvtestsignal.m
constexpr std::array<EmClassSpec, 9> kEmClassTable{{
    {4, 1.5, 4, 2.5, 2.82, 1.71, 11.22, std::nullopt},
    {4, 1.5, 4, 3.0, 2.72, 2.05, 11.22, std::nullopt},
    {4, 1.5, 4, 3.0, 1.93, 1.73, 11.22, std::nullopt},
    {4, 1.5, 4, 3.0, 0.60, 0.96, 11.22, std::nullopt},
    {4, 1.5, 1, 3.5, 1.11, 1.94, 17.78, std::nullopt},
    {2, 6.5, 2, 9.0, 0.79, 1.65, 17.78, 0.7},
    {8, 3.0, 8, 3.5, 9.25, 2.36, 11.22, std::nullopt},
    {4, 3.0, 2, 3.0, 1.45, 1.05, 17.78, std::nullopt},
    {4, 3.5, 2, 4.0, 2.10, 1.63, 17.78, std::nullopt},
}};

// order of each Butterworth filter of the rms band-pass
constexpr int kEmBandPassOrder = 4;

// the integration grid of the analogue responses: Simpson in ln f over [kLow, kHigh] Hz; the
// integrand falls at least as f^16 below 0.89 Hz and f^-10 above the band, so the truncated
// tails are below 1e-15 of the integral
constexpr double kEmGridLowHz = 1e-2;
constexpr double kEmGridHighHz = 2e3;
constexpr int kEmGridIntervals = 20000;  // even

// appends the bilinear transform of a Butterworth filter, pre-warped at its corner
void AppendDigitalButterworth(std::vector<analysis::Biquad>& out, int order, double corner_hz,
                              analysis::FilterType type, double sample_rate_hz) {
  for (const analysis::AnalogBiquad& s : analysis::ButterworthSections(order, corner_hz, type)) {
    out.push_back(analysis::BilinearTransform(s, sample_rate_hz, corner_hz));
  }
}

// the sample rate of dt_s, checked against the class's highest corner (the rms band edge)
double EmSampleRateHz(EmClass em_class, double dt_s) {
  if (!std::isfinite(dt_s) || !(dt_s > 0.0)) {
    std::ostringstream out;
    out << "iso7096: dt_s = " << dt_s << " must be finite and > 0";
    throw std::invalid_argument(out.str());
  }
  const EmClassSpec& spec = GetEmClassSpec(em_class);
  const double highest_hz = std::max({spec.high_pass_hz, spec.low_pass_hz, spec.rms_band_high_hz});
  if (!(highest_hz < 0.5 / dt_s)) {
    std::ostringstream out;
    out << "iso7096: dt_s = " << dt_s << " s puts the Nyquist frequency " << 0.5 / dt_s
        << " Hz at or below the " << plant::EnumToString(em_class) << " corner " << highest_hz
        << " Hz";
    throw std::invalid_argument(out.str());
  }
  return 1.0 / dt_s;
}

}  // namespace

const EmClassSpec& GetEmClassSpec(EmClass em_class) {
  const auto index = static_cast<std::size_t>(em_class);
  if (index >= kEmClassTable.size()) {
    throw std::invalid_argument("iso7096.em_class is not one of " +
                                plant::EnumChoices<EmClass>());
  }
  return kEmClassTable[index];
}

std::pair<double, double> EmRmsBandHz(EmClass em_class) {
  return {kEmRmsBandLowHz, GetEmClassSpec(em_class).rms_band_high_hz};
}

std::optional<double> EmSeatLimit(EmClass em_class) { return GetEmClassSpec(em_class).seat_limit; }

void Iso7096Params::Validate() const {
  GetEmClassSpec(em_class);
  Iso7096Params copy = *this;
  plant::ValidateFields(copy, "iso7096.");
}

std::vector<analysis::AnalogBiquad> Iso7096ShapingSections(EmClass em_class) {
  const EmClassSpec& spec = GetEmClassSpec(em_class);
  std::vector<analysis::AnalogBiquad> sections = analysis::ButterworthSections(
      spec.high_pass_order, spec.high_pass_hz, analysis::FilterType::kHighPass);
  for (const analysis::AnalogBiquad& s : analysis::ButterworthSections(
           spec.low_pass_order, spec.low_pass_hz, analysis::FilterType::kLowPass)) {
    sections.push_back(s);
  }
  return sections;
}

std::vector<analysis::AnalogBiquad> Iso7096BandPassSections(EmClass em_class) {
  std::vector<analysis::AnalogBiquad> sections = analysis::ButterworthSections(
      kEmBandPassOrder, kEmRmsBandLowHz, analysis::FilterType::kHighPass);
  for (const analysis::AnalogBiquad& s :
       analysis::ButterworthSections(kEmBandPassOrder, GetEmClassSpec(em_class).rms_band_high_hz,
                                     analysis::FilterType::kLowPass)) {
    sections.push_back(s);
  }
  return sections;
}

std::vector<analysis::Biquad> Iso7096DigitalShaping(EmClass em_class, double dt_s) {
  const double fs_hz = EmSampleRateHz(em_class, dt_s);
  const EmClassSpec& spec = GetEmClassSpec(em_class);
  std::vector<analysis::Biquad> out;
  AppendDigitalButterworth(out, spec.high_pass_order, spec.high_pass_hz,
                           analysis::FilterType::kHighPass, fs_hz);
  AppendDigitalButterworth(out, spec.low_pass_order, spec.low_pass_hz,
                           analysis::FilterType::kLowPass, fs_hz);
  return out;
}

std::vector<analysis::Biquad> Iso7096DigitalBandPass(EmClass em_class, double dt_s) {
  const double fs_hz = EmSampleRateHz(em_class, dt_s);
  std::vector<analysis::Biquad> out;
  AppendDigitalButterworth(out, kEmBandPassOrder, kEmRmsBandLowHz,
                           analysis::FilterType::kHighPass, fs_hz);
  AppendDigitalButterworth(out, kEmBandPassOrder, GetEmClassSpec(em_class).rms_band_high_hz,
                           analysis::FilterType::kLowPass, fs_hz);
  return out;
}

double Iso7096TargetPsd(const Iso7096Params& params, double f_hz) {
  params.Validate();
  const EmClassSpec& spec = GetEmClassSpec(params.em_class);
  const std::vector<analysis::AnalogBiquad> shaping = Iso7096ShapingSections(params.em_class);
  return std::norm(analysis::AnalogCascadeResponse(shaping, f_hz)) *
         spec.plateau_m2_per_s4_per_hz * params.rms_scale * params.rms_scale;
}

double Iso7096GeneratedPlateau(const Iso7096Params& params) {
  params.Validate();
  const std::vector<analysis::AnalogBiquad> shaping = Iso7096ShapingSections(params.em_class);
  const std::vector<analysis::AnalogBiquad> band = Iso7096BandPassSections(params.em_class);
  // ∫|H_HP H_LP H_BP|² df = ∫ f |H|² d(ln f), Simpson's rule
  const double log_low = std::log(kEmGridLowHz);
  const double step = (std::log(kEmGridHighHz) - log_low) / kEmGridIntervals;
  double sum = 0.0;
  for (int i = 0; i <= kEmGridIntervals; ++i) {
    const double f_hz = std::exp(log_low + step * i);
    const double weight = (i == 0 || i == kEmGridIntervals) ? 1.0 : (i % 2 == 1 ? 4.0 : 2.0);
    sum += weight * f_hz *
           std::norm(analysis::AnalogCascadeResponse(shaping, f_hz) *
                     analysis::AnalogCascadeResponse(band, f_hz));
  }
  const double band_integral_hz = sum * step / 3.0;
  const double rms_m_per_s2 = params.rms_scale * GetEmClassSpec(params.em_class).rms_m_per_s2;
  return rms_m_per_s2 * rms_m_per_s2 / band_integral_hz;
}

RoadProfile GenerateIso7096Platform(const Iso7096Params& params, double duration_s, double dt_s,
                                    std::uint64_t seed) {
  params.Validate();
  const std::size_t count = RoadSampleCount(duration_s, dt_s);
  const std::vector<analysis::Biquad> shaping = Iso7096DigitalShaping(params.em_class, dt_s);
  // one-sided PSD of g·w is 2 g² dt: the plateau fixes g
  const double gain = std::sqrt(Iso7096GeneratedPlateau(params) / (2.0 * dt_s));
  std::vector<double> noise(count, 0.0);
  Rng rng(seed);
  for (std::size_t k = 1; k < count; ++k) noise[k] = gain * rng.StandardNormal();
  // noise[0] = 0: FilterCascade starts from the steady state of the first sample, here the
  // zero state
  return RoadProfile{dt_s, analysis::FilterCascade(shaping, noise), plant::Base::kPlatform};
}

}  // namespace seatbench::scenarios
