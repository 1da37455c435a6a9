#include "plant/half_vehicle.hpp"

namespace seatbench::plant {

void HalfVehicleParams::Validate() const {
  ValidateFields(*this, "half_vehicle.");
}

MassDistribution DistributeMass(const HalfVehicleParams& params) {
  params.Validate();
  const double r2 = params.rho_y_m * params.rho_y_m;
  const double l1 = params.l1_m;
  const double l2 = params.l2_m;
  MassDistribution d{};
  // eq. 2–3 give m_q = m ρ_y² / (l1 (l1 + l2)); the printed eq. 4 swaps l1 and l2
  d.m_q_kg = params.m_kg * r2 / (l1 * (l1 + l2));
  d.m_h_kg = params.m_kg * r2 / (l2 * (l1 + l2));
  d.m_c_kg = params.m_kg * (1.0 - r2 / (l1 * l2));
  d.epsilon = r2 / (l1 * l2);
  return d;
}

}  // namespace seatbench::plant
