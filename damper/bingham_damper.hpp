#pragma once
// Bingham MR damper (Stanway, Sproston & Stevens 1987; docs/model.md §3.3), the simplest baseline:
//   F = f_c(φ) sgn(ẋ) + c_0(φ) ẋ + f0,   f_c = f_c0 + f_c1 φ,   c_0 = c_00 + c_01 φ
// a Coulomb (yield) force plus viscous damping, no pre-yield and no hysteresis. Defaults
// (Assumed) match the Table 1 model's yield force f_y and post-yield damping c_po at 0 V and
// at φ_max = 2.5 V, linear in between. As a plant damper, φ may pass through the command
// filter u̇ = −η (u − φ) first (docs/model.md §3.5; η = 0: none).
#include "damper/force_range.hpp"
#include "plant/parameter.hpp"

namespace seatbench::damper {

struct BinghamParams {
  double fc0_n = 134.8;
  double fc1_n_per_v = 310.45;
  double c00_n_s_per_m = 871.9;
  double c01_n_s_per_m_v = 1116.25;
  double f0_n = 80.0;
  double phi_max_v = 2.5;
  double eta_per_s = 0.0;

  template <class V>
  void VisitFields(V& v) {
    using plant::FieldMeta;
    using plant::kInf;
    constexpr auto A = plant::Provenance::kAssumed;
    v("fc0_n", fc0_n, FieldMeta{.unit = "N", .provenance = A, .min = 0.0, .max = kInf, .doc = "Coulomb force at 0 V"});
    v("fc1_n_per_v", fc1_n_per_v, FieldMeta{.unit = "N/V", .provenance = A, .min = -kInf, .max = kInf, .doc = "its voltage slope"});
    v("c00_n_s_per_m", c00_n_s_per_m,
      FieldMeta{.unit = "N*s/m", .provenance = A, .min = 0.0, .max = kInf, .doc = "viscous damping at 0 V"});
    v("c01_n_s_per_m_v", c01_n_s_per_m_v,
      FieldMeta{.unit = "N*s/(m*V)", .provenance = A, .min = -kInf, .max = kInf, .doc = "its voltage slope"});
    v("f0_n", f0_n, FieldMeta{.unit = "N", .provenance = A, .min = -kInf, .max = kInf, .doc = "force offset (preload)"});
    v("phi_max_v", phi_max_v, FieldMeta{.unit = "V", .provenance = A, .min = 0.0, .max = 24.0, .min_open = true, .doc = "highest command voltage"});
    v("eta_per_s", eta_per_s,
      FieldMeta{.unit = "1/s",
                .provenance = A,
                .min = 0.0,
                .max = kInf,
                .doc = "first-order command filter rate; 0: no lag (the field follows the command at once)"});
  }
  // range checks plus f_c, c_0 >= 0 at φ_max
  void Validate() const;
};

class BinghamDamper {
 public:
  // validates the parameters (throws std::invalid_argument)
  explicit BinghamDamper(const BinghamParams& params);
  const BinghamParams& params() const { return p_; }

  double Force(double phi_v, double xd_m_per_s) const noexcept {
    const double sgn = xd_m_per_s > 0.0 ? 1.0 : (xd_m_per_s < 0.0 ? -1.0 : 0.0);
    return (p_.fc0_n + p_.fc1_n_per_v * phi_v) * sgn +
           (p_.c00_n_s_per_m + p_.c01_n_s_per_m_v * phi_v) * xd_m_per_s + p_.f0_n;
  }

  // min and max of Force over φ ∈ [0, φ_max] at this stroke velocity
  ForceRange ForceRangeAt(double xd_m_per_s) const noexcept {
    return ForceRangeOver([&](double phi) { return Force(phi, xd_m_per_s); }, p_.phi_max_v);
  }

 private:
  BinghamParams p_;
};

}  // namespace seatbench::damper
