#pragma once
// Savitzky–Golay smoothing differentiator (Savitzky & Golay 1964) for uniformly sampled rig
// data: a polynomial of degree `order` is least-squares fitted to each window of `window`
// samples (odd) and its value and derivatives are taken at the window centre. The result is
// a fixed FIR filter per derivative, so a window of 2m+1 samples leaves the first and last m
// samples without an estimate; callers drop them.
#include <Eigen/Core>
#include <cstddef>
#include <vector>

namespace seatbench::damper {

struct SavitzkyGolayOptions {
  int window = 0;               // samples, odd; 0: the odd count nearest auto_window_s
  int order = 4;                // polynomial degree
  double auto_window_s = 0.02;  // window length in time when window = 0

  // the longest window, 20 ms at 100 kHz (the weights' least-squares solve grows with the
  // square of the window: 0.2 s at 2001 samples, 4 s and 800 MB at 10001)
  static constexpr int kMaxWindow = 2001;

  // the window actually used at sample spacing dt_s (throws on an unusable setting)
  int ResolveWindow(double dt_s) const;
};

// FIR weights w_k, k = 0..window−1, with d^derivative x/dt^derivative at the centre sample
// c ≈ Σ w_k x[c − m + k], m = (window − 1)/2
Eigen::VectorXd SavitzkyGolayWeights(int window, int order, int derivative, double dt_s);

// the highest frequency below which the filter's gain stays within `tolerance` (relative)
// of the ideal differentiator (iω)^derivative; the reported "accurate band" of a setting
double SavitzkyGolayAccurateBandHz(const Eigen::VectorXd& weights, int derivative, double dt_s,
                                   double tolerance = 0.01);

// the first two derivatives of a uniformly sampled x at its samples m..n−m−1
struct SmoothedKinematics {
  std::vector<double> xd, xdd;
  std::size_t first = 0;  // index in the input of the first returned sample
};
SmoothedKinematics SavitzkyGolayKinematics(const std::vector<double>& x, double dt_s, int window,
                                           int order);

}  // namespace seatbench::damper
