#pragma once
// A linear viscous damper emulated by the semi-active damper, a baseline beyond the paper:
//   F_d = c·ẋ,  ẋ = ż_s − ż_v,
// always on the dissipative side (F_d·ẋ = c·ẋ² ≥ 0), so eq. 22's gate is not applied
// (eq22_gate = false). The mr and hil layers track it through the inverse model. It is also
// the law the three routes of "Adding a controller" (README) are checked against: the same
// law as a plug-in (examples/plugin) and in Python (examples/python) gives the same runs.
#include "controllers/controller.hpp"

namespace seatbench::controllers {

struct LinearDamperParams {
  double c_n_s_per_m = 1500.0;

  template <class V>
  void VisitFields(V& v) {
    v("c_n_s_per_m", c_n_s_per_m,
      plant::FieldMeta{.unit = "N*s/m",
                       .provenance = plant::Provenance::kAssumed,
                       .min = 0.0,
                       .max = plant::kInf,
                       .doc = "viscous damping coefficient"});
  }
  void Validate() const {
    plant::ValidateFields(*this, "linear_damper.");
  }
};

class LinearDamper final : public CopyableController<LinearDamper> {
 public:
  // the control model is not used: the law needs only the measured stroke velocity
  LinearDamper(const plant::PlantParams& /*model*/, const LinearDamperParams& params)
      : params_(params) {
    params_.Validate();
  }
  std::string_view name() const override { return "linear_damper"; }
  Json Params() const override { return plant::WriteParams(params_); }

 private:
  Command DoStep(const Observation& obs) noexcept override {
    return SelfClippedForce(params_.c_n_s_per_m * (obs.plant[plant::kVs] - obs.plant[plant::kVv]));
  }
  LinearDamperParams params_;
};

}  // namespace seatbench::controllers
