#include "plant/plant_params.hpp"

namespace seatbench::plant {

void PlantParams::Validate() const {
  auto copy = *this;
  ValidateFields(copy, "plant.");
}

void ReferenceParams::Validate() const {
  auto copy = *this;
  ValidateFields(copy, "reference.");
}

}  // namespace seatbench::plant
