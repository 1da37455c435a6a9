#include "controllers/add.hpp"

namespace seatbench::controllers {

void AddParams::Validate() const {
  voltages.Validate("add.");
}

Add::Add(const plant::PlantParams& /*model*/, const AddParams& params) : params_(params) {
  params_.Validate();
}

Command Add::DoStep(const Observation& obs) noexcept {
  return OnOffCommand(params_.voltages, AddCondition(obs) > 0.0);
}

}  // namespace seatbench::controllers
