#include "controllers/groundhook.hpp"

namespace seatbench::controllers {

void GroundhookParams::Validate() const {
  plant::ValidateFields(*this, "groundhook.");
}

Groundhook::Groundhook(const plant::PlantParams& /*model*/, const GroundhookParams& params)
    : params_(params) {
  params_.Validate();
}

Command Groundhook::DoStep(const Observation& obs) noexcept {
  return SelfClippedForce(GroundhookForce(obs.plant, params_.c_gnd_n_s_per_m));
}

}  // namespace seatbench::controllers
