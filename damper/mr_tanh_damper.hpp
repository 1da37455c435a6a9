#pragma once
// Forward model of the modified hyperbolic tangent MR damper (eq. 7, docs/model.md §3.1).
#include <cmath>

#include "damper/force_range.hpp"
#include "damper/mr_damper_params.hpp"
#include "damper/tanh.hpp"

namespace seatbench::damper {

class MrTanhDamper {
 public:
  // validates the parameters (throws std::invalid_argument)
  explicit MrTanhDamper(const MrDamperParams& params);

  const MrDamperParams& params() const { return p_; }
  double phi_max_v() const { return p_.phi_max_v; }

  // the coefficients at voltage φ (eq. 27–33)
  TanhCoefficients At(double phi_v) const noexcept { return CoefficientsAt(p_, phi_v); }

  // the force without its fluid-inertia part m_f·ẍ (the plant puts that term in its
  // mass matrix); accel_sign is sgn(ẍ) ∈ {−1, 0, 1}
  double ForceWithoutInertia(const TanhCoefficients& c, double x_m, double xd_m_per_s,
                             double accel_sign) const noexcept {
    return ForceWithTanh(c, x_m, xd_m_per_s, Tanh(TanhArgument(c, xd_m_per_s, accel_sign)));
  }

  // ForceWithoutInertia and its slope in ẋ, c_po + f_y λ2 (1 − tanh²), from one tanh (the slope in
  // x is k_d): what an implicit integrator's Newton iteration needs
  struct ForceAndRateSlope {
    double force_n;
    double rate_slope_n_s_per_m;
  };
  ForceAndRateSlope ForceWithRateSlope(const TanhCoefficients& c, double x_m, double xd_m_per_s,
                                       double accel_sign) const noexcept {
    const double t = Tanh(TanhArgument(c, xd_m_per_s, accel_sign));
    return {ForceWithTanh(c, x_m, xd_m_per_s, t), c.c_po_n_s_per_m + c.f_y_n * c.lambda2_s_per_m * (1.0 - t * t)};
  }

  // the whole eq. 7 force at voltage φ for stroke x, ẋ, ẍ
  double Force(double phi_v, double x_m, double xd_m_per_s, double xdd_m_per_s2) const noexcept {
    return Force(At(phi_v), x_m, xd_m_per_s, xdd_m_per_s2);
  }
  // the same with the coefficients of a voltage already evaluated
  double Force(const TanhCoefficients& c, double x_m, double xd_m_per_s, double xdd_m_per_s2) const noexcept {
    return ForceWithoutInertia(c, x_m, xd_m_per_s, Sign(xdd_m_per_s2)) + c.m_f_kg * xdd_m_per_s2;
  }

  // min and max of Force over φ ∈ [0, φ_max] at this stroke state
  ForceRange ForceRangeAt(double x_m, double xd_m_per_s, double xdd_m_per_s2) const noexcept {
    return ForceRangeOver([&](double phi) { return Force(phi, x_m, xd_m_per_s, xdd_m_per_s2); },
                          p_.phi_max_v);
  }

  static double Sign(double v) noexcept { return v > 0.0 ? 1.0 : (v < 0.0 ? -1.0 : 0.0); }

 private:
  // eq. 7's tanh argument (ẋ + λ1 sgn ẍ) λ2, and the force without inertia given its tanh
  double TanhArgument(const TanhCoefficients& c, double xd_m_per_s, double accel_sign) const noexcept {
    return (xd_m_per_s + p_.lambda1_m_per_s * accel_sign) * c.lambda2_s_per_m;
  }
  double ForceWithTanh(const TanhCoefficients& c, double x_m, double xd_m_per_s, double tanh) const noexcept {
    const double offset = p_.include_offset_force ? p_.f0_n : 0.0;
    return offset + c.k_d_n_per_m * x_m + c.c_po_n_s_per_m * xd_m_per_s + c.f_y_n * tanh;
  }

  MrDamperParams p_;
};

}  // namespace seatbench::damper
