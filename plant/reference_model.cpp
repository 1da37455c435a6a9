#include "plant/reference_model.hpp"

namespace seatbench::plant {

ReferenceModel::ReferenceModel(const PlantParams& plant, const ReferenceParams& params)
    : model_(plant), params_(params) {
  params_.Validate();
}

}  // namespace seatbench::plant
