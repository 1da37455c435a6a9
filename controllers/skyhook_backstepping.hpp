#pragma once
// Skyhook back-stepping control (paper eq. 25, docs/model.md §5; the virtual controls are
// Derived, the paper prints only the force):
//   z1 = e1, z2 = e2 + z1, z3 = e3 + 2 z2,
//   F_d = N + 3 z3 m_s − 2 z1 m_s − z2 m_s,
// which closes the loop as ż1 = z2 − z1, ż2 = z3 − z2 − z1, ż3 = −z3 − z2, so that
// V = (z1² + z2² + z3²)/2 has V̇ = −z1² − z2² − z3².
#include "controllers/tracking.hpp"

namespace seatbench::controllers {

struct SkyhookBacksteppingParams {
  template <class V>
  void VisitFields(V&) {}
  void Validate() const {}
};

struct SkyhookBacksteppingState {
  double z1;
  double z2;
  double z3;
};

inline SkyhookBacksteppingState SkyhookBacksteppingVariables(const TrackingTerms& t) noexcept {
  const double z1 = t.e1_m_s;
  const double z2 = t.e2_m + z1;
  return {z1, z2, t.e3_m_per_s + 2.0 * z2};
}

class SkyhookBackstepping final : public CopyableController<SkyhookBackstepping> {
 public:
  SkyhookBackstepping(const plant::PlantParams& model, const SkyhookBacksteppingParams& params)
      : model_(model), params_(params) {
    model_.Validate();
  }
  std::string_view name() const override { return "skyhook_backstepping"; }
  Json Params() const override { return plant::WriteParams(params_); }

 private:
  Command DoStep(const Observation& obs) noexcept override {
    const TrackingTerms t = ComputeTracking(obs, model_);
    const SkyhookBacksteppingState b = SkyhookBacksteppingVariables(t);
    const double m = model_.m_s_kg;
    Command c;
    c.force_n = t.n_n + 3.0 * b.z3 * m - 2.0 * b.z1 * m - b.z2 * m;
    return c;
  }

  plant::PlantParams model_;
  SkyhookBacksteppingParams params_;
};

}  // namespace seatbench::controllers
