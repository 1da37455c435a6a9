// The linear plant's simulated RMS against the Lyapunov covariance (DESIGN.md, Tests).
//
// The plant with a linear dashpot in place of the MR damper, driven by the paper road
// (SPEC §7.1: ż0 = −a z0 + b w, w of two-sided intensity q), is a linear system driven
// by white noise. Its stationary covariance P of the augmented state X = [Z; z0] solves
//   A_aug P + P A_augᵀ + G q Gᵀ = 0,
// and each output y = c X has variance c P cᵀ. The RK4 simulation must reproduce it.
#include <Eigen/Dense>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <numbers>

#include "plant/quarter_seat_model.hpp"
#include "plant/rk4.hpp"
#include "scenarios/road.hpp"

namespace seatbench::plant {
namespace {

using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;

constexpr int kN = 7;  // [Z; z0]
using AugMatrix = Eigen::Matrix<double, kN, kN>;
using AugVector = Eigen::Matrix<double, kN, 1>;
using KronMatrix = Eigen::Matrix<double, kN * kN, kN * kN>;

// Kronecker sum I⊗A + A⊗I acting on column-major vec(P): vec(A P + P Aᵀ) = K vec(P)
KronMatrix KroneckerSum(const AugMatrix& a) {
  KronMatrix k = KronMatrix::Zero();
  for (int i = 0; i < kN; ++i) {
    for (int j = 0; j < kN; ++j) {
      for (int m = 0; m < kN; ++m) {
        k(i + kN * j, m + kN * j) += a(i, m);  // (A P)(i, j) = Σ_m A(i, m) P(m, j)
        k(i + kN * j, i + kN * m) += a(j, m);  // (P Aᵀ)(i, j) = Σ_m P(i, m) A(j, m)
      }
    }
  }
  return k;
}

struct Augmented {
  AugMatrix a;
  AugVector g;
  double q;
};

Augmented AugmentedSystem(const QuarterSeatModel& model, double c_d,
                          const scenarios::PaperRoadParams& road) {
  const double v = road.speed_m_per_s;
  const double a_road = 2.0 * std::numbers::pi * road.n_low_per_m * v;
  const double b_road = 2.0 * std::numbers::pi * road.n0_per_m * std::sqrt(road.gq_n0_m3 * v);
  Augmented s;
  s.a = AugMatrix::Zero();
  s.a.topLeftCorner<6, 6>() = model.ALinearDamper(0.0, c_d);
  s.a.topRightCorner<6, 1>() = model.B().col(1);
  s.a(6, 6) = -a_road;
  s.g = AugVector::Zero();
  s.g[6] = b_road;
  s.q = road.intensity_q;
  return s;
}

// the stationary covariance, from the Kronecker form with a dense LU
AugMatrix StationaryCovariance(const Augmented& s, const KronMatrix& k) {
  const AugMatrix w = s.g * s.q * s.g.transpose();
  const Eigen::Matrix<double, kN * kN, 1> vec_w = Eigen::Map<const Eigen::Matrix<double, kN * kN, 1>>(w.data());
  const Eigen::Matrix<double, kN * kN, 1> vec_p = k.partialPivLu().solve(-vec_w);
  const AugMatrix p = Eigen::Map<const AugMatrix>(vec_p.data());
  return 0.5 * (p + p.transpose());
}

// ∫₀^∞ R(τ)² dτ for y = c X, R(τ) = c e^{Aτ} P cᵀ: with u = P cᵀ,
// R(τ)² = (c⊗c) e^{(A⊕A)τ} (u⊗u), so the integral is −(c⊗c) K⁻¹ (u⊗u)
double SquaredCorrelationIntegral(const AugVector& c, const AugMatrix& p, const KronMatrix& k) {
  const AugVector u = p * c;
  Eigen::Matrix<double, kN * kN, 1> cc, uu;
  for (int i = 0; i < kN; ++i) {
    for (int j = 0; j < kN; ++j) {
      cc[i + kN * j] = c[i] * c[j];
      uu[i + kN * j] = u[i] * u[j];
    }
  }
  return -cc.dot(k.partialPivLu().solve(uu));
}

TEST_CASE("Lyapunov solver: scalar OU road variance", "[plant][covariance]") {
  // the road state alone: P = b² q / (2a) = π q n0² G_q v / f0 (SPEC §7.1)
  const QuarterSeatModel model(PlantParams{});
  const scenarios::PaperRoadParams road;
  const Augmented s = AugmentedSystem(model, 1000.0, road);
  const KronMatrix k = KroneckerSum(s.a);
  const AugMatrix p = StationaryCovariance(s, k);
  const double sigma = scenarios::PaperRoadStationaryStd(road);
  CHECK_THAT(std::sqrt(p(6, 6)), WithinRel(sigma, 1e-12));
  CHECK_THAT(sigma, WithinRel(9.56e-3, 1e-3));
  // the residual of the Lyapunov equation itself
  const AugMatrix res = s.a * p + p * s.a.transpose() + s.g * s.q * s.g.transpose();
  CHECK(res.cwiseAbs().maxCoeff() <= 1e-12 * (s.a.cwiseAbs() * p.cwiseAbs()).maxCoeff());
}

TEST_CASE("Linear plant RMS matches the Lyapunov covariance", "[plant][covariance]") {
  const QuarterSeatModel model(PlantParams{});
  const double c_d = 1000.0;  // linear dashpot in place of the MR damper
  const scenarios::PaperRoadParams road;
  const Augmented s = AugmentedSystem(model, c_d, road);
  const KronMatrix k = KroneckerSum(s.a);
  const AugMatrix p = StationaryCovariance(s, k);

  // outputs: z_s, ż_s and z̈_s = row ż_s of A_aug (z0 does not act on the seat directly)
  AugVector c_disp = AugVector::Zero();
  c_disp[kZs] = 1.0;
  AugVector c_vel = AugVector::Zero();
  c_vel[kVs] = 1.0;
  const AugVector c_acc = s.a.row(kVs).transpose();
  const AugVector outputs[] = {c_disp, c_vel, c_acc};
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
    const double std_err = std::sqrt(SquaredCorrelationIntegral(outputs[o], p, k) / record_s) / var;
    INFO(names[o] << ": simulated RMS " << sim << ", Lyapunov " << theory << ", ratio "
                  << sim / theory << ", expected statistical error " << 100.0 * std_err << " %");
    CHECK(std_err < 0.005);
    CHECK_THAT(sim, WithinRel(theory, 0.03));
  }
}

}  // namespace
}  // namespace seatbench::plant
