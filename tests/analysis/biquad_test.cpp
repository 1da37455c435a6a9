#include "analysis/biquad.hpp"

#include <array>
#include <catch2/catch.hpp>
#include <cmath>
#include <complex>
#include <numbers>
#include <stdexcept>

#include "tests/analysis/test_signals.hpp"

namespace seatbench::analysis {
namespace {

using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;

AnalogBiquad ButterworthLowPass(double f_c_hz) {
  const double w_c = 2.0 * std::numbers::pi * f_c_hz;
  return AnalogBiquad{0.0, 0.0, w_c * w_c, 1.0, std::numbers::sqrt2 * w_c, w_c * w_c};
}

TEST_CASE("bilinear transform matches the analogue response at the warping frequency", "[analysis][biquad]") {
  const double fs_hz = 1000.0;
  const auto f_w_hz = GENERATE(0.4, 12.5, 100.0, 400.0);
  const AnalogBiquad analogue = ButterworthLowPass(f_w_hz);
  const Biquad digital = BilinearTransform(analogue, fs_hz, f_w_hz);
  const std::complex<double> h_a = AnalogBiquadResponse(analogue, f_w_hz);
  const std::complex<double> h_d = BiquadResponse(digital, f_w_hz, fs_hz);
  CHECK_THAT(h_d.real(), WithinAbs(h_a.real(), 1e-9));
  CHECK_THAT(h_d.imag(), WithinAbs(h_a.imag(), 1e-9));
  // a Butterworth section is 3 dB down at its corner
  CHECK_THAT(std::abs(h_d), WithinRel(std::numbers::sqrt2 / 2.0, 1e-9));
  // DC gain 1, zero at Nyquist
  CHECK_THAT(std::abs(BiquadResponse(digital, 0.0, fs_hz)), WithinRel(1.0, 1e-9));
  CHECK_THAT(std::abs(BiquadResponse(digital, fs_hz / 2.0, fs_hz)), WithinAbs(0.0, 1e-9));
}

TEST_CASE("bilinear transform rejects a warping frequency outside (0, fs/2)", "[analysis][biquad]") {
  const AnalogBiquad h = ButterworthLowPass(10.0);
  CHECK_THROWS_AS(BilinearTransform(h, 1000.0, 0.0), std::invalid_argument);
  CHECK_THROWS_AS(BilinearTransform(h, 1000.0, 500.0), std::invalid_argument);
  CHECK_THROWS_AS(BilinearTransform(h, 0.0, 10.0), std::invalid_argument);
}

TEST_CASE("filtering a sine scales it by the digital response magnitude", "[analysis][biquad]") {
  const double fs_hz = 1000.0;
  const std::array<Biquad, 1> sections{BilinearTransform(ButterworthLowPass(20.0), fs_hz, 20.0)};
  const std::vector<double> x = test::Sine(1.0, 30.0, fs_hz, 4.0);
  const std::vector<double> y = FilterCascade(sections, x);
  REQUIRE(y.size() == x.size());
  // steady-state peak over the last second
  double peak = 0.0;
  for (std::size_t i = 3000; i < y.size(); ++i) peak = std::max(peak, std::abs(y[i]));
  CHECK_THAT(peak, WithinRel(std::abs(BiquadResponse(sections[0], 30.0, fs_hz)), 1e-3));
}

TEST_CASE("a cascade starts from the steady state of its first sample", "[analysis][biquad]") {
  const double fs_hz = 1000.0;
  const std::array<Biquad, 1> sections{BilinearTransform(ButterworthLowPass(5.0), fs_hz, 5.0)};
  const std::vector<double> x(500, 7.5);
  for (const double v : FilterCascade(sections, x)) CHECK_THAT(v, WithinRel(7.5, 1e-12));
  CHECK(FilterCascade(sections, std::vector<double>{}).empty());
}

}  // namespace
}  // namespace seatbench::analysis
