#include "plant/plant_params.hpp"

#include "plant/end_stop.hpp"

namespace seatbench::plant {

void PlantParams::Validate() const {
  auto copy = *this;
  ValidateFields(copy, "plant.");
}

void EndStopParams::Validate() const {
  auto copy = *this;
  ValidateFields(copy, "end_stops.");
}

void ReferenceParams::Validate() const {
  auto copy = *this;
  ValidateFields(copy, "reference.");
}

}  // namespace seatbench::plant
