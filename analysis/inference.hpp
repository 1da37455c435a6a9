#pragma once
// Inference over repeated runs: Student-t confidence intervals of a mean, the paired
// t-test, and Holm's step-down correction for a family of tests. Used to compare
// controllers over the same held-out road seeds.
#include <span>
#include <vector>

namespace seatbench::analysis {

/// Regularised incomplete beta function I_x(a, b) for a, b > 0, 0 ≤ x ≤ 1 (Lentz's
/// continued fraction, relative accuracy ~1e-14). Throws std::invalid_argument outside.
double RegularizedIncompleteBeta(double a, double b, double x);

/// P(T ≤ t) for Student's t with `dof` > 0 degrees of freedom.
double StudentTCdf(double t, double dof);

/// The t with P(T ≤ t) = p, 0 < p < 1 (bisection on StudentTCdf to 1e-12 relative).
double StudentTQuantile(double p, double dof);

/// Mean of a sample with its two-sided confidence interval mean ± t_{(1+level)/2, n−1}·s/√n.
/// With one value the interval is [mean, mean] and `half_width` is NaN (unknown spread).
struct MeanInterval {
  double mean;
  double half_width;  // NaN when n < 2
  double lower;
  double upper;
  int n;
};
/// Throws std::invalid_argument on an empty sample or a level outside (0, 1).
MeanInterval MeanConfidenceInterval(std::span<const double> x, double level = 0.95);

/// Two-sided paired t-test of mean(a − b) = 0 over n ≥ 2 pairs. When every difference is
/// equal the statistic is ±inf (p = 0) for a non-zero difference and 0 (p = 1) for none.
struct PairedTest {
  double mean_difference;  // mean of a − b
  double t;
  double dof;
  double p_value;
};
/// Throws std::invalid_argument when the sizes differ or n < 2.
PairedTest PairedTTest(std::span<const double> a, std::span<const double> b);

/// Holm (1979) step-down adjusted p-values, in the input order: sort ascending, multiply
/// the i-th smallest (0-based) by m − i, make the sequence non-decreasing, cap at 1.
/// Rejecting where adjusted p ≤ α controls the family-wise error rate at α.
std::vector<double> HolmAdjust(std::span<const double> p_values);

/// The p-quantile (0 ≤ p ≤ 1) by linear interpolation between order statistics at
/// (n − 1)·p (Hyndman & Fan type 7, R's default). Throws std::invalid_argument on an empty
/// sample or p outside [0, 1].
double Quantile(std::vector<double> x, double p);

}  // namespace seatbench::analysis
