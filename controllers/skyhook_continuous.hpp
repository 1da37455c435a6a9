#pragma once
// Continuous (clipped) skyhook (Karnopp, Crosby & Harwood 1974), a baseline beyond the paper:
//   F_d = c_sky·ż_s  if ż_s·ẋ > 0,  else 0,
// the skyhook force −c_sky ż_s on the seat wherever the damper can produce it (F_d·ẋ ≥ 0),
// with the stroke x = z_s − z_v. Commands a force (Command::force_based): the ideal layers
// apply it as is, the mr and hil layers through the inverse model. It clips itself, so
// eq. 22's gate (the same condition here) is not applied a second time (eq22_gate = false).
#include "controllers/skyhook_onoff.hpp"

namespace seatbench::controllers {

// the clipped skyhook force c·ż_s (0 where ż_s·ẋ ≤ 0)
inline double SkyhookForce(const plant::State& z, double c_n_s_per_m) noexcept {
  return SkyhookCondition(z) > 0.0 ? c_n_s_per_m * z[plant::kVs] : 0.0;
}

struct SkyhookContinuousParams {
  double c_sky_n_s_per_m = 2000.0;

  template <class V>
  void VisitFields(V& v) {
    v("c_sky_n_s_per_m", c_sky_n_s_per_m,
      plant::FieldMeta{.unit = "N*s/m",
                       .provenance = plant::Provenance::kAssumed,
                       .min = 0.0,
                       .max = plant::kInf,
                       .doc = "skyhook damping; default the reference model's c_sky (docs/model.md §10)"});
  }
  void Validate() const;
};

class SkyhookContinuous final : public CopyableController<SkyhookContinuous> {
 public:
  // the control model is not used: the law needs only the measured velocities
  SkyhookContinuous(const plant::PlantParams& model, const SkyhookContinuousParams& params);
  std::string_view name() const override { return "skyhook_continuous"; }
  Json Params() const override { return plant::WriteParams(params_); }

 private:
  Command DoStep(const Observation& obs) noexcept override;

  SkyhookContinuousParams params_;
};

}  // namespace seatbench::controllers
