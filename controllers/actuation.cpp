#include "controllers/actuation.hpp"

#include <algorithm>

namespace seatbench::controllers {

Actuation Actuator::Apply(const Command& command, const Observation& obs) noexcept {
  using namespace plant;
  Actuation a;
  if (!command.force_based) {
    a.drives_damper = true;
    a.voltage_v = std::clamp(command.voltage_v, 0.0, damper_.phi_max_v());
    return a;
  }
  const State& z = obs.plant;
  double force = command.force_n;
  if (params_.semi_active_gate && command.eq22_gate && z[kVs] * (z[kVs] - z[kVv]) < 0.0) force = 0.0;
  a.demanded_force_n = force;
  switch (params_.layer) {
    case ActuationLayer::kIdealActive:
      a.drives_damper = false;
      a.force_n = force;
      break;
    case ActuationLayer::kIdealSemiactive:
      a.drives_damper = false;
      a.force_n = force;
      a.clip_when_active = true;
      break;
    case ActuationLayer::kMr:
    case ActuationLayer::kHil:
      a.drives_damper = true;
      a.voltage_v = inverse_.Voltage(force, Stroke(z), StrokeRate(z), obs.stroke_accel_m_per_s2);
      break;
  }
  return a;
}

}  // namespace seatbench::controllers
