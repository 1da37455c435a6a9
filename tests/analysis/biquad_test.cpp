#include "analysis/biquad.hpp"

#include <array>
#include <catch2/catch.hpp>
#include <cmath>
#include <complex>
#include <numbers>
#include <stdexcept>
#include <vector>

#include "tests/analysis/test_signals.hpp"

namespace seatbench::analysis {
namespace {

using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;

// the 2-pole Butterworth low-pass, one section
AnalogBiquad ButterworthLowPass(double f_c_hz) {
  return ButterworthSections(2, f_c_hz, FilterType::kLowPass).front();
}

TEST_CASE("Butterworth sections have the maximally flat magnitude 1/(1 + (f/fc)^2n)",
          "[analysis][biquad]") {
  const int order = GENERATE(1, 2, 3, 4, 5, 8);
  const double f_c_hz = 3.5;
  const auto low = ButterworthSections(order, f_c_hz, FilterType::kLowPass);
  const auto high = ButterworthSections(order, f_c_hz, FilterType::kHighPass);
  CHECK(low.size() == static_cast<std::size_t>((order + 1) / 2));
  for (const double f_hz : {0.1, 1.0, 3.5, 5.0, 40.0}) {
    const double ratio_2n = std::pow(f_hz / f_c_hz, 2.0 * order);
    CHECK_THAT(std::norm(AnalogCascadeResponse(low, f_hz)), WithinRel(1.0 / (1.0 + ratio_2n), 1e-12));
    CHECK_THAT(std::norm(AnalogCascadeResponse(high, f_hz)), WithinRel(ratio_2n / (1.0 + ratio_2n), 1e-12));
  }
}

TEST_CASE("Butterworth Q values are those of the pole angles", "[analysis][biquad]") {
  // docs/model.md §12.3: 2-pole 0.7071; 4-pole 0.541, 1.306; 8-pole 0.510, 0.601, 0.900, 2.563
  const auto q_values = [](int order) {
    std::vector<double> q;
    for (const AnalogBiquad& s : ButterworthSections(order, 1.0, FilterType::kLowPass)) {
      q.push_back(std::sqrt(s.d0 * s.d2) / s.d1);
    }
    return q;
  };
  CHECK_THAT(q_values(2).at(0), WithinAbs(0.7071, 5e-5));
  const std::vector<double> q4 = q_values(4);
  CHECK_THAT(q4.at(0), WithinAbs(0.541, 5e-4));
  CHECK_THAT(q4.at(1), WithinAbs(1.306, 1e-3));
  const std::vector<double> q8 = q_values(8);
  CHECK_THAT(q8.at(0), WithinAbs(0.510, 5e-4));
  CHECK_THAT(q8.at(1), WithinAbs(0.601, 5e-4));
  CHECK_THAT(q8.at(2), WithinAbs(0.900, 5e-4));
  CHECK_THAT(q8.at(3), WithinAbs(2.563, 5e-4));
  CHECK_THROWS_AS(ButterworthSections(0, 1.0, FilterType::kLowPass), std::invalid_argument);
  CHECK_THROWS_AS(ButterworthSections(2, 0.0, FilterType::kHighPass), std::invalid_argument);
}

TEST_CASE("a first-order section stays first order under the bilinear transform", "[analysis][biquad]") {
  const double fs_hz = 1000.0;
  const auto type = GENERATE(FilterType::kLowPass, FilterType::kHighPass);
  const AnalogBiquad analogue = ButterworthSections(1, 3.5, type).front();
  const Biquad digital = BilinearTransform(analogue, fs_hz, 3.5);
  CHECK(digital.b2 == 0.0);
  CHECK(digital.a2 == 0.0);
  const std::complex<double> h_a = AnalogBiquadResponse(analogue, 3.5);
  const std::complex<double> h_d = BiquadResponse(digital, 3.5, fs_hz);
  CHECK_THAT(h_d.real(), WithinAbs(h_a.real(), 1e-12));
  CHECK_THAT(h_d.imag(), WithinAbs(h_a.imag(), 1e-12));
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
