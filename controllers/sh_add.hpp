#pragma once
// Mixed skyhook–ADD, SH-ADD (Savaresi & Spelta 2007, "Mixed sky-hook and ADD: approaching
// the filtering limits of a semi-active suspension", ASME JDSMC 129(4)), a two-state
// baseline beyond the paper. With α = 2π·crossover_hz:
//   z̈_s² − α² ż_s² ≤ 0 (slow motion, the skyhook's band):  on iff ż_s·ẋ > 0,
//   z̈_s² − α² ż_s² > 0 (fast motion, the ADD's band):      on iff z̈_s·ẋ > 0,
//   φ = on_voltage_v when on, off_voltage_v otherwise (Command::force_based = false),
// with the stroke x = z_s − z_v and z̈_s measured at the previous controller sample.
#include "controllers/add.hpp"
#include "controllers/on_off.hpp"
#include "controllers/skyhook_onoff.hpp"

namespace seatbench::controllers {

struct ShAddParams {
  OnOffVoltages voltages;
  double crossover_hz = 2.5;

  template <class V>
  void VisitFields(V& v) {
    voltages.VisitFields(v);
    v("crossover_hz", crossover_hz,
      plant::FieldMeta{.unit = "Hz",
                       .provenance = plant::Provenance::kAssumed,
                       .min = 0.0,
                       .max = plant::kInf,
                       .min_open = true,
                       .doc = "alpha/(2 pi), skyhook below, ADD above; Savaresi & Spelta 2007 put it "
                       "between the body resonance and the band where ADD wins; default "
                       "sqrt(2 k_s/m_s)/(2 pi), the seat's invariant point"});
  }
  void Validate() const;
};

// true where SH-ADD selects the high-damping state
bool ShAddOn(const Observation& obs, double alpha_rad_per_s) noexcept;

class ShAdd final : public CopyableController<ShAdd> {
 public:
  // the control model is not used: the law needs only measured signals
  ShAdd(const plant::PlantParams& model, const ShAddParams& params);
  std::string_view name() const override { return "sh_add"; }
  Json Params() const override { return plant::WriteParams(params_); }

 private:
  Command DoStep(const Observation& obs) noexcept override;

  ShAddParams params_;
  double alpha_rad_per_s_;
};

}  // namespace seatbench::controllers
