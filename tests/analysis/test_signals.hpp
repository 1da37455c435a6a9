#pragma once
// deterministic test signals for the analysis tests
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <numbers>
#include <vector>

namespace seatbench::analysis::test {

/// amplitude·sin(2π f t + phase) at t = i/fs for i < round(duration·fs)
inline std::vector<double> Sine(double amplitude, double f_hz, double sample_rate_hz, double duration_s,
                                double phase_rad = 0.0) {
  const auto n = static_cast<std::size_t>(std::llround(duration_s * sample_rate_hz));
  std::vector<double> x(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double t_s = static_cast<double>(i) / sample_rate_hz;
    x[i] = amplitude * std::sin(2.0 * std::numbers::pi * f_hz * t_s + phase_rad);
  }
  return x;
}

/// Knuth's MMIX linear congruential generator mapped to uniform [-1, 1)
class Lcg {
 public:
  explicit Lcg(std::uint64_t seed) : state_(seed) {}

  /// next uniform value in [-1, 1)
  double Next() {
    state_ = state_ * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<double>(state_ >> 11) * 0x1.0p-52 - 1.0;
  }

 private:
  std::uint64_t state_;
};

/// n samples of uniform noise in [-amplitude, amplitude)
inline std::vector<double> Noise(double amplitude, std::size_t n, std::uint64_t seed) {
  Lcg lcg(seed);
  std::vector<double> x(n);
  for (double& v : x) v = amplitude * lcg.Next();
  return x;
}

/// sample variance with the mean removed (divides by N)
inline double Variance(const std::vector<double>& x) {
  double mean = 0.0;
  for (const double v : x) mean += v;
  mean /= static_cast<double>(x.size());
  double sum_sq = 0.0;
  for (const double v : x) sum_sq += (v - mean) * (v - mean);
  return sum_sq / static_cast<double>(x.size());
}

}  // namespace seatbench::analysis::test
