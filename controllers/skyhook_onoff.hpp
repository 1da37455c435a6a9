#pragma once
// On-off skyhook (Karnopp, Crosby & Harwood 1974), a two-state baseline beyond the paper:
//   φ = on_voltage_v  if ż_s·ẋ > 0  (the damper can push the seat against its absolute
//                                     velocity: −F_d on the seat with F_d·ẋ > 0),
//   φ = off_voltage_v otherwise,
// with the stroke x = z_s − z_v. Commands a voltage (Command::force_based = false): the
// switching condition is the law, so neither eq. 22's gate nor an inverse model applies.
#include "controllers/on_off.hpp"
#include "plant/plant_params.hpp"
#include "plant/quarter_seat_model.hpp"

namespace seatbench::controllers {

// ż_s·ẋ: positive where a skyhook force c ż_s is dissipative (Karnopp's condition)
inline double SkyhookCondition(const plant::State& z) noexcept {
  return z[plant::kVs] * plant::StrokeRate(z);
}

struct SkyhookOnOffParams {
  OnOffVoltages voltages;

  template <class V>
  void VisitFields(V& v) {
    voltages.VisitFields(v);
  }
  void Validate() const;
};

class SkyhookOnOff final : public CopyableController<SkyhookOnOff> {
 public:
  // the control model is not used: the law needs only the measured velocities
  SkyhookOnOff(const plant::PlantParams& model, const SkyhookOnOffParams& params);
  std::string_view name() const override { return "skyhook_onoff"; }
  Json Params() const override { return plant::WriteParams(params_); }

 private:
  Command DoStep(const Observation& obs) noexcept override;

  SkyhookOnOffParams params_;
};

}  // namespace seatbench::controllers
