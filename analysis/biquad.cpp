#include "analysis/biquad.hpp"

#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>

namespace seatbench::analysis {

std::vector<AnalogBiquad> ButterworthSections(int order, double corner_hz, FilterType type) {
  if (order < 1 || !std::isfinite(corner_hz) || !(corner_hz > 0.0)) {
    std::ostringstream msg;
    msg << "ButterworthSections: order = " << order << " must be >= 1 and corner_hz = " << corner_hz
        << " finite and > 0";
    throw std::invalid_argument(msg.str());
  }
  const double w_c = 2.0 * std::numbers::pi * corner_hz;
  const bool high_pass = type == FilterType::kHighPass;
  std::vector<AnalogBiquad> sections;
  for (int k = 0; k < order / 2; ++k) {
    const double angle = std::numbers::pi * (2 * k + 1 + order % 2) / (2.0 * order);
    const double d1 = 2.0 * std::cos(angle) * w_c;  // w_c / Q
    sections.push_back(high_pass ? AnalogBiquad{1.0, 0.0, 0.0, 1.0, d1, w_c * w_c}
                                 : AnalogBiquad{0.0, 0.0, w_c * w_c, 1.0, d1, w_c * w_c});
  }
  if (order % 2 == 1) {
    sections.push_back(high_pass ? AnalogBiquad{0.0, 1.0, 0.0, 0.0, 1.0, w_c}
                                 : AnalogBiquad{0.0, 0.0, w_c, 0.0, 1.0, w_c});
  }
  return sections;
}

std::complex<double> AnalogBiquadResponse(const AnalogBiquad& h, double f_hz) {
  const std::complex<double> s(0.0, 2.0 * std::numbers::pi * f_hz);
  return (h.n2 * s * s + h.n1 * s + h.n0) / (h.d2 * s * s + h.d1 * s + h.d0);
}

std::complex<double> AnalogCascadeResponse(std::span<const AnalogBiquad> sections, double f_hz) {
  std::complex<double> h(1.0, 0.0);
  for (const AnalogBiquad& s : sections) h *= AnalogBiquadResponse(s, f_hz);
  return h;
}

std::complex<double> BiquadResponse(const Biquad& h, double f_hz, double sample_rate_hz) {
  const std::complex<double> z_inv = std::polar(1.0, -2.0 * std::numbers::pi * f_hz / sample_rate_hz);
  return (h.b0 + h.b1 * z_inv + h.b2 * z_inv * z_inv) / (1.0 + h.a1 * z_inv + h.a2 * z_inv * z_inv);
}

Biquad BilinearTransform(const AnalogBiquad& h, double sample_rate_hz, double warp_hz) {
  if (!(sample_rate_hz > 0.0) || !(warp_hz > 0.0) || !(warp_hz < 0.5 * sample_rate_hz)) {
    std::ostringstream msg;
    msg << "BilinearTransform: warp_hz = " << warp_hz << " must lie in (0, sample_rate_hz / 2) with sample_rate_hz = "
        << sample_rate_hz << " > 0";
    throw std::invalid_argument(msg.str());
  }
  const double k = 2.0 * std::numbers::pi * warp_hz / std::tan(std::numbers::pi * warp_hz / sample_rate_hz);
  if (h.n2 == 0.0 && h.d2 == 0.0) {
    // first order: s = k (1 - z^-1) / (1 + z^-1), multiplied through by (1 + z^-1)
    const double e0 = h.d1 * k + h.d0;
    return Biquad{(h.n1 * k + h.n0) / e0, (h.n0 - h.n1 * k) / e0, 0.0, (h.d0 - h.d1 * k) / e0, 0.0};
  }
  const double k2 = k * k;
  // substitute s = k (1 - z^-1) / (1 + z^-1) and multiply through by (1 + z^-1)^2
  const double c0 = h.n2 * k2 + h.n1 * k + h.n0;
  const double c1 = 2.0 * (h.n0 - h.n2 * k2);
  const double c2 = h.n2 * k2 - h.n1 * k + h.n0;
  const double e0 = h.d2 * k2 + h.d1 * k + h.d0;
  const double e1 = 2.0 * (h.d0 - h.d2 * k2);
  const double e2 = h.d2 * k2 - h.d1 * k + h.d0;
  return Biquad{c0 / e0, c1 / e0, c2 / e0, e1 / e0, e2 / e0};
}

std::vector<double> FilterCascade(std::span<const Biquad> sections, std::span<const double> x) {
  std::vector<double> y(x.begin(), x.end());
  if (y.empty()) return y;
  double u = y.front();
  for (const Biquad& h : sections) {
    // steady state of the transposed direct form II for a constant input u
    const double gain = (h.b0 + h.b1 + h.b2) / (1.0 + h.a1 + h.a2);
    const double y_ss = gain * u;
    double z2 = h.b2 * u - h.a2 * y_ss;
    double z1 = h.b1 * u - h.a1 * y_ss + z2;
    for (double& v : y) {
      const double in = v;
      const double out = h.b0 * in + z1;
      z1 = h.b1 * in - h.a1 * out + z2;
      z2 = h.b2 * in - h.a2 * out;
      v = out;
    }
    u = y_ss;
  }
  return y;
}

}  // namespace seatbench::analysis
