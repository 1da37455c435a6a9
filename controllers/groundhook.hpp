#pragma once
// Continuous (clipped) groundhook (Valášek et al. 1997), a baseline beyond the paper: a
// damper from the seat's base — the body z_v, the "unsprung" side of the seat suspension —
// to the ground, so the wanted force on the body is −c_gnd ż_v, i.e. (+F_d on the body)
//   F_d = −c_gnd·ż_v  if −ż_v·ẋ > 0,  else 0,
// with the stroke x = z_s − z_v. Commands a force clipped to the dissipative side by the
// law itself; eq. 22's skyhook gate would cut it on the wrong condition and is not applied
// (eq22_gate = false). It damps the body, not the seat: a road-holding-style reference
// point for the comfort laws.
#include "controllers/skyhook_continuous.hpp"

namespace seatbench::controllers {

// −ż_v·ẋ: positive where a groundhook force −c ż_v is dissipative
inline double GroundhookCondition(const plant::State& z) noexcept {
  return -z[plant::kVv] * plant::StrokeRate(z);
}

// the clipped groundhook force −c·ż_v (0 where −ż_v·ẋ ≤ 0)
inline double GroundhookForce(const plant::State& z, double c_n_s_per_m) noexcept {
  return GroundhookCondition(z) > 0.0 ? -c_n_s_per_m * z[plant::kVv] : 0.0;
}

struct GroundhookParams {
  double c_gnd_n_s_per_m = 2000.0;

  template <class V>
  void VisitFields(V& v) {
    v("c_gnd_n_s_per_m", c_gnd_n_s_per_m,
      plant::FieldMeta{.unit = "N*s/m",
                       .provenance = plant::Provenance::kAssumed,
                       .min = 0.0,
                       .max = plant::kInf,
                       .doc = "groundhook damping on the body velocity; default equal to c_sky"});
  }
  void Validate() const;
};

class Groundhook final : public CopyableController<Groundhook> {
 public:
  // the control model is not used: the law needs only the measured velocities
  Groundhook(const plant::PlantParams& model, const GroundhookParams& params);
  std::string_view name() const override { return "groundhook"; }
  Json Params() const override { return plant::WriteParams(params_); }

 private:
  Command DoStep(const Observation& obs) noexcept override;

  GroundhookParams params_;
};

}  // namespace seatbench::controllers
