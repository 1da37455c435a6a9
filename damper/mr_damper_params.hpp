#pragma once
// Modified hyperbolic tangent MR damper (paper eq. 7, 27–33, Table 1; docs/model.md §3.1):
//   F_d = f0 + k_d x + c_po ẋ + m_f ẍ + f_y tanh((ẋ + λ1 sgn(ẍ)) λ2)
// with every p ∈ {k_d, c_po, m_f, f_y, λ2} a quadratic in the command voltage φ:
//   p(φ) = p2 φ² + p1 φ + p0.
// Table 1 is in kN; the values here are SI (×1000 where kN). As a plant damper, φ may pass
// through the command filter u̇ = −η (u − φ) first (docs/model.md §3.5; η = 0: none, eq. 7 as the paper).
#include "plant/parameter.hpp"

namespace seatbench::damper {

using plant::FieldMeta;
using plant::kInf;
using plant::Provenance;

struct MrDamperParams {
  double kd2_n_per_m_v2 = -68.2;
  double kd1_n_per_m_v = -1156.5;
  double kd0_n_per_m = 10236.7;
  double cpo2_n_s_per_m_v2 = 162.1;
  double cpo1_n_s_per_m_v = 711.0;
  double cpo0_n_s_per_m = 871.9;
  double mf2_kg_per_v2 = -0.2071;
  double mf1_kg_per_v = 0.4785;
  double mf0_kg = 0.6638;
  double fy2_n_per_v2 = -51.7;
  double fy1_n_per_v = 439.7;
  double fy0_n = 134.8;
  double lambda2_2_s_per_m_v2 = -11.6907;
  double lambda2_1_s_per_m_v = 11.1987;
  double lambda2_0_s_per_m = 137.7681;
  double lambda1_m_per_s = 1.6e-5;
  double f0_n = 80.0;
  double phi_max_v = 2.5;
  // the plant's command filter u̇ = −η (u − φ) (docs/model.md §3.5); the control model and the inverse
  // model ignore it (they assume no lag)
  double eta_per_s = 0.0;
  // the offset force f0 is a preload balanced by the static deflection (docs/model.md §1)
  bool include_offset_force = false;

  template <class V>
  void VisitFields(V& v) {
    constexpr auto P = Provenance::kPaper;
    auto c = [](std::string_view unit, std::string_view doc) {
      return FieldMeta{.unit = unit, .provenance = Provenance::kPaper, .min = -kInf, .max = kInf, .doc = doc};
    };
    v("kd2_n_per_m_v2", kd2_n_per_m_v2, c("N/(m*V^2)", "Table 1 k_d quadratic coefficient"));
    v("kd1_n_per_m_v", kd1_n_per_m_v, c("N/(m*V)", "Table 1 k_d linear coefficient"));
    v("kd0_n_per_m", kd0_n_per_m, c("N/m", "Table 1 k_d constant"));
    v("cpo2_n_s_per_m_v2", cpo2_n_s_per_m_v2, c("N*s/(m*V^2)", "Table 1 c_po quadratic"));
    v("cpo1_n_s_per_m_v", cpo1_n_s_per_m_v, c("N*s/(m*V)", "Table 1 c_po linear"));
    v("cpo0_n_s_per_m", cpo0_n_s_per_m, c("N*s/m", "Table 1 c_po constant"));
    v("mf2_kg_per_v2", mf2_kg_per_v2, c("kg/V^2", "Table 1 m_f quadratic"));
    v("mf1_kg_per_v", mf1_kg_per_v, c("kg/V", "Table 1 m_f linear"));
    v("mf0_kg", mf0_kg, c("kg", "Table 1 m_f constant"));
    v("fy2_n_per_v2", fy2_n_per_v2, c("N/V^2", "Table 1 f_y quadratic"));
    v("fy1_n_per_v", fy1_n_per_v, c("N/V", "Table 1 f_y linear"));
    v("fy0_n", fy0_n, c("N", "Table 1 f_y constant"));
    v("lambda2_2_s_per_m_v2", lambda2_2_s_per_m_v2, c("s/(m*V^2)", "Table 1 lambda2 quadratic"));
    v("lambda2_1_s_per_m_v", lambda2_1_s_per_m_v, c("s/(m*V)", "Table 1 lambda2 linear"));
    v("lambda2_0_s_per_m", lambda2_0_s_per_m, c("s/m", "Table 1 lambda2 constant"));
    v("lambda1_m_per_s", lambda1_m_per_s,
      FieldMeta{.unit = "m/s", .provenance = P, .min = 0.0, .max = kInf, .doc = "velocity offset of the tanh"});
    v("f0_n", f0_n, c("N", "force offset (preload)"));
    v("phi_max_v", phi_max_v,
      FieldMeta{.unit = "V",
                .provenance = Provenance::kAssumed,
                .min = 0.0,
                .max = 24.0,
                .min_open = true,
                .doc = "highest command voltage (Fig. 7(b))"});
    v("eta_per_s", eta_per_s,
      FieldMeta{.unit = "1/s",
                .provenance = Provenance::kAssumed,
                .min = 0.0,
                .max = kInf,
                .doc = "first-order command filter rate; 0: no lag (the field follows the command at once); "
                "the control model and its inverse assume no lag"});
    v("include_offset_force", include_offset_force,
      FieldMeta{.unit = "",
                .provenance = Provenance::kAssumed,
                .min = 0,
                .max = 1,
                .doc = "add f0 to the dynamic force (default: balanced by static deflection)"});
  }

  // range checks plus: m_f(φ) + masses stay positive and f_y(φ), c_po(φ), λ2(φ) ≥ 0 over
  // [0, φ_max] (a damper that pushes energy in is non-physical)
  void Validate() const;
};

// the model's coefficients evaluated at one voltage (held over a control sample)
struct TanhCoefficients {
  double k_d_n_per_m;
  double c_po_n_s_per_m;
  double m_f_kg;
  double f_y_n;
  double lambda2_s_per_m;
};

// eq. 27–33: each coefficient's quadratic in φ (φ is not clamped here)
inline TanhCoefficients CoefficientsAt(const MrDamperParams& p, double phi_v) noexcept {
  const double f2 = phi_v * phi_v;
  return TanhCoefficients{
      p.kd2_n_per_m_v2 * f2 + p.kd1_n_per_m_v * phi_v + p.kd0_n_per_m,
      p.cpo2_n_s_per_m_v2 * f2 + p.cpo1_n_s_per_m_v * phi_v + p.cpo0_n_s_per_m,
      p.mf2_kg_per_v2 * f2 + p.mf1_kg_per_v * phi_v + p.mf0_kg,
      p.fy2_n_per_v2 * f2 + p.fy1_n_per_v * phi_v + p.fy0_n,
      p.lambda2_2_s_per_m_v2 * f2 + p.lambda2_1_s_per_m_v * phi_v + p.lambda2_0_s_per_m};
}

}  // namespace seatbench::damper
