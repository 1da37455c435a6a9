#include "plant/rk4.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <complex>
#include <numbers>
#include <unsupported/Eigen/MatrixFunctions>

#include "plant/quarter_seat_model.hpp"

namespace seatbench::plant {
namespace {

using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;

// RK4 stability limit on the negative real axis: the real root of
// 1 + x + x²/2 + x³/6 + x⁴/24 = −1, x = −2.785293563405282
constexpr double kRk4RealLimit = 2.785293563405282;
// on the imaginary axis |R(iy)|² = 1 − y⁶/72 + y⁸/576 ≤ 1 for y² ≤ 8
const double kRk4ImagLimit = 2.0 * std::sqrt(2.0);

// error at t_end of n RK4 steps on ẋ = a x from x0, against the matrix exponential
template <int N>
double Rk4Error(const Eigen::Matrix<double, N, N>& a, const Eigen::Matrix<double, N, 1>& x0,
                double t_end, int n) {
  const double h = t_end / n;
  Eigen::Matrix<double, N, 1> x = x0;
  for (int k = 0; k < n; ++k) {
    x = Rk4Step<N>(x, h, [&](const Eigen::Matrix<double, N, 1>& s, double) { return a * s; });
  }
  const Eigen::Matrix<double, N, N> phi = (a * t_end).exp();
  return (x - phi * x0).norm();
}

TEST_CASE("Rk4Step integrates a cubic in time exactly", "[plant][rk4]") {
  // ẋ = 4τ³ over one step: RK4 reduces to Simpson's rule, exact for cubics
  const Eigen::Matrix<double, 1, 1> x0(2.0);
  for (const double h : {0.1, 0.5, 2.0}) {
    const auto x = Rk4Step<1>(x0, h, [](const Eigen::Matrix<double, 1, 1>&, double tau) {
      return Eigen::Matrix<double, 1, 1>(4.0 * tau * tau * tau);
    });
    CHECK_THAT(x[0], WithinRel(2.0 + std::pow(h, 4), 1e-14));
  }
}

TEST_CASE("Rk4Step on dx/dt = lambda x is the degree-4 Taylor polynomial of exp(h lambda)", "[plant][rk4]") {
  const Eigen::Matrix<double, 1, 1> x0(1.0);
  for (const double hl : {-2.0, -0.3, 0.1, 1.0}) {
    const auto x = Rk4Step<1>(x0, 1.0, [hl](const Eigen::Matrix<double, 1, 1>& s, double) {
      return Eigen::Matrix<double, 1, 1>(hl * s[0]);
    });
    CHECK_THAT(x[0], WithinRel(1.0 + hl + hl * hl / 2 + hl * hl * hl / 6 + hl * hl * hl * hl / 24,
                               1e-14));
  }
}

TEST_CASE("RK4 is fourth order: halving the step cuts the error ~16x", "[plant][rk4]") {
  SECTION("harmonic oscillator") {
    Eigen::Matrix2d a;
    a << 0.0, 1.0, -4.0 * std::numbers::pi * std::numbers::pi, -0.5;  // 1 Hz, lightly damped
    const Eigen::Vector2d x0(1.0, 0.0);
    const double e1 = Rk4Error<2>(a, x0, 2.0, 100);
    const double e2 = Rk4Error<2>(a, x0, 2.0, 200);
    const double e3 = Rk4Error<2>(a, x0, 2.0, 400);
    INFO("errors " << e1 << ", " << e2 << ", " << e3);
    CHECK_THAT(e1 / e2, WithinRel(16.0, 0.05));
    CHECK_THAT(e2 / e3, WithinRel(16.0, 0.05));
  }
  SECTION("the plant with a linear dashpot, free response from a seat offset") {
    const QuarterSeatModel model(PlantParams{});
    const Eigen::Matrix<double, 6, 6> a = model.ALinearDamper(0.0, 1000.0);
    State x0 = State::Zero();
    x0[kZs] = 0.01;
    x0[kVv] = -0.1;
    // steps from 4e-3 s (h|λ|max ≈ 0.3) down to 1e-3 s
    const double e1 = Rk4Error<6>(a, x0, 1.0, 250);
    const double e2 = Rk4Error<6>(a, x0, 1.0, 500);
    const double e3 = Rk4Error<6>(a, x0, 1.0, 1000);
    INFO("errors " << e1 << ", " << e2 << ", " << e3);
    CHECK_THAT(e1 / e2, WithinRel(16.0, 0.1));
    CHECK_THAT(e2 / e3, WithinRel(16.0, 0.1));
  }
}

TEST_CASE("MaxStableRk4Step matches the RK4 stability limits", "[plant][rk4]") {
  SECTION("real eigenvalue lambda = -1") {
    Eigen::Matrix<double, 6, 6> a = Eigen::Matrix<double, 6, 6>::Zero();
    a(0, 0) = -1.0;
    CHECK_THAT(MaxStableRk4Step(a), WithinRel(kRk4RealLimit, 1e-6));
    a(0, 0) = -250.0;
    CHECK_THAT(MaxStableRk4Step(a), WithinRel(kRk4RealLimit / 250.0, 1e-6));
  }
  SECTION("purely imaginary pair +-i omega") {
    for (const double omega : {1.0, 73.8}) {
      Eigen::Matrix<double, 6, 6> a = Eigen::Matrix<double, 6, 6>::Zero();
      a(2, 3) = omega;
      a(3, 2) = -omega;
      CHECK_THAT(MaxStableRk4Step(a), WithinRel(kRk4ImagLimit / omega, 1e-6));
    }
  }
  SECTION("the limit separates growth from decay on the plant") {
    const QuarterSeatModel model(PlantParams{});
    const Eigen::Matrix<double, 6, 6> a = model.ALinearDamper(10236.7, 19000.0);
    const double h = MaxStableRk4Step(a);
    // the amplification matrix of one RK4 step is the degree-4 Taylor polynomial of e^{hA}
    auto spectral_radius = [&](double step) {
      const Eigen::Matrix<double, 6, 6> m = step * a;
      const Eigen::Matrix<double, 6, 6> r = Eigen::Matrix<double, 6, 6>::Identity() + m +
                                            m * m / 2 + m * m * m / 6 + m * m * m * m / 24;
      return r.eigenvalues().cwiseAbs().maxCoeff();
    };
    CHECK(spectral_radius(0.99 * h) <= 1.0);
    CHECK(spectral_radius(1.01 * h) > 1.0);
  }
  SECTION("no dynamics: unbounded step") {
    CHECK(std::isinf(MaxStableRk4Step(Eigen::Matrix<double, 6, 6>::Zero())));
  }
}

}  // namespace
}  // namespace seatbench::plant
