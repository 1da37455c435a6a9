#pragma once
// Welch power spectral density (docs/model.md §8): Hann window, 50 % overlap, one-sided
// density in unit²/Hz, FFTW with FFTW_ESTIMATE (bitwise deterministic), and band RMS.
#include <cstddef>
#include <memory>
#include <span>
#include <vector>

namespace seatbench::analysis {

/// One-sided power spectral density. Bin k is at frequency_hz[k] = k·fs/L for
/// k = 0…⌊L/2⌋, L the segment length; density is in unit²/Hz with the DC bin and,
/// for even L, the Nyquist bin not doubled, so Σ density·df equals the mean
/// window-weighted power of the (mean-removed) segments.
struct Psd {
  std::vector<double> frequency_hz;
  std::vector<double> density;
  double df_hz = 0.0;
  double sample_rate_hz = 0.0;
  std::size_t segment_length = 0;  // L, samples
  std::size_t segment_count = 0;   // number of averaged segments
};

/// Welch's averaged periodogram with a fixed segment length L (any L ≥ 2, not only
/// powers of two). Each segment has its own mean removed (constant detrend), is
/// multiplied by the periodic Hann window w[n] = ½(1 − cos(2πn/L)) and transformed;
/// segments advance by ⌊L/2⌋ samples (50 % overlap) and trailing samples that do not
/// fill a whole segment are dropped. Scaling: P[k] = c_k·|X_k|²/(fs·Σw²) averaged over
/// the segments, c_k = 2 except at DC and Nyquist, so ∫P df ≈ variance (Parseval).
/// The removed segment mean (the plain mean, as scipy's detrend="constant") is the
/// segment's own sample mean, which for a zero-mean signal is not exactly zero; its
/// trace lands in bins 0 and 1 only (Hann's main lobe), so those two bins are not
/// meaningful as spectral estimates.
///
/// The FFTW r2c plan is created once (FFTW_ESTIMATE | FFTW_UNALIGNED) under a
/// process-wide mutex, as are its destruction; Compute uses call-local buffers with
/// fftw_execute_dft_r2c, so one instance may be shared across threads.
/// Non-copyable; a moved-from instance may only be destroyed or assigned to.
class WelchPsd {
 public:
  /// Plans an r2c transform of `segment_length` samples.
  /// Throws std::invalid_argument if segment_length < 2.
  explicit WelchPsd(std::size_t segment_length);
  ~WelchPsd();
  WelchPsd(const WelchPsd&) = delete;
  WelchPsd& operator=(const WelchPsd&) = delete;
  WelchPsd(WelchPsd&& other) noexcept;
  WelchPsd& operator=(WelchPsd&& other) noexcept;

  /// The segment length L in samples.
  std::size_t segment_length() const;

  /// PSD of x sampled at sample_rate_hz. Throws std::invalid_argument if fs ≤ 0 or x
  /// is shorter than one segment (the frequency resolution is never changed silently:
  /// pick a shorter segment for a short signal).
  Psd Compute(std::span<const double> x, double sample_rate_hz) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// RMS in the band [f_lo_hz, f_hi_hz]: √(∫ density df) over the band. Bin k stands for
/// the rectangle [f_k − df/2, f_k + df/2] and contributes density·(length of its
/// overlap with the band), so partial bins at the band edges count pro rata. The DC
/// bin and, for an even segment length, the Nyquist bin are their own mirror images:
/// they stand for the half-width rectangles [0, df/2] and [fs/2 − df/2, fs/2] at twice
/// their density, so BandRms(psd, 0, fs/2)² equals Σ density·df exactly.
/// Throws std::invalid_argument unless 0 ≤ f_lo_hz < f_hi_hz, df_hz > 0 and the
/// frequency and density vectors have the same non-zero size.
double BandRms(const Psd& psd, double f_lo_hz, double f_hi_hz);

/// ReductionPercent of the band RMS of `psd` against that of `reference` in the band.
double BandReductionPercent(const Psd& psd, const Psd& reference, double f_lo_hz, double f_hi_hz);

}  // namespace seatbench::analysis
