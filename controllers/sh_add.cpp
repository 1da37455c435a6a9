#include "controllers/sh_add.hpp"

#include <numbers>

namespace seatbench::controllers {

void ShAddParams::Validate() const {
  plant::ValidateFields(*this, "sh_add.");
  voltages.Validate("sh_add.");
}

bool ShAddOn(const Observation& obs, double alpha_rad_per_s) noexcept {
  const double a = obs.seat_accel_m_per_s2;
  const double v = alpha_rad_per_s * obs.plant[plant::kVs];
  return a * a - v * v <= 0.0 ? SkyhookCondition(obs.plant) > 0.0 : AddCondition(obs) > 0.0;
}

ShAdd::ShAdd(const plant::PlantParams& /*model*/, const ShAddParams& params)
    : params_(params), alpha_rad_per_s_(2.0 * std::numbers::pi * params.crossover_hz) {
  params_.Validate();
}

Command ShAdd::DoStep(const Observation& obs) noexcept {
  return OnOffCommand(params_.voltages, ShAddOn(obs, alpha_rad_per_s_));
}

}  // namespace seatbench::controllers
