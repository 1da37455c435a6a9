#include "controllers/skyhook_onoff.hpp"

namespace seatbench::controllers {

void SkyhookOnOffParams::Validate() const {
  voltages.Validate("skyhook_onoff.");
}

SkyhookOnOff::SkyhookOnOff(const plant::PlantParams& /*model*/, const SkyhookOnOffParams& params)
    : params_(params) {
  params_.Validate();
}

Command SkyhookOnOff::DoStep(const Observation& obs) noexcept {
  return OnOffCommand(params_.voltages, SkyhookCondition(obs.plant) > 0.0);
}

}  // namespace seatbench::controllers
