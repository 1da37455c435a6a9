#include "controllers/skyhook_continuous.hpp"

namespace seatbench::controllers {

void SkyhookContinuousParams::Validate() const {
  plant::ValidateFields(*this, "skyhook_continuous.");
}

SkyhookContinuous::SkyhookContinuous(const plant::PlantParams& /*model*/,
                                     const SkyhookContinuousParams& params)
    : params_(params) {
  params_.Validate();
}

Command SkyhookContinuous::DoStep(const Observation& obs) noexcept {
  return SelfClippedForce(SkyhookForce(obs.plant, params_.c_sky_n_s_per_m));
}

}  // namespace seatbench::controllers
