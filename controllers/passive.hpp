#pragma once
// Passive baseline: the MR damper held at a constant voltage, by default 0 V
// ("minimum damping", paper §simulation).
#include "controllers/controller.hpp"
#include "plant/plant_params.hpp"

namespace seatbench::controllers {

struct PassiveParams {
  double voltage_v = 0.0;

  template <class V>
  void VisitFields(V& v) {
    v("voltage_v", voltage_v,
      plant::FieldMeta{.unit = "V",
                       .provenance = plant::Provenance::kPaper,
                       .min = 0.0,
                       .max = plant::kInf,
                       .doc = "constant command voltage"});
  }
  void Validate() const {}
};

class Passive final : public CopyableController<Passive> {
 public:
  // the control model is not used: passive is open loop
  Passive(const plant::PlantParams& /*model*/, const PassiveParams& params) : params_(params) {
    params_.Validate();
  }
  std::string_view name() const override { return "passive"; }
  Json Params() const override { return plant::WriteParams(params_); }

 private:
  Command DoStep(const Observation&) noexcept override {
    Command c;
    c.force_based = false;
    c.voltage_v = params_.voltage_v;
    return c;
  }

  PassiveParams params_;
};

}  // namespace seatbench::controllers
