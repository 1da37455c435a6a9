#pragma once
// Second-order sections: analogue prototypes, Butterworth designs, the bilinear
// transform with pre-warping, and a cascade filter. Shared by the ISO 2631-1
// weightings, the chattering index and the ISO 7096 seat-test inputs.
#include <complex>
#include <span>
#include <vector>

namespace seatbench::analysis {

/// Continuous-time section H(s) = (n2 s² + n1 s + n0) / (d2 s² + d1 s + d0).
struct AnalogBiquad {
  double n2 = 0.0;
  double n1 = 0.0;
  double n0 = 1.0;
  double d2 = 0.0;
  double d1 = 0.0;
  double d0 = 1.0;
};

/// Discrete-time section H(z) = (b0 + b1 z⁻¹ + b2 z⁻²) / (1 + a1 z⁻¹ + a2 z⁻²).
struct Biquad {
  double b0 = 1.0;
  double b1 = 0.0;
  double b2 = 0.0;
  double a1 = 0.0;
  double a2 = 0.0;
};

/// Pass band of a Butterworth design.
enum class FilterType { kLowPass, kHighPass };

/// Analogue Butterworth filter of `order` n ≥ 1 with its −3 dB corner at corner_hz, as
/// sections of unit pass-band gain whose product has |H(j2πf)|² = 1/(1 + (f/f_c)^{±2n}).
/// Poles at angles φ_k = π(2k + 1 + n mod 2)/(2n), k = 0 … ⌊n/2⌋ − 1, from the negative
/// real axis give the second-order sections, Q_k = 1/(2 cos φ_k) (in order: n = 2: 0.7071;
/// n = 4: 0.541, 1.307; n = 8: 0.510, 0.601, 0.900, 2.563); an odd order adds one
/// first-order section (n2 = d2 = 0) last. Throws std::invalid_argument unless order ≥ 1 and corner_hz is
/// finite and positive.
std::vector<AnalogBiquad> ButterworthSections(int order, double corner_hz, FilterType type);

/// Response of an analogue section at s = j·2π·f.
std::complex<double> AnalogBiquadResponse(const AnalogBiquad& h, double f_hz);

/// Response of a cascade of analogue sections at s = j·2π·f: the product of theirs (1 if empty).
std::complex<double> AnalogCascadeResponse(std::span<const AnalogBiquad> sections, double f_hz);

/// Response of a digital section at z = exp(j·2π·f/fs).
std::complex<double> BiquadResponse(const Biquad& h, double f_hz, double sample_rate_hz);

/// Bilinear transform s = K·(1 − z⁻¹)/(1 + z⁻¹) with K = 2π·f_w / tan(π·f_w/fs): the
/// digital response equals the analogue one exactly at the warping frequency f_w
/// (pre-warping), and the analogue frequency axis 0…∞ maps onto 0…fs/2.
/// A first-order section (n2 = d2 = 0) gives a first-order digital one (b2 = a2 = 0):
/// the common factor 1 + z⁻¹ is divided out rather than left as a pole at z = −1.
/// Throws std::invalid_argument unless fs > 0 and 0 < f_w < fs/2.
Biquad BilinearTransform(const AnalogBiquad& h, double sample_rate_hz, double warp_hz);

/// Runs x through the sections in order (transposed direct form II, one forward
/// pass). Every section starts from the steady state it would have reached had the
/// input been constant at x[0] forever, so a constant offset produces no start-up
/// transient (for a signal that starts at 0 this is the zero state). Empty in, empty out.
std::vector<double> FilterCascade(std::span<const Biquad> sections, std::span<const double> x);

}  // namespace seatbench::analysis
