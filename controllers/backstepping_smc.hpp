#pragma once
// Back-stepping sliding mode control (paper eq. 14–21, docs/model.md §5):
//   z1 = e1, z2 = e2 + e1 (α1 = −z1), s = ż2 + c1 z2 + z1 = e3 + e2 + c1 z2 + z1,
//   F_d = N + (c1 + 1)(e3 + e2) m_s + η m_s sgn(s) + z2 m_s            (eq. 19)
// so that ṡ = −η sgn(s) − z2 (eq. 20) and, with V3 = (z1² + z2² + s²)/2,
//   V̇3 = −c1 z2² − z1² − η|s| ≤ 0                                      (eq. 21).
#include "controllers/tracking.hpp"

namespace seatbench::controllers {

struct BacksteppingSmcParams {
  double c1_per_s = 10.0;
  double eta_m_per_s2 = 3.0;
  SwitchingParams switching;

  template <class V>
  void VisitFields(V& v) {
    constexpr auto P = plant::Provenance::kPaper;
    v("c1_per_s", c1_per_s, plant::FieldMeta{.unit = "1/s", .provenance = P, .min = 0.0, .max = plant::kInf, .min_open = true, .doc = "z2 gain of s"});
    v("eta_m_per_s2", eta_m_per_s2,
      plant::FieldMeta{.unit = "m/s^2", .provenance = P, .min = 0.0, .max = plant::kInf, .doc = "switching gain"});
    switching.VisitFields(v);
  }
  void Validate() const {
    plant::ValidateFields(*this, "backstepping_smc.");
  }
};

// the back-stepping variables of eq. 14 and the surface s
struct BacksteppingSmcState {
  double z1;
  double z2;
  double s;
};

inline BacksteppingSmcState BacksteppingSmcVariables(const TrackingTerms& t,
                                                     const BacksteppingSmcParams& p) noexcept {
  const double z1 = t.e1_m_s;
  const double z2 = t.e2_m + z1;
  return {z1, z2, t.e3_m_per_s + t.e2_m + p.c1_per_s * z2 + z1};
}

class BacksteppingSmc final : public CopyableController<BacksteppingSmc> {
 public:
  BacksteppingSmc(const plant::PlantParams& model, const BacksteppingSmcParams& params)
      : model_(model), params_(params) {
    model_.Validate();
    params_.Validate();
  }
  std::string_view name() const override { return "backstepping_smc"; }
  Json Params() const override { return plant::WriteParams(params_); }

 private:
  Command DoStep(const Observation& obs) noexcept override {
    const TrackingTerms t = ComputeTracking(obs, model_);
    const BacksteppingSmcState b = BacksteppingSmcVariables(t, params_);
    const double m = model_.m_s_kg;
    Command c;
    c.force_n = t.n_n + (params_.c1_per_s + 1.0) * (t.e3_m_per_s + t.e2_m) * m +
                params_.eta_m_per_s2 * m * Switch(params_.switching, b.s) + b.z2 * m;
    c.sliding_surface = b.s;
    return c;
  }

  plant::PlantParams model_;
  BacksteppingSmcParams params_;
};

}  // namespace seatbench::controllers
