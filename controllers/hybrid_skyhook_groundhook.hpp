#pragma once
// Hybrid skyhook–groundhook (Ahmadian & Pare 2000), a baseline beyond the paper:
//   F_d = G·(α·v_sky − (1 − α)·v_gnd),
//   v_sky = ż_s if ż_s·ẋ > 0 else 0,   v_gnd = ż_v if −ż_v·ẋ > 0 else 0,
// i.e. α·(clipped skyhook) + (1 − α)·(clipped groundhook) with the one gain G: α = 1 is
// skyhook_continuous with c_sky = G, α = 0 groundhook with c_gnd = G. Each part is
// dissipative, so the sum is; commands that force, without eq. 22's gate (eq22_gate = false).
#include "controllers/groundhook.hpp"

namespace seatbench::controllers {

struct HybridSkyhookGroundhookParams {
  double gain_n_s_per_m = 2000.0;
  double alpha = 0.5;

  template <class V>
  void VisitFields(V& v) {
    constexpr auto A = plant::Provenance::kAssumed;
    v("gain_n_s_per_m", gain_n_s_per_m,
      plant::FieldMeta{.unit = "N*s/m",
                       .provenance = A,
                       .min = 0.0,
                       .max = plant::kInf,
                       .doc = "common damping gain G; default equal to c_sky"});
    v("alpha", alpha,
      plant::FieldMeta{.unit = "",
                       .provenance = A,
                       .min = 0.0,
                       .max = 1.0,
                       .doc = "skyhook share (1 skyhook, 0 groundhook); 0.5 weighs both equally "
                       "(Ahmadian & Pare 2000)"});
  }
  void Validate() const;
};

class HybridSkyhookGroundhook final : public CopyableController<HybridSkyhookGroundhook> {
 public:
  // the control model is not used: the law needs only the measured velocities
  HybridSkyhookGroundhook(const plant::PlantParams& model,
                          const HybridSkyhookGroundhookParams& params);
  std::string_view name() const override { return "hybrid_skyhook_groundhook"; }
  Json Params() const override { return plant::WriteParams(params_); }

 private:
  Command DoStep(const Observation& obs) noexcept override;

  HybridSkyhookGroundhookParams params_;
};

}  // namespace seatbench::controllers
