#include "analysis/welch_psd.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <thread>
#include <utility>
#include <vector>

#include "tests/analysis/test_signals.hpp"

namespace seatbench::analysis {
namespace {

using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;

// sum of sines plus uniform noise: broadband with tonal peaks
std::vector<double> MixedSignal(std::size_t n, double fs_hz) {
  std::vector<double> x = test::Noise(0.8, n, 20240611);
  for (std::size_t i = 0; i < n; ++i) {
    const double t_s = static_cast<double>(i) / fs_hz;
    x[i] += 1.5 * std::sin(2.0 * std::numbers::pi * 3.7 * t_s) + 0.7 * std::sin(2.0 * std::numbers::pi * 11.3 * t_s + 1.0) +
            0.2 * std::sin(2.0 * std::numbers::pi * 47.0 * t_s + 2.0) + 0.3;
  }
  return x;
}

double IntegratedPower(const Psd& psd) {
  double sum = 0.0;
  for (const double p : psd.density) sum += p * psd.df_hz;
  return sum;
}

TEST_CASE("Welch PSD layout", "[analysis][welch]") {
  const double fs_hz = 1000.0;
  const WelchPsd welch(1024);
  CHECK(welch.segment_length() == 1024);
  const Psd psd = welch.Compute(MixedSignal(10000, fs_hz), fs_hz);
  REQUIRE(psd.frequency_hz.size() == 513);
  REQUIRE(psd.density.size() == 513);
  CHECK(psd.df_hz == fs_hz / 1024.0);
  CHECK(psd.frequency_hz.front() == 0.0);
  CHECK_THAT(psd.frequency_hz.back(), WithinRel(500.0, 1e-15));
  CHECK(psd.segment_count == 1 + (10000 - 1024) / 512);
  CHECK(psd.segment_length == 1024);
  CHECK(psd.sample_rate_hz == fs_hz);
  for (const double p : psd.density) CHECK(p >= 0.0);

  const Psd odd = WelchPsd(999).Compute(MixedSignal(5000, fs_hz), fs_hz);
  CHECK(odd.density.size() == 500);
  CHECK(odd.segment_count == 1 + (5000 - 999) / 499);
}

TEST_CASE("Parseval: the Welch PSD integrates to the variance", "[analysis][welch]") {
  const double fs_hz = 1000.0;
  const std::vector<double> x = MixedSignal(1 << 16, fs_hz);
  const double variance = test::Variance(x);
  // segments span several periods of the 3.7 Hz tone (at 512 samples its windowed power
  // no longer averages out: the hop is almost a whole period)
  const auto segment = GENERATE(as<std::size_t>{}, 1000, 1024, 2047, 4096);
  const Psd psd = WelchPsd(segment).Compute(x, fs_hz);
  CHECK_THAT(IntegratedPower(psd), WithinRel(variance, 0.01));
  CHECK_THAT(BandRms(psd, 0.0, fs_hz / 2.0), WithinRel(std::sqrt(variance), 0.005));
}

TEST_CASE("one segment: the scaling is exactly the windowed power", "[analysis][welch]") {
  const double fs_hz = 250.0;
  const auto n = GENERATE(as<std::size_t>{}, 256, 255);
  const std::vector<double> x = MixedSignal(n, fs_hz);
  double mean = 0.0;
  for (const double v : x) mean += v;
  mean /= static_cast<double>(n);
  double windowed = 0.0;
  double window_power = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double w = 0.5 * (1.0 - std::cos(2.0 * std::numbers::pi * static_cast<double>(i) / static_cast<double>(n)));
    windowed += (x[i] - mean) * (x[i] - mean) * w * w;
    window_power += w * w;
  }
  const Psd psd = WelchPsd(n).Compute(x, fs_hz);
  CHECK(psd.segment_count == 1);
  CHECK_THAT(IntegratedPower(psd), WithinRel(windowed / window_power, 1e-12));
  CHECK_THAT(std::pow(BandRms(psd, 0.0, fs_hz / 2.0), 2), WithinRel(windowed / window_power, 1e-12));
}

TEST_CASE("an 8 Hz sine lands in the 4–12 Hz band", "[analysis][welch]") {
  const double fs_hz = 1000.0;
  const std::vector<double> x = test::Sine(1.0, 8.0, fs_hz, 60.0, 0.4);
  const Psd psd = WelchPsd(4096).Compute(x, fs_hz);
  const double in_band = BandRms(psd, 4.0, 12.0);
  CHECK_THAT(in_band, WithinRel(1.0 / std::numbers::sqrt2, 0.01));
  CHECK(BandRms(psd, 15.0, 50.0) < 0.01 * in_band);
  CHECK(BandRms(psd, 1.0, 2.0) < 0.01 * in_band);
  CHECK_THAT(BandReductionPercent(psd, psd, 4.0, 12.0), WithinAbs(0.0, 1e-12));
}

TEST_CASE("BandRms counts partial bins pro rata and folds DC and Nyquist", "[analysis][welch]") {
  // a white spectrum as Welch reports it: DC and Nyquist bins at half level
  Psd psd;
  psd.df_hz = 1.0;
  psd.sample_rate_hz = 20.0;
  psd.segment_length = 20;
  for (int k = 0; k <= 10; ++k) {
    psd.frequency_hz.push_back(k);
    psd.density.push_back(k == 0 || k == 10 ? 0.5 : 1.0);
  }
  CHECK_THAT(std::pow(BandRms(psd, 0.0, 10.0), 2), WithinRel(10.0, 1e-14));
  CHECK_THAT(std::pow(BandRms(psd, 2.25, 4.75), 2), WithinRel(2.5, 1e-14));
  CHECK_THAT(std::pow(BandRms(psd, 0.0, 0.25), 2), WithinRel(0.25, 1e-14));
  CHECK_THAT(std::pow(BandRms(psd, 9.9, 50.0), 2), WithinRel(0.1, 1e-12));
  CHECK_THROWS_AS(BandRms(psd, 5.0, 5.0), std::invalid_argument);
  CHECK_THROWS_AS(BandRms(psd, -1.0, 5.0), std::invalid_argument);
  CHECK_THROWS_AS(BandRms(Psd{}, 0.0, 5.0), std::invalid_argument);

  Psd half = psd;
  for (double& p : half.density) p *= 0.25;
  CHECK_THAT(BandReductionPercent(half, psd, 1.0, 8.0), WithinRel(50.0, 1e-12));
}

TEST_CASE("WelchPsd rejects bad arguments", "[analysis][welch]") {
  CHECK_THROWS_AS(WelchPsd(1), std::invalid_argument);
  const WelchPsd welch(256);
  CHECK_THROWS_AS(welch.Compute(std::vector<double>(255, 1.0), 1000.0), std::invalid_argument);
  CHECK_THROWS_AS(welch.Compute(std::vector<double>(512, 1.0), 0.0), std::invalid_argument);
}

TEST_CASE("Welch PSD is bitwise deterministic, movable and shareable across threads", "[analysis][welch]") {
  const double fs_hz = 1000.0;
  const std::vector<double> x = MixedSignal(20000, fs_hz);
  WelchPsd welch(1024);
  const Psd first = welch.Compute(x, fs_hz);
  CHECK(welch.Compute(x, fs_hz).density == first.density);
  CHECK(WelchPsd(1024).Compute(x, fs_hz).density == first.density);

  WelchPsd moved(std::move(welch));
  CHECK(moved.Compute(x, fs_hz).density == first.density);
  WelchPsd assigned(16);
  assigned = std::move(moved);
  CHECK(assigned.segment_length() == 1024);
  CHECK(assigned.Compute(x, fs_hz).density == first.density);

  // concurrent planning and concurrent execution of one shared plan
  std::vector<Psd> own(4);
  std::vector<Psd> shared(4);
  std::vector<std::thread> threads;
  for (std::size_t t = 0; t < 4; ++t) {
    threads.emplace_back([&, t] {
      own[t] = WelchPsd(1024).Compute(x, fs_hz);
      shared[t] = assigned.Compute(x, fs_hz);
    });
  }
  for (std::thread& thread : threads) thread.join();
  for (std::size_t t = 0; t < 4; ++t) {
    CHECK(own[t].density == first.density);
    CHECK(shared[t].density == first.density);
  }
}

}  // namespace
}  // namespace seatbench::analysis
