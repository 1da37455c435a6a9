#pragma once
// Stationary covariance of a linear system driven by white noise, for the tests that hold
// a simulation against its closed form (DESIGN.md, Tests). For
//   Ẋ = A X + G w,   w white of two-sided intensity q   (E[w(t) w(t+τ)] = q δ(τ)),
// with A stable, the stationary covariance P solves the Lyapunov equation
//   A P + P Aᵀ + G q Gᵀ = 0,
// solved here in Kronecker form (fine for the few tens of states these tests use), and an
// output y = c X has variance c P cᵀ.
#include <Eigen/Dense>
#include <cmath>
#include <numbers>

#include "analysis/biquad.hpp"
#include "plant/quarter_seat_model.hpp"
#include "scenarios/road.hpp"

namespace seatbench::plant::lyapunov {

// Ẋ = A X + G w, w of two-sided intensity q
struct LinearSystem {
  Eigen::MatrixXd a;
  Eigen::VectorXd g;
  double q = 1.0;
};

// Kronecker sum I⊗A + A⊗I acting on column-major vec(P): vec(A P + P Aᵀ) = K vec(P)
inline Eigen::MatrixXd KroneckerSum(const Eigen::MatrixXd& a) {
  const Eigen::Index n = a.rows();
  Eigen::MatrixXd k = Eigen::MatrixXd::Zero(n * n, n * n);
  for (Eigen::Index i = 0; i < n; ++i) {
    for (Eigen::Index j = 0; j < n; ++j) {
      for (Eigen::Index m = 0; m < n; ++m) {
        k(i + n * j, m + n * j) += a(i, m);  // (A P)(i, j) = Σ_m A(i, m) P(m, j)
        k(i + n * j, i + n * m) += a(j, m);  // (P Aᵀ)(i, j) = Σ_m P(i, m) A(j, m)
      }
    }
  }
  return k;
}

// the stationary covariance from the Kronecker form K = KroneckerSum(s.a), dense LU
inline Eigen::MatrixXd StationaryCovariance(const LinearSystem& s, const Eigen::MatrixXd& k) {
  const Eigen::Index n = s.a.rows();
  const Eigen::MatrixXd w = s.g * s.q * s.g.transpose();
  const Eigen::VectorXd vec_w = Eigen::Map<const Eigen::VectorXd>(w.data(), n * n);
  const Eigen::VectorXd vec_p = k.partialPivLu().solve(-vec_w);
  const Eigen::MatrixXd p = Eigen::Map<const Eigen::MatrixXd>(vec_p.data(), n, n);
  return 0.5 * (p + p.transpose());
}

// |A P + P Aᵀ + G q Gᵀ| at its largest, relative to the size of the terms A P
inline double LyapunovResidual(const LinearSystem& s, const Eigen::MatrixXd& p) {
  const Eigen::MatrixXd res = s.a * p + p * s.a.transpose() + s.g * s.q * s.g.transpose();
  return res.cwiseAbs().maxCoeff() / (s.a.cwiseAbs() * p.cwiseAbs()).maxCoeff();
}

// ∫₀^∞ R(τ)² dτ for y = c X, R(τ) = c e^{Aτ} P cᵀ: with u = P cᵀ,
// R(τ)² = (c⊗c) e^{(A⊕A)τ} (u⊗u), so the integral is −(c⊗c) K⁻¹ (u⊗u)
inline double SquaredCorrelationIntegral(const Eigen::VectorXd& c, const Eigen::MatrixXd& p,
                                         const Eigen::MatrixXd& k) {
  const Eigen::Index n = c.size();
  const Eigen::VectorXd u = p * c;
  Eigen::VectorXd cc(n * n), uu(n * n);
  for (Eigen::Index i = 0; i < n; ++i) {
    for (Eigen::Index j = 0; j < n; ++j) {
      cc[i + n * j] = c[i] * c[j];
      uu[i + n * j] = u[i] * u[j];
    }
  }
  return -cc.dot(k.partialPivLu().solve(uu));
}

// Relative standard error of the RMS of a Gaussian stationary y = c X estimated from a
// record of record_s seconds: the sample mean square has variance ≈ (4/T) ∫₀^∞ R² dτ, so
// the RMS has √(∫₀^∞ R² dτ / T) / σ².
inline double RmsRelativeStandardError(const Eigen::VectorXd& c, const Eigen::MatrixXd& p,
                                       const Eigen::MatrixXd& k, double record_s) {
  const double var = c.dot(p * c);
  return std::sqrt(SquaredCorrelationIntegral(c, p, k) / record_s) / var;
}

// The plant with a linear dashpot c_d in place of the MR damper, driven by the paper road
// (docs/model.md §7.1: ż0 = −a z0 + b w, w of two-sided intensity q): X = [Z; z0], 7 states.
inline LinearSystem PlantOnPaperRoad(const QuarterSeatModel& model, double c_d_n_s_per_m,
                                     const scenarios::PaperRoadParams& road) {
  const double v = road.speed_m_per_s;
  const double a_road = 2.0 * std::numbers::pi * road.n_low_per_m * v;
  const double b_road = 2.0 * std::numbers::pi * road.n0_per_m * std::sqrt(road.gq_n0_m3 * v);
  LinearSystem s;
  s.a = Eigen::MatrixXd::Zero(7, 7);
  s.a.topLeftCorner<6, 6>() = model.ALinearDamper(0.0, c_d_n_s_per_m);
  s.a.topRightCorner<6, 1>() = model.B().col(1);
  s.a(6, 6) = -a_road;
  s.g = Eigen::VectorXd::Zero(7);
  s.g[6] = b_road;
  s.q = road.intensity_q;
  return s;
}

// Appends an analogue section H(s) = (n2 s² + n1 s + n0)/(d2 s² + d1 s + d0), d2 ≠ 0, driven
// by the output u = c_in X (a combination of the states, no white-noise feed-through), as
// two states [ξ, ξ̇] of d2 ξ̈ + d1 ξ̇ + d0 ξ = u (controllable canonical form). Returns the
// output row: y = (n0 − n2 d0/d2) ξ + (n1 − n2 d1/d2) ξ̇ + (n2/d2) u.
inline Eigen::VectorXd AppendSection(LinearSystem& s, const Eigen::VectorXd& c_in, const analysis::AnalogBiquad& h) {
  const Eigen::Index n = s.a.rows();
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(n + 2, n + 2);
  a.topLeftCorner(n, n) = s.a;
  a(n, n + 1) = 1.0;
  a.row(n + 1).head(n) = c_in.transpose() / h.d2;
  a(n + 1, n) = -h.d0 / h.d2;
  a(n + 1, n + 1) = -h.d1 / h.d2;
  s.a = a;
  s.g.conservativeResize(n + 2);
  s.g.tail<2>().setZero();
  Eigen::VectorXd c_out = Eigen::VectorXd::Zero(n + 2);
  c_out.head(n) = (h.n2 / h.d2) * c_in;
  c_out[n] = h.n0 - h.n2 * h.d0 / h.d2;
  c_out[n + 1] = h.n1 - h.n2 * h.d1 / h.d2;
  return c_out;
}

}  // namespace seatbench::plant::lyapunov
