#pragma once
// tanh for the damper models' hot path (the plant evaluates it four times per RK4 step, the
// exact inverse up to some thirty times per control cycle): tanh |y| = (1 − e)/(1 + e) with
// e = exp(−2|y|). glibc's tanh goes through expm1; one exp and one division take about 60 %
// of its time (measured in a dependent chain and in a throughput loop; an inline Taylor or
// Estrin exp was slower than glibc's table-driven exp). The absolute error is below 3e-16
// everywhere (the relative error grows as 1e-16/|y| towards 0, where tanh is multiplied by a
// yield force of at most a few kN, so a force moves by < 1e-12 N); odd; NaN in, NaN out.
#include <cmath>

namespace seatbench::damper {

inline double Tanh(double y) noexcept {
  const double a = std::abs(y);
  // 1 − tanh(a) < 2^-54 beyond a = 19: the result rounds to ±1
  if (a > 19.0) return std::copysign(1.0, y);
  const double e = std::exp(-2.0 * a);
  return std::copysign((1.0 - e) / (1.0 + e), y);
}

}  // namespace seatbench::damper
