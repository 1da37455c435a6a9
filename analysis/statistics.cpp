#include "analysis/statistics.hpp"

#include <array>
#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string_view>

#include "analysis/biquad.hpp"

namespace seatbench::analysis {
namespace {

void RequireNonEmpty(std::span<const double> x, std::string_view who) {
  if (x.empty()) throw std::invalid_argument(std::string(who) + ": empty signal");
}

void RequirePositiveRate(double sample_rate_hz, std::string_view who) {
  if (!(sample_rate_hz > 0.0)) {
    std::ostringstream msg;
    msg << who << ": sample_rate_hz = " << sample_rate_hz << " must be > 0";
    throw std::invalid_argument(msg.str());
  }
}

}  // namespace

SignalStats ComputeStats(std::span<const double> x) {
  RequireNonEmpty(x, "ComputeStats");
  SignalStats s{x.front(), x.front(), 0.0, 0.0};
  double sum_abs = 0.0;
  double sum_sq = 0.0;
  for (const double v : x) {
    if (v > s.max) s.max = v;
    if (v < s.min) s.min = v;
    sum_abs += std::abs(v);
    sum_sq += v * v;
  }
  const double n = static_cast<double>(x.size());
  s.mean_abs = sum_abs / n;
  s.rms = std::sqrt(sum_sq / n);
  return s;
}

double Rms(std::span<const double> x) {
  RequireNonEmpty(x, "Rms");
  double sum_sq = 0.0;
  for (const double v : x) sum_sq += v * v;
  return std::sqrt(sum_sq / static_cast<double>(x.size()));
}

double ReductionPercent(double value, double reference) {
  if (reference == 0.0) return 0.0;
  return 100.0 * (reference - value) / reference;
}

std::span<const double> SettledTail(std::span<const double> x, double sample_rate_hz, double settle_s) {
  RequirePositiveRate(sample_rate_hz, "SettledTail");
  if (!(settle_s >= 0.0)) {
    std::ostringstream msg;
    msg << "SettledTail: settle_s = " << settle_s << " must be >= 0";
    throw std::invalid_argument(msg.str());
  }
  const double first = std::ceil(settle_s * sample_rate_hz - 1e-6);
  if (first >= static_cast<double>(x.size())) {
    std::ostringstream msg;
    msg << "SettledTail: settle_s = " << settle_s << " leaves no sample of a " << x.size() << "-sample signal at "
        << sample_rate_hz << " Hz";
    throw std::invalid_argument(msg.str());
  }
  return x.subspan(static_cast<std::size_t>(first));
}

double ChatteringIndex(std::span<const double> force, double sample_rate_hz, double cutoff_hz) {
  RequireNonEmpty(force, "ChatteringIndex");
  RequirePositiveRate(sample_rate_hz, "ChatteringIndex");
  if (!(cutoff_hz > 0.0) || !(cutoff_hz < 0.5 * sample_rate_hz)) {
    std::ostringstream msg;
    msg << "ChatteringIndex: cutoff_hz = " << cutoff_hz << " must lie in (0, " << 0.5 * sample_rate_hz << ")";
    throw std::invalid_argument(msg.str());
  }
  const double w_c = 2.0 * std::numbers::pi * cutoff_hz;
  const AnalogBiquad high_pass{1.0, 0.0, 0.0, 1.0, std::numbers::sqrt2 * w_c, w_c * w_c};
  const std::array<Biquad, 1> sections{BilinearTransform(high_pass, sample_rate_hz, cutoff_hz)};
  return Rms(FilterCascade(sections, force));
}

double SignChangesPerSecond(std::span<const double> x, double sample_rate_hz) {
  RequireNonEmpty(x, "SignChangesPerSecond");
  RequirePositiveRate(sample_rate_hz, "SignChangesPerSecond");
  std::size_t changes = 0;
  int last_sign = 0;
  for (const double v : x) {
    const int sign = (v > 0.0) - (v < 0.0);
    if (sign == 0) continue;
    if (last_sign != 0 && sign != last_sign) ++changes;
    last_sign = sign;
  }
  return static_cast<double>(changes) * sample_rate_hz / static_cast<double>(x.size());
}

}  // namespace seatbench::analysis
