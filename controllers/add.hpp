#pragma once
// Acceleration-driven damper, ADD (Savaresi, Silani & Bittanti 2005, ASME JDSMC 127(2)),
// a two-state baseline beyond the paper:
//   φ = on_voltage_v  if z̈_s·ẋ > 0  (−F_d on the seat then opposes its acceleration),
//   φ = off_voltage_v otherwise,
// with the stroke x = z_s − z_v and z̈_s the seat acceleration measured at the previous
// controller sample (Observation::seat_accel_m_per_s2). Commands a voltage
// (Command::force_based = false), like every two-state law here.
#include "controllers/on_off.hpp"
#include "plant/plant_params.hpp"
#include "plant/quarter_seat_model.hpp"

namespace seatbench::controllers {

// z̈_s·ẋ: positive where the damper force opposes the seat's acceleration (ADD's condition)
inline double AddCondition(const Observation& obs) noexcept {
  return obs.seat_accel_m_per_s2 * plant::StrokeRate(obs.plant);
}

struct AddParams {
  OnOffVoltages voltages;

  template <class V>
  void VisitFields(V& v) {
    voltages.VisitFields(v);
  }
  void Validate() const;
};

class Add final : public CopyableController<Add> {
 public:
  // the control model is not used: the law needs only measured signals
  Add(const plant::PlantParams& model, const AddParams& params);
  std::string_view name() const override { return "add"; }
  Json Params() const override { return plant::WriteParams(params_); }

 private:
  Command DoStep(const Observation& obs) noexcept override;

  AddParams params_;
};

}  // namespace seatbench::controllers
