#pragma once
// The two damper states of the on-off (two-state) baselines — on-off skyhook, ADD, SH-ADD:
// the law picks a state and commands its voltage directly (Command::force_based = false),
// the MR damper's own way of switching between high and low damping. The actuation clamps
// the voltage to [0, φ_max].
#include <string>

#include "controllers/controller.hpp"
#include "plant/parameter.hpp"

namespace seatbench::controllers {

struct OnOffVoltages {
  double on_voltage_v = 2.5;
  double off_voltage_v = 0.0;

  template <class V>
  void VisitFields(V& v) {
    constexpr auto A = plant::Provenance::kAssumed;
    v("on_voltage_v", on_voltage_v,
      plant::FieldMeta{.unit = "V",
                       .provenance = A,
                       .min = 0.0,
                       .max = plant::kInf,
                       .doc = "high-damping state: phi_max of docs/model.md §3.1 (clamped to the damper's phi_max)"});
    v("off_voltage_v", off_voltage_v,
      plant::FieldMeta{.unit = "V",
                       .provenance = A,
                       .min = 0.0,
                       .max = plant::kInf,
                       .doc = "low-damping state: 0 V, the passive baseline's minimum damping"});
  }

  // range-checks both voltages and throws std::invalid_argument unless
  // off_voltage_v <= on_voltage_v; `prefix` names the law ("add.")
  void Validate(const std::string& prefix) const;
};

// the voltage command of state `on`
inline Command OnOffCommand(const OnOffVoltages& v, bool on) noexcept {
  Command c;
  c.force_based = false;
  c.voltage_v = on ? v.on_voltage_v : v.off_voltage_v;
  return c;
}

}  // namespace seatbench::controllers
