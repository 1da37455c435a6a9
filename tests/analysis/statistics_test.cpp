#include "analysis/statistics.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <vector>

#include "tests/analysis/test_signals.hpp"

namespace seatbench::analysis {
namespace {

using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;

TEST_CASE("RMS of A·sin over whole periods is A/√2", "[analysis][statistics]") {
  const auto amplitude = GENERATE(0.03, 1.0, 250.0);
  const std::vector<double> x = test::Sine(amplitude, 5.0, 1000.0, 2.0, 0.3);
  CHECK_THAT(Rms(x), WithinRel(amplitude / std::numbers::sqrt2, 1e-12));
  CHECK_THAT(ComputeStats(x).rms, WithinRel(amplitude / std::numbers::sqrt2, 1e-12));
}

TEST_CASE("ComputeStats on a known array", "[analysis][statistics]") {
  const std::vector<double> x{1.0, -2.0, 3.0, -4.0, 0.5};
  const SignalStats s = ComputeStats(x);
  CHECK(s.max == 3.0);
  CHECK(s.min == -4.0);
  CHECK_THAT(s.mean_abs, WithinRel(10.5 / 5.0, 1e-15));
  CHECK_THAT(s.rms, WithinRel(std::sqrt(30.25 / 5.0), 1e-15));

  const SignalStats single = ComputeStats(std::vector<double>{-0.25});
  CHECK(single.max == -0.25);
  CHECK(single.min == -0.25);
  CHECK(single.mean_abs == 0.25);
  CHECK(single.rms == 0.25);
}

TEST_CASE("the mean of |A·sin| is 2A/π", "[analysis][statistics]") {
  // 5 Hz at 1 kHz puts the peaks on samples
  const std::vector<double> x = test::Sine(2.0, 5.0, 1000.0, 5.0);
  const SignalStats s = ComputeStats(x);
  CHECK_THAT(s.mean_abs, WithinRel(4.0 / std::numbers::pi, 1e-4));
  CHECK_THAT(s.max, WithinRel(2.0, 1e-12));
  CHECK_THAT(s.min, WithinRel(-2.0, 1e-12));
}

TEST_CASE("empty signals are rejected", "[analysis][statistics]") {
  const std::vector<double> empty;
  CHECK_THROWS_AS(ComputeStats(empty), std::invalid_argument);
  CHECK_THROWS_AS(Rms(empty), std::invalid_argument);
  CHECK_THROWS_AS(ChatteringIndex(empty, 1000.0), std::invalid_argument);
  CHECK_THROWS_AS(SignChangesPerSecond(empty, 1000.0), std::invalid_argument);
}

TEST_CASE("ReductionPercent", "[analysis][statistics]") {
  // Table 4, backstepping_smc against passive seat velocity RMS
  CHECK_THAT(ReductionPercent(0.0913, 0.1642), WithinAbs(44.4, 0.05));
  CHECK(ReductionPercent(1.0, 1.0) == 0.0);
  CHECK_THAT(ReductionPercent(2.0, 1.0), WithinRel(-100.0, 1e-15));
  CHECK(ReductionPercent(1.0, 0.0) == 0.0);
}

TEST_CASE("SettledTail drops the samples before settle_s", "[analysis][statistics]") {
  std::vector<double> x(1000);
  for (std::size_t i = 0; i < x.size(); ++i) x[i] = static_cast<double>(i);
  // 0.3·1000 rounds to 300.00000000000006: still sample 300
  CHECK(SettledTail(x, 1000.0, 0.3).front() == 300.0);
  CHECK(SettledTail(x, 1000.0, 0.3).size() == 700);
  CHECK(SettledTail(x, 1000.0, 0.0).size() == 1000);
  CHECK(SettledTail(x, 1000.0, 0.0005).front() == 1.0);
  CHECK_THROWS_AS(SettledTail(x, 1000.0, 1.0), std::invalid_argument);
  CHECK_THROWS_AS(SettledTail(x, 1000.0, -0.1), std::invalid_argument);
  CHECK_THROWS_AS(SettledTail(x, 0.0, 0.1), std::invalid_argument);
}

TEST_CASE("chattering index separates a smooth force from a switching one", "[analysis][statistics]") {
  const double fs_hz = 1000.0;
  const std::vector<double> smooth = test::Sine(100.0, 2.0, fs_hz, 10.0);
  std::vector<double> square(smooth.size());
  for (std::size_t i = 0; i < square.size(); ++i) square[i] = smooth[i] >= 0.0 ? 100.0 : -100.0;
  const double smooth_index = ChatteringIndex(smooth, fs_hz);
  const double square_index = ChatteringIndex(square, fs_hz);
  CHECK(smooth_index < 0.01 * square_index);
  CHECK(square_index > 5.0);
  // a sine well above the cutoff passes almost unchanged (|H(200 Hz)| ≈ 0.998)
  const std::vector<double> fast = test::Sine(1.0, 200.0, fs_hz, 2.0);
  CHECK_THAT(ChatteringIndex(fast, fs_hz), WithinRel(1.0 / std::numbers::sqrt2, 0.01));
  // a constant preload is not chattering
  CHECK_THAT(ChatteringIndex(std::vector<double>(2000, 80.0), fs_hz), WithinAbs(0.0, 1e-12));
  CHECK_THROWS_AS(ChatteringIndex(smooth, fs_hz, 500.0), std::invalid_argument);
  CHECK_THROWS_AS(ChatteringIndex(smooth, fs_hz, 0.0), std::invalid_argument);
}

TEST_CASE("a 10 Hz sine changes sign 20 times per second", "[analysis][statistics]") {
  const std::vector<double> x = test::Sine(1.0, 10.0, 1000.0, 10.0, 0.1);
  CHECK_THAT(SignChangesPerSecond(x, 1000.0), WithinAbs(20.0, 1e-12));
  // exact zeros are skipped rather than counted twice
  const std::vector<double> with_zeros{1.0, 0.0, -1.0, 0.0, 0.0, -2.0, 3.0, 0.0};
  CHECK_THAT(SignChangesPerSecond(with_zeros, 8.0), WithinAbs(2.0, 1e-15));
}

}  // namespace
}  // namespace seatbench::analysis
