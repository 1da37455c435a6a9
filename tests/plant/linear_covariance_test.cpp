// The linear plant's simulated RMS against the Lyapunov covariance (DESIGN.md, Tests).
//
// The plant with a linear dashpot in place of the MR damper, driven by the paper road
// (docs/model.md §7.1: ż0 = −a z0 + b w, w of two-sided intensity q), is a linear system driven
// by white noise. Its stationary covariance P of the augmented state X = [Z; z0] solves
//   A_aug P + P A_augᵀ + G q Gᵀ = 0,
// and each output y = c X has variance c P cᵀ. The RK4 simulation must reproduce it.
#include <Eigen/Dense>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>

#include "plant/quarter_seat_model.hpp"
#include "plant/rk4.hpp"
#include "scenarios/road.hpp"
#include "tests/plant/lyapunov.hpp"

namespace seatbench::plant {
namespace {

using Catch::Matchers::WithinRel;

using lyapunov::KroneckerSum;
using lyapunov::LinearSystem;
using lyapunov::StationaryCovariance;
using Eigen::MatrixXd;
using Eigen::VectorXd;

TEST_CASE("Lyapunov solver: scalar OU road variance", "[plant][covariance]") {
  // the road state alone: P = b² q / (2a) = π q n0² G_q v / f0 (docs/model.md §7.1)
  const QuarterSeatModel model(PlantParams{});
  const scenarios::PaperRoadParams road;
  const LinearSystem s = lyapunov::PlantOnPaperRoad(model, 1000.0, road);
  const MatrixXd k = KroneckerSum(s.a);
  const MatrixXd p = StationaryCovariance(s, k);
  const double sigma = scenarios::PaperRoadStationaryStd(road);
  CHECK_THAT(std::sqrt(p(6, 6)), WithinRel(sigma, 1e-12));
  CHECK_THAT(sigma, WithinRel(9.56e-3, 1e-3));
  // the residual of the Lyapunov equation itself
  CHECK(lyapunov::LyapunovResidual(s, p) <= 1e-12);
}

TEST_CASE("Linear plant RMS matches the Lyapunov covariance", "[plant][covariance][accuracy]") {
  const QuarterSeatModel model(PlantParams{});
  const double c_d = 1000.0;  // linear dashpot in place of the MR damper
  const scenarios::PaperRoadParams road;
  const LinearSystem s = lyapunov::PlantOnPaperRoad(model, c_d, road);
  const MatrixXd k = KroneckerSum(s.a);
  const MatrixXd p = StationaryCovariance(s, k);

  // outputs: z_s, ż_s and z̈_s = row ż_s of A_aug (z0 does not act on the seat directly)
  const VectorXd c_disp = VectorXd::Unit(7, kZs);
  const VectorXd c_vel = VectorXd::Unit(7, kVs);
  const VectorXd c_acc = s.a.row(kVs).transpose();
  const VectorXd outputs[] = {c_disp, c_vel, c_acc};
  const char* names[] = {"seat displacement", "seat velocity", "seat acceleration"};

  // simulation: RK4 at 1e-3 s (h|λ|max ≈ 0.08), road sampled at the same step and interpolated
  // linearly; kSeeds independent roads of kDurationS each, the first kWarmupS discarded (the
  // plant starts at rest, the road stationary). Every step is a sample.
  constexpr double kDt = 1e-3;
  constexpr double kDurationS = 3000.0;
  constexpr double kWarmupS = 20.0;
  constexpr int kSeeds = 8;
  const std::int64_t warmup_steps = std::llround(kWarmupS / kDt);
  double sum_sq[3] = {0.0, 0.0, 0.0};
  std::int64_t count = 0;
  for (int seed = 0; seed < kSeeds; ++seed) {
    const scenarios::RoadProfile z0 =
        scenarios::GeneratePaperRoad(road, kDurationS, kDt, 0x5eed0000u + seed);
    // ceil(T/dt) + 1 samples: z0[k] at t = k dt, k = 0 … T/dt
    REQUIRE(z0.z0_m.size() == static_cast<std::size_t>(std::llround(kDurationS / kDt)) + 1);
    auto derivative = [&](const State& st, double road_m) {
      AppliedForces f;
      f.stroke_force_n = c_d * StrokeRate(st);
      return model.Derivative(st, road_m, f);
    };
    State z = State::Zero();
    for (std::size_t i = 0; i + 1 < z0.z0_m.size(); ++i) {
      if (static_cast<std::int64_t>(i) >= warmup_steps) {
        const State dz = derivative(z, z0.z0_m[i]);
        sum_sq[0] += z[kZs] * z[kZs];
        sum_sq[1] += z[kVs] * z[kVs];
        sum_sq[2] += dz[kVs] * dz[kVs];
        ++count;
      }
      const double za = z0.z0_m[i];
      const double zb = z0.z0_m[i + 1];
      z = Rk4Step<6>(z, kDt, [&](const State& st, double tau) {
        return derivative(st, za + (zb - za) * (tau / kDt));
      });
    }
  }
  const double record_s = static_cast<double>(count) * kDt;

  // Statistical error: for a Gaussian stationary y the sample mean square over a record T has
  // variance ≈ (4/T) ∫₀^∞ R(τ)² dτ, so the RMS has relative standard error
  // √(∫₀^∞ R² dτ / T) / σ², computed below from the same Kronecker system. With 8 × 2980 s it
  // is 0.31 % (z_s), 0.34 % (ż_s) and 0.26 % (z̈_s): the 3 % bound is ~9 standard errors
  // (measured ratios 1.0048, 1.0025, 1.0004). The RK4 error at h|λ| ≤ 0.08 and the linear
  // interpolation of the road between 1 ms samples are far below 0.1 %.
  for (int o = 0; o < 3; ++o) {
    const double var = outputs[o].dot(p * outputs[o]);
    const double theory = std::sqrt(var);
    const double sim = std::sqrt(sum_sq[o] / static_cast<double>(count));
    const double std_err = lyapunov::RmsRelativeStandardError(outputs[o], p, k, record_s);
    INFO(names[o] << ": simulated RMS " << sim << ", Lyapunov " << theory << ", ratio "
                  << sim / theory << ", expected statistical error " << 100.0 * std_err << " %");
    CHECK(std_err < 0.005);
    CHECK_THAT(sim, WithinRel(theory, 0.03));
  }
}

}  // namespace
}  // namespace seatbench::plant
