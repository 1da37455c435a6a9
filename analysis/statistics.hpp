#pragma once
// Time-domain statistics of logged signals (docs/model.md §8): Max, Min, Mean (of |x|), RMS,
// reductions against a reference run, settling cut-off and chattering measures.
#include <span>

namespace seatbench::analysis {

/// Summary of one signal. `mean_abs` is the mean of |x|: the paper's "Mean" column
/// (its Table 4 Mean/RMS ratios are ≈ √(2/π), docs/model.md §8). Same unit as the signal.
struct SignalStats {
  double max;
  double min;
  double mean_abs;
  double rms;
};

/// Max, min, mean of |x| and RMS of x. Throws std::invalid_argument on an empty span.
SignalStats ComputeStats(std::span<const double> x);

/// Root mean square √(Σx²/N). Throws std::invalid_argument on an empty span.
double Rms(std::span<const double> x);

/// 100·(reference − value)/reference: positive when value is below the reference
/// (e.g. RMS reduction against passive, Tables 3–5). Returns 0 when reference == 0.
double ReductionPercent(double value, double reference);

/// The samples at t = i/fs ≥ settle_s (a tolerance of 1e-6 sample absorbs rounding of
/// settle_s·fs). Throws std::invalid_argument if fs ≤ 0, settle_s < 0 or nothing is left.
std::span<const double> SettledTail(std::span<const double> x, double sample_rate_hz, double settle_s);

/// Chattering index: RMS of the part of `force` above `cutoff_hz`. The high-pass is a
/// 2nd-order Butterworth (Q = 1/√2), bilinear-transformed with pre-warping at the
/// cutoff, run forward once (causal) from the steady state of a constant input equal
/// to force[0], so a force offset adds nothing. Same unit as `force`.
/// Throws std::invalid_argument on an empty span or unless 0 < cutoff_hz < fs/2.
double ChatteringIndex(std::span<const double> force, double sample_rate_hz, double cutoff_hz = 50.0);

/// Number of sign changes between consecutive non-zero samples (exact zeros are
/// skipped), divided by the duration N/fs. A sine of frequency f gives 2f.
/// Throws std::invalid_argument on an empty span or fs ≤ 0.
double SignChangesPerSecond(std::span<const double> x, double sample_rate_hz);

}  // namespace seatbench::analysis
