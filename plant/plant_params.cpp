#include "plant/plant_params.hpp"

#include "plant/end_stop.hpp"

namespace seatbench::plant {

void PlantParams::Validate() const {
  ValidateFields(*this, "plant.");
}

void EndStopParams::Validate() const {
  ValidateFields(*this, "end_stops.");
}

void ReferenceParams::Validate() const {
  ValidateFields(*this, "reference.");
}

}  // namespace seatbench::plant
