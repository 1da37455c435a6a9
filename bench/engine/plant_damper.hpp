#pragma once
// The plant damper as the simulation loop's direct path drives it (bench/engine/simulation.cpp):
// one policy per model with Hold (the held voltage), Force and InertiaKg; a model with internal
// states also gives their RestState, StateDerivative and the Subdivisions of a plant step its
// stiffness needs. The states ride in the plant's RK4 after the 6 plant states.
#include <algorithm>
#include <cmath>

#include "damper/bingham_damper.hpp"
#include "damper/bouc_wen_damper.hpp"
#include "damper/mr_tanh_damper.hpp"
#include "plant/exponential_step.hpp"

namespace seatbench::bench {

// the plant damper on the direct path at the held voltage: tanh (eq. 7, fluid inertia in the
// mass matrix) and Bingham without state, or behind their command filter (LaggedPlantDamper);
// Bouc–Wen with its state (z, y, u) in x[6..8] (and w in x[9] behind a second pole). Hold takes the state x at the control sample.
class TanhPlantDamper {
 public:
  static constexpr int kStates = 0;
  explicit TanhPlantDamper(const damper::MrDamperParams& p) : damper_(p) {}
  template <class X>
  void Hold(const X&, double phi_v, double xdd_prev) noexcept {
    coeffs_ = damper_.At(phi_v);
    accel_sign_ = damper::MrTanhDamper::Sign(xdd_prev);
  }
  double InertiaKg() const noexcept { return coeffs_.m_f_kg; }
  template <class X>
  double Force(const X&, double x_m, double xd_m_per_s) const noexcept {
    return damper_.ForceWithoutInertia(coeffs_, x_m, xd_m_per_s, accel_sign_);
  }
  // Force and its slopes in x and ẋ (the exponential integrator)
  plant::StrokeForceSlope ForceWithSlope(double x_m, double xd_m_per_s) const noexcept {
    const auto f = damper_.ForceWithRateSlope(coeffs_, x_m, xd_m_per_s, accel_sign_);
    return {f.force_n, coeffs_.k_d_n_per_m, f.rate_slope_n_s_per_m};
  }
  // the force without inertia at field state u (sgn ẍ of the hold)
  double ForceAt(double u_v, double x_m, double xd_m_per_s) const noexcept {
    return damper_.ForceWithoutInertia(damper_.At(u_v), x_m, xd_m_per_s, accel_sign_);
  }
  // what the hold holds (SimulateBatch's lanes)
  const damper::MrTanhDamper& model() const noexcept { return damper_; }
  const damper::TanhCoefficients& coefficients() const noexcept { return coeffs_; }
  double accel_sign() const noexcept { return accel_sign_; }

 private:
  damper::MrTanhDamper damper_;
  damper::TanhCoefficients coeffs_{};
  double accel_sign_ = 0.0;
};

class BinghamPlantDamper {
 public:
  static constexpr int kStates = 0;
  explicit BinghamPlantDamper(const damper::BinghamParams& p) : damper_(p) {}
  template <class X>
  void Hold(const X&, double phi_v, double) noexcept { phi_v_ = phi_v; }
  double InertiaKg() const noexcept { return 0.0; }
  template <class X>
  double Force(const X&, double, double xd_m_per_s) const noexcept { return damper_.Force(phi_v_, xd_m_per_s); }
  double ForceAt(double u_v, double, double xd_m_per_s) const noexcept { return damper_.Force(u_v, xd_m_per_s); }

 private:
  damper::BinghamDamper damper_;
  double phi_v_ = 0.0;
};

// a stateless plant damper (tanh, Bingham) behind the command filter u̇ = −η (u − φ) (docs/model.md §3.5):
// the filtered voltage u rides in x[6], driven by the held command; the force takes the
// coefficients at u. The tanh fluid inertia enters the mass matrix, factored once per control
// sample: it takes m_f at the u of the sample (the period start), not at u(t).
template <class Stateless>
class LaggedPlantDamper {
 public:
  static constexpr int kStates = 1;
  using S = Eigen::Matrix<double, 1, 1>;
  template <class Params>
  explicit LaggedPlantDamper(const Params& p) : damper_(p), eta_per_s_(p.eta_per_s) {}
  template <class X>
  void Hold(const X& x, double phi_v, double xdd_prev) noexcept {
    phi_v_ = phi_v;
    damper_.Hold(x, x[6], xdd_prev);
  }
  double InertiaKg() const noexcept { return damper_.InertiaKg(); }
  template <class X>
  double Force(const X& x, double x_m, double xd_m_per_s) const noexcept {
    return damper_.ForceAt(x[6], x_m, xd_m_per_s);
  }
  template <class X>
  S StateDerivative(const X& x, double, double) const noexcept {
    return S(-eta_per_s_ * (x[6] - phi_v_));
  }
  // at rest, the filter at 0 V
  S RestState(double) const noexcept { return S(0.0); }
  // the filter is linear: RunSpec::Validate keeps dt·η within RK4's stability, no split needed
  template <class X>
  int Subdivisions(const X&, double, double, double) const noexcept { return 1; }

 private:
  Stateless damper_;
  double eta_per_s_;
  double phi_v_ = 0.0;
};

// kSecondPole: the command reaches the filter through ẇ = −η2 (w − φ), w in x[9]
template <bool kSecondPole>
class BoucWenPlantDamperT {
 public:
  static constexpr int kStates = kSecondPole ? 4 : 3;
  using S = Eigen::Matrix<double, kStates, 1>;
  explicit BoucWenPlantDamperT(const damper::BoucWenParams& p) : damper_(p) {}
  template <class X>
  void Hold(const X&, double phi_v, double) noexcept { phi_v_ = phi_v; }
  double InertiaKg() const noexcept { return 0.0; }
  template <class X>
  double Force(const X& x, double x_m, double xd_m_per_s) const noexcept {
    return damper_.Force(x.template segment<3>(6), x_m, xd_m_per_s);
  }
  // the filter follows the held command voltage (through the second pole's output)
  template <class X>
  S StateDerivative(const X& x, double x_m, double xd_m_per_s) const noexcept {
    if constexpr (kSecondPole) {
      S d;
      d.template head<3>() = damper_.Derivative(x.template segment<3>(6), x_m, xd_m_per_s, x[9]);
      d[3] = -damper_.params().eta2_per_s * (x[9] - phi_v_);
      return d;
    } else {
      return damper_.Derivative(x.template tail<3>(), x_m, xd_m_per_s, phi_v_);
    }
  }
  // at rest, the filter at 0 V
  S RestState(double x_m) const noexcept {
    S s = S::Zero();
    s.template head<3>() = damper_.RestState(x_m, 0.0);
    return s;
  }
  // parts of a plant step dt that keep h·λ ≤ 1 for the state's fastest rate λ (RK4 is stable
  // to h·λ ≈ 2.79 on the real axis: the margin covers the rate growing within the step);
  // FastestRate bounds it for any n ≥ 1 and both filter stages
  template <class X>
  int Subdivisions(const X& x, double x_m, double xd_m_per_s, double dt) const noexcept {
    const double parts = std::ceil(dt * damper_.FastestRate(x.template segment<3>(6), x_m, xd_m_per_s));
    return parts > 1.0 ? static_cast<int>(std::min(parts, 1e4)) : 1;
  }
  // what the hold holds (SimulateBatch's lanes)
  const damper::BoucWenDamper& model() const noexcept { return damper_; }
  double held_voltage() const noexcept { return phi_v_; }

 private:
  damper::BoucWenDamper damper_;
  double phi_v_ = 0.0;
};
using BoucWenPlantDamper = BoucWenPlantDamperT<false>;

}  // namespace seatbench::bench
