#include "controllers/hybrid_skyhook_groundhook.hpp"

namespace seatbench::controllers {

void HybridSkyhookGroundhookParams::Validate() const {
  plant::ValidateFields(*this, "hybrid_skyhook_groundhook.");
}

HybridSkyhookGroundhook::HybridSkyhookGroundhook(const plant::PlantParams& /*model*/,
                                                 const HybridSkyhookGroundhookParams& params)
    : params_(params) {
  params_.Validate();
}

Command HybridSkyhookGroundhook::DoStep(const Observation& obs) noexcept {
  const double g = params_.gain_n_s_per_m;
  const double a = params_.alpha;
  return SelfClippedForce(a * SkyhookForce(obs.plant, g) +
                          (1.0 - a) * GroundhookForce(obs.plant, g));
}

}  // namespace seatbench::controllers
