#pragma once
// Sliding mode control tracking the skyhook reference (paper eq. 23, docs/model.md §5):
//   s = c1 e1 + c2 e2 + e3,  F_d = N + m_s (c1 e2 + c2 e3) + ε m_s sgn(s),  ε = 3,
// which gives ṡ = −ε sgn(s) with an ideal actuator (V = s²/2, V̇ = −ε|s|).
#include "controllers/tracking.hpp"

namespace seatbench::controllers {

struct SmcParams {
  double c1_per_s2 = 25.0;
  double c2_per_s = 10.0;
  double epsilon_m_per_s2 = 3.0;
  SwitchingParams switching;

  template <class V>
  void VisitFields(V& v) {
    constexpr auto P = plant::Provenance::kPaper;
    v("c1_per_s2", c1_per_s2, plant::FieldMeta{.unit = "1/s^2", .provenance = P, .min = 0.0, .max = plant::kInf, .min_open = true, .doc = "e1 gain of s"});
    v("c2_per_s", c2_per_s, plant::FieldMeta{.unit = "1/s", .provenance = P, .min = 0.0, .max = plant::kInf, .min_open = true, .doc = "e2 gain of s"});
    v("epsilon_m_per_s2", epsilon_m_per_s2,
      plant::FieldMeta{.unit = "m/s^2", .provenance = P, .min = 0.0, .max = plant::kInf, .doc = "switching gain"});
    switching.VisitFields(v);
  }
  void Validate() const {
    plant::ValidateFields(*this, "smc.");
  }
};

// s = c1 e1 + c2 e2 + e3
inline double SmcSurface(const TrackingTerms& t, const SmcParams& p) noexcept {
  return p.c1_per_s2 * t.e1_m_s + p.c2_per_s * t.e2_m + t.e3_m_per_s;
}

// F_d = N + m_s (c1 e2 + c2 e3) + ε m_s sw, for the switching value sw of s
inline double SmcForce(const TrackingTerms& t, const SmcParams& p, double m_s_kg, double epsilon,
                       double sw) noexcept {
  return t.n_n + m_s_kg * (p.c1_per_s2 * t.e2_m + p.c2_per_s * t.e3_m_per_s) +
         epsilon * m_s_kg * sw;
}

class Smc final : public CopyableController<Smc> {
 public:
  Smc(const plant::PlantParams& model, const SmcParams& params) : model_(model), params_(params) {
    model_.Validate();
    params_.Validate();
  }
  std::string_view name() const override { return "smc"; }
  Json Params() const override { return plant::WriteParams(params_); }

 private:
  Command DoStep(const Observation& obs) noexcept override {
    const TrackingTerms t = ComputeTracking(obs, model_);
    const double s = SmcSurface(t, params_);
    Command c;
    c.force_n = SmcForce(t, params_, model_.m_s_kg, params_.epsilon_m_per_s2,
                         Switch(params_.switching, s));
    c.sliding_surface = s;
    return c;
  }

  plant::PlantParams model_;
  SmcParams params_;
};

}  // namespace seatbench::controllers
