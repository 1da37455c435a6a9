#include "analysis/welch_psd.hpp"

#include <fftw3.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <mutex>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include "analysis/statistics.hpp"

namespace seatbench::analysis {
namespace {

// the FFTW planner is not thread-safe: every plan creation and destruction takes this
std::mutex& PlannerMutex() {
  static std::mutex mutex;
  return mutex;
}

}  // namespace

struct WelchPsd::Impl {
  std::size_t n;
  fftw_plan plan = nullptr;
  std::vector<double> window;
  double window_power = 0.0;  // Σ w²

  explicit Impl(std::size_t segment_length) : n(segment_length), window(segment_length) {
    for (std::size_t i = 0; i < n; ++i) {
      window[i] = 0.5 * (1.0 - std::cos(2.0 * std::numbers::pi * static_cast<double>(i) / static_cast<double>(n)));
      window_power += window[i] * window[i];
    }
    // the plan only fixes sizes and strides: Compute executes it on its own buffers
    std::vector<double> in(n);
    std::vector<std::complex<double>> out(n / 2 + 1);
    const std::lock_guard<std::mutex> lock(PlannerMutex());
    plan = fftw_plan_dft_r2c_1d(static_cast<int>(n), in.data(), reinterpret_cast<fftw_complex*>(out.data()),
                                FFTW_ESTIMATE | FFTW_UNALIGNED);
    if (plan == nullptr) throw std::runtime_error("WelchPsd: FFTW could not create a plan");
  }

  ~Impl() {
    const std::lock_guard<std::mutex> lock(PlannerMutex());
    fftw_destroy_plan(plan);
  }

  Impl(const Impl&) = delete;
  Impl& operator=(const Impl&) = delete;
};

WelchPsd::WelchPsd(std::size_t segment_length) {
  if (segment_length < 2 || segment_length > static_cast<std::size_t>(std::numeric_limits<int>::max())) {
    std::ostringstream msg;
    msg << "WelchPsd: segment_length = " << segment_length << " must lie in [2, " << std::numeric_limits<int>::max()
        << "]";
    throw std::invalid_argument(msg.str());
  }
  impl_ = std::make_unique<Impl>(segment_length);
}

WelchPsd::~WelchPsd() = default;
WelchPsd::WelchPsd(WelchPsd&& other) noexcept = default;
WelchPsd& WelchPsd::operator=(WelchPsd&& other) noexcept = default;

std::size_t WelchPsd::segment_length() const { return impl_->n; }

Psd WelchPsd::Compute(std::span<const double> x, double sample_rate_hz) const {
  const std::size_t n = impl_->n;
  if (!(sample_rate_hz > 0.0)) {
    std::ostringstream msg;
    msg << "WelchPsd::Compute: sample_rate_hz = " << sample_rate_hz << " must be > 0";
    throw std::invalid_argument(msg.str());
  }
  if (x.size() < n) {
    std::ostringstream msg;
    msg << "WelchPsd::Compute: the signal has " << x.size() << " samples, fewer than the segment length " << n;
    throw std::invalid_argument(msg.str());
  }
  const std::size_t n_bins = n / 2 + 1;
  const std::size_t hop = n / 2;
  const std::size_t count = 1 + (x.size() - n) / hop;

  std::vector<double> in(n);
  std::vector<std::complex<double>> out(n_bins);
  std::vector<double> power(n_bins, 0.0);
  for (std::size_t seg = 0; seg < count; ++seg) {
    const std::span<const double> part = x.subspan(seg * hop, n);
    double mean = 0.0;
    for (const double v : part) mean += v;
    mean /= static_cast<double>(n);
    for (std::size_t i = 0; i < n; ++i) in[i] = (part[i] - mean) * impl_->window[i];
    fftw_execute_dft_r2c(impl_->plan, in.data(), reinterpret_cast<fftw_complex*>(out.data()));
    for (std::size_t k = 0; k < n_bins; ++k) power[k] += std::norm(out[k]);
  }

  Psd psd;
  psd.sample_rate_hz = sample_rate_hz;
  psd.segment_length = n;
  psd.segment_count = count;
  psd.df_hz = sample_rate_hz / static_cast<double>(n);
  psd.frequency_hz.resize(n_bins);
  psd.density.resize(n_bins);
  const double scale = 1.0 / (sample_rate_hz * impl_->window_power * static_cast<double>(count));
  // bins with a negative-frequency twin carry its power too
  const std::size_t last_doubled = (n % 2 == 0) ? n_bins - 2 : n_bins - 1;
  for (std::size_t k = 0; k < n_bins; ++k) {
    psd.frequency_hz[k] = static_cast<double>(k) * sample_rate_hz / static_cast<double>(n);
    const double twin = (k >= 1 && k <= last_doubled) ? 2.0 : 1.0;
    psd.density[k] = twin * power[k] * scale;
  }
  return psd;
}

double BandRms(const Psd& psd, double f_lo_hz, double f_hi_hz) {
  if (!(f_lo_hz >= 0.0) || !(f_hi_hz > f_lo_hz)) {
    std::ostringstream msg;
    msg << "BandRms: band [" << f_lo_hz << ", " << f_hi_hz << "] Hz needs 0 <= f_lo_hz < f_hi_hz";
    throw std::invalid_argument(msg.str());
  }
  if (!(psd.df_hz > 0.0) || psd.density.empty() || psd.density.size() != psd.frequency_hz.size()) {
    std::ostringstream msg;
    msg << "BandRms: malformed Psd (df_hz = " << psd.df_hz << ", " << psd.frequency_hz.size() << " frequencies, "
        << psd.density.size() << " densities)";
    throw std::invalid_argument(msg.str());
  }
  const std::size_t n_bins = psd.density.size();
  const bool has_nyquist = psd.segment_length != 0 && psd.segment_length % 2 == 0;
  const double half = 0.5 * psd.df_hz;
  double power = 0.0;
  for (std::size_t k = 0; k < n_bins; ++k) {
    const double f = psd.frequency_hz[k];
    double left = f - half;
    double right = f + half;
    double density = psd.density[k];
    if (k == 0) {
      left = f;
      density *= 2.0;
    } else if (has_nyquist && k == n_bins - 1) {
      right = f;
      density *= 2.0;
    }
    const double overlap = std::min(right, f_hi_hz) - std::max(left, f_lo_hz);
    if (overlap > 0.0) power += density * overlap;
  }
  return std::sqrt(power);
}

double BandReductionPercent(const Psd& psd, const Psd& reference, double f_lo_hz, double f_hi_hz) {
  return ReductionPercent(BandRms(psd, f_lo_hz, f_hi_hz), BandRms(reference, f_lo_hz, f_hi_hz));
}

}  // namespace seatbench::analysis
