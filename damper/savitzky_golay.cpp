#include "damper/savitzky_golay.hpp"

#include <Eigen/QR>
#include <cmath>
#include <complex>
#include <numbers>
#include <sstream>
#include <stdexcept>

namespace seatbench::damper {

int SavitzkyGolayOptions::ResolveWindow(double dt_s) const {
  // the acceleration needs at least a quadratic
  if (!(order >= 2 && order <= 10)) {
    throw std::invalid_argument("savitzky_golay: order " + std::to_string(order) +
                                " is outside [2, 10]");
  }
  int w = window;
  if (w == 0) {
    if (!(auto_window_s > 0.0 && dt_s > 0.0)) {
      throw std::invalid_argument("savitzky_golay: auto window needs auto_window_s > 0 and dt > 0");
    }
    // in double: densely sampled data would overflow an int
    const double half = std::round(auto_window_s / dt_s / 2.0);
    constexpr int kMaxHalf = (kMaxWindow - 1) / 2;  // kMaxWindow is odd
    if (!(half <= kMaxHalf)) {
      std::ostringstream out;
      out << "savitzky_golay: the auto window of " << auto_window_s << " s at a sample step of "
          << dt_s << " s is " << 2.0 * half + 1.0 << " samples, more than " << kMaxWindow
          << "; give the window in samples";
      throw std::invalid_argument(out.str());
    }
    const int minimum = order + 2 + (order % 2 == 0 ? 1 : 0);
    w = std::max(2 * static_cast<int>(half) + 1, minimum);
  }
  if (w % 2 == 0 || w < order + 2 || w > kMaxWindow) {
    std::ostringstream out;
    out << "savitzky_golay: window " << w << " must be odd, at least order + 2 = " << order + 2
        << " and at most " << kMaxWindow;
    throw std::invalid_argument(out.str());
  }
  return w;
}

Eigen::VectorXd SavitzkyGolayWeights(int window, int order, int derivative, double dt_s) {
  if (window % 2 == 0 || window < order + 1 || derivative < 0 || derivative > order) {
    throw std::invalid_argument("savitzky_golay: needs an odd window > order >= derivative");
  }
  const int m = (window - 1) / 2;
  // offsets scaled to [−1, 1] keep the Vandermonde matrix well conditioned
  Eigen::MatrixXd a(window, order + 1);
  for (int k = 0; k < window; ++k) {
    const double u = m == 0 ? 0.0 : static_cast<double>(k - m) / m;
    double power = 1.0;
    for (int j = 0; j <= order; ++j) {
      a(k, j) = power;
      power *= u;
    }
  }
  // least-squares polynomial coefficients are P·x with P = pinv(a); row `derivative`
  const Eigen::MatrixXd p = a.householderQr().solve(Eigen::MatrixXd::Identity(window, window));
  double factorial = 1.0;
  for (int j = 2; j <= derivative; ++j) factorial *= j;
  const double scale = factorial / std::pow(std::max(m, 1) * dt_s, derivative);
  return scale * p.row(derivative).transpose();
}

double SavitzkyGolayAccurateBandHz(const Eigen::VectorXd& weights, int derivative, double dt_s,
                                   double tolerance) {
  const double nyquist = 0.5 / dt_s;
  const int steps = 4000;
  const auto m = static_cast<double>(weights.size() - 1) / 2.0;
  double last_good = 0.0;
  for (int s = 1; s <= steps; ++s) {
    const double f = nyquist * s / steps;
    const double omega = 2.0 * std::numbers::pi * f;
    std::complex<double> h = 0.0;
    for (Eigen::Index k = 0; k < weights.size(); ++k) {
      h += weights[k] * std::polar(1.0, omega * (static_cast<double>(k) - m) * dt_s);
    }
    const std::complex<double> ideal = std::pow(std::complex<double>(0.0, omega), derivative);
    if (std::abs(h / ideal - 1.0) > tolerance) break;
    last_good = f;
  }
  return last_good;
}

SmoothedKinematics SavitzkyGolayKinematics(const std::vector<double>& x, double dt_s, int window,
                                           int order) {
  const auto w = static_cast<std::size_t>(window);
  SmoothedKinematics out;
  out.first = (w - 1) / 2;
  if (x.size() < w) return out;
  const Eigen::VectorXd w1 = SavitzkyGolayWeights(window, order, 1, dt_s);
  const Eigen::VectorXd w2 = SavitzkyGolayWeights(window, order, 2, dt_s);
  const std::size_t count = x.size() - w + 1;
  out.xd.resize(count);
  out.xdd.resize(count);
  const Eigen::Map<const Eigen::VectorXd> data(x.data(), static_cast<Eigen::Index>(x.size()));
  for (std::size_t i = 0; i < count; ++i) {
    const auto segment = data.segment(static_cast<Eigen::Index>(i), window);
    out.xd[i] = w1.dot(segment);
    out.xdd[i] = w2.dot(segment);
  }
  return out;
}

}  // namespace seatbench::damper
