#pragma once
// Classical fixed-step fourth-order Runge–Kutta.
#include <Eigen/Core>

namespace seatbench::plant {

// one RK4 step of dx/dt = f(x, tau) over [0, h], where tau in {0, h/2, h} is the
// time since the step start (the road input is interpolated from it)
template <int N, class F>
Eigen::Matrix<double, N, 1> Rk4Step(const Eigen::Matrix<double, N, 1>& x, double h, F&& f) {
  const Eigen::Matrix<double, N, 1> k1 = f(x, 0.0);
  const Eigen::Matrix<double, N, 1> k2 = f(x + 0.5 * h * k1, 0.5 * h);
  const Eigen::Matrix<double, N, 1> k3 = f(x + 0.5 * h * k2, 0.5 * h);
  const Eigen::Matrix<double, N, 1> k4 = f(x + h * k3, h);
  return x + (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
}

}  // namespace seatbench::plant
