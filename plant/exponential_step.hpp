#pragma once
// Exponential (ZOH-exact) steps of the linear plant over several grid intervals of its base
// input (docs/model.md §1, "Integrators"). The plant of eq. 5 without its damper is linear,
//   Ż = A Z + b G + r u(t),
// with A, b, r of QuarterSeatModel::A() and B() (b per newton of stroke force, r per unit of
// base input). Everything the damper and the end stops do enters through the scalar stroke
// load G = F(x, ẋ) + m_f ẍ, and since ẍ = a_xᵀ Z + β G + δ u is itself linear in G (a_x, β, δ:
// the stroke rows of A, b, r), G = (F + m_f (a_xᵀ Z + δ u)) / (1 − m_f β): the fluid inertia of
// the mass matrix, exactly.
//
// LinearInputStep advances Ż = A Z + r u exactly for u linear between grid samples (the road the
// RK4 loop sees). ExponentialStep adds G as the quadratic through G0 (the step's start), Gm (its
// middle) and G1 (its end), with Gm and G1 implicit: Gm = G(Z(H/2)), G1 = G(Z(H)) — collocation at
// Lobatto IIIA's three points, solved by a damped Newton iteration on the force's analytic slope
// (dF/dx, dF/dẋ). The rest of the plant is exact. Lobatto IIIA is A-stable and of order 4; on the
// stiff pre-yield slope of the MR damper (f_y λ2 up to ≈ 88 kN·s/m on 64 kg of reduced mass, a rate
// of ≈ 1400 1/s) its stability function is the (2,2) Padé approximant of e^z: at a 1 ms step
// (z ≈ −1.4) 0.249 against e^z = 0.247, so that slope does not bound the step.
#include <array>
#include <cmath>
#include <vector>

#include <Eigen/Core>

#include "plant/end_stop.hpp"

namespace seatbench::plant {

using Vector6 = Eigen::Matrix<double, 6, 1>;

// Z(H) = Φ Z(0) + Σ_{j=0..m} w_j u_j for Ż = A Z + r u with u linear between the samples u_j at
// t = j·dt, H = m·dt
class LinearInputStep {
 public:
  LinearInputStep(const Eigen::Matrix<double, 6, 6>& a, const Vector6& r, double dt_s, int intervals);

  // the step from z over the base input samples u[0 … m]
  Vector6 Apply(const Vector6& z, const double* u) const noexcept {
    Vector6 out = phi_ * z;
    for (int j = 0; j <= intervals_; ++j) out += weights_[static_cast<std::size_t>(j)] * u[j];
    return out;
  }

  const Eigen::Matrix<double, 6, 6>& phi() const { return phi_; }
  int intervals() const { return intervals_; }

 private:
  Eigen::Matrix<double, 6, 6> phi_;
  std::vector<Vector6> weights_;  // w_0 … w_m
  int intervals_;
};

// the plant's step with the stroke load G implicit (see above)
class ExponentialStep {
 public:
  // a, b, r: QuarterSeatModel::A(), B().col(0), B().col(1); the step covers `intervals` grid
  // intervals of dt_s, an even number (its middle is a grid sample)
  ExponentialStep(const Eigen::Matrix<double, 6, 6>& a, const Vector6& b, const Vector6& r, double dt_s,
                  int intervals);

  // G at state z, base input u, for the stroke force F (without its inertia) and the fluid
  // inertia m_f
  double Load(const Vector6& z, double u, double m_f_kg, const StrokeForceSlope& f) const noexcept {
    return (f.f_n + m_f_kg * (a_x_.dot(z) + delta_ * u)) / (1.0 - m_f_kg * beta_);
  }

  // one step from z over the base input samples u[0 … m] with G0 = `load` (G at z); on return
  // `load` is G1, the load at the returned state, and `misfit` how far (N) the quadratic is from
  // the load at a third point, the grid sample nearest a quarter of the step: large where G turns
  // faster than a quadratic follows (the tanh's swing through a stroke-rate reversal, over a few
  // tenths of a millisecond). force(x, ẋ) gives StrokeForceSlope.
  template <class Force>
  Vector6 Step(const Vector6& z, const double* u, double m_f_kg, Force&& force, double& load,
               double& misfit) const noexcept {
    const int m = whole_.intervals();
    // the states without Gm and G1 (the road and G0's part), and their parts per newton of each
    const Vector6 mid_free = half_.Apply(z, u) + mid_[0] * load;
    const Vector6 end_free = whole_.Apply(z, u) + end_[0] * load;
    const double scale = 1.0 - m_f_kg * beta_;
    const Point mid{mid_free, &mid_[1], u[m / 2]};
    const Point end{end_free, &end_[1], u[m]};
    // residuals r = G·scale − m_f (a_xᵀ Z + δ u) − F(x, ẋ) at the middle and the end
    double g[2] = {load, load};
    double res[2], jac[2][2];
    Residuals(mid, end, g, m_f_kg, scale, force, res, jac);
    for (int it = 0; it < kMaxIterations; ++it) {
      const double det = jac[0][0] * jac[1][1] - jac[0][1] * jac[1][0];
      const double dm = (res[0] * jac[1][1] - res[1] * jac[0][1]) / det;
      const double d1 = (res[1] * jac[0][0] - res[0] * jac[1][0]) / det;
      if (!(std::abs(dm) > kTolerance * (1.0 + std::abs(g[0])) || std::abs(d1) > kTolerance * (1.0 + std::abs(g[1])))) {
        g[0] -= dm;
        g[1] -= d1;
        break;
      }
      // halve the Newton step until the residual falls (the tanh's knee can throw a full step far)
      const double norm = res[0] * res[0] + res[1] * res[1];
      double t = 1.0;
      for (int cut = 0; cut < kMaxCuts; ++cut, t *= 0.5) {
        const double trial[2] = {g[0] - t * dm, g[1] - t * d1};
        double r2[2], j2[2][2];
        Residuals(mid, end, trial, m_f_kg, scale, force, r2, j2);
        if (r2[0] * r2[0] + r2[1] * r2[1] < norm || cut + 1 == kMaxCuts) {
          g[0] = trial[0];
          g[1] = trial[1];
          res[0] = r2[0];
          res[1] = r2[1];
          jac[0][0] = j2[0][0];
          jac[0][1] = j2[0][1];
          jac[1][0] = j2[1][0];
          jac[1][1] = j2[1][1];
          break;
        }
      }
    }
    const Vector6 check = check_.Apply(z, u) + check_basis_[0] * load + check_basis_[1] * g[0] + check_basis_[2] * g[1];
    const double quadratic = check_lagrange_[0] * load + check_lagrange_[1] * g[0] + check_lagrange_[2] * g[1];
    misfit = std::abs(Load(check, u[check_.intervals()], m_f_kg, force(check[0] - check[2], check[1] - check[3])) - quadratic);
    load = g[1];
    return end_free + end_[1] * g[0] + end_[2] * g[1];
  }

  int intervals() const { return whole_.intervals(); }

 private:
  // the last correction is applied: what is left is of its square's order (below 1e-9 N here)
  static constexpr double kTolerance = 1e-6;
  static constexpr int kMaxIterations = 40;
  static constexpr int kMaxCuts = 30;

  // a collocation point: the state without Gm and G1, its parts per newton of each, the input
  struct Point {
    Vector6 free;
    const Vector6* per;  // per[0]: per newton of Gm, per[1]: of G1
    double u;
  };

  // r and ∂r/∂(Gm, G1) at both points for the loads g = (Gm, G1)
  template <class Force>
  void Residuals(const Point& mid, const Point& end, const double* g, double m_f_kg, double scale, Force& force,
                 double* res, double (*jac)[2]) const noexcept {
    const Point* points[2] = {&mid, &end};
    for (int i = 0; i < 2; ++i) {
      const Point& p = *points[i];
      const Vector6 zs = p.free + p.per[0] * g[0] + p.per[1] * g[1];
      const StrokeForceSlope f = force(zs[0] - zs[2], zs[1] - zs[3]);
      res[i] = g[i] * scale - m_f_kg * (a_x_.dot(zs) + delta_ * p.u) - f.f_n;
      for (int k = 0; k < 2; ++k) {
        const Vector6& v = p.per[k];
        jac[i][k] = (i == k ? scale : 0.0) - m_f_kg * a_x_.dot(v) - f.df_dx_n_per_m * (v[0] - v[2]) -
                    f.df_dxd_n_s_per_m * (v[1] - v[3]);
      }
    }
  }

  LinearInputStep whole_, half_, check_;
  // the states at the middle, the end and the check point per newton of G0, Gm, G1
  std::array<Vector6, 3> mid_, end_, check_basis_;
  std::array<double, 3> check_lagrange_;  // the quadratic's weights of G0, Gm, G1 at the check point
  Vector6 a_x_;  // ẍ = a_xᵀ Z + β G + δ u
  double beta_, delta_;
};

}  // namespace seatbench::plant
