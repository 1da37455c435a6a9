#pragma once
// Tracking errors against the skyhook reference and the error dynamics shared by
// every tracking law (paper eq. 11–13, docs/model.md §5):
//   e1 = ∫(z_s − z_rs) dt,  e2 = z_s − z_rs,  e3 = ż_s − ż_rs,
//   ė3 = (N − F_d) / m_s,   N = −k_s e2 − c_s e3 + k_s Δz_v + c_s Δż_v + c_sh ż_rs,
// with Δz_v = z_v − z_rv. A law that wants the closed loop ė3 = ė3* asks for
// F_d = N − m_s ė3*.
#include "controllers/controller.hpp"
#include "plant/plant_params.hpp"

namespace seatbench::controllers {

struct TrackingTerms {
  double e1_m_s;
  double e2_m;
  double e3_m_per_s;
  double n_n;  // N of eq. 13
};

TrackingTerms ComputeTracking(const Observation& obs, const plant::PlantParams& model) noexcept;

// the switching function of the sliding-mode laws: sgn(s) (paper) or sat(s/Φ)
enum class SwitchingKind { kSign, kSaturation };

struct SwitchingParams {
  SwitchingKind switching = SwitchingKind::kSign;
  double boundary_layer = 0.01;  // Φ, in the unit of the law's s

  template <class V>
  void VisitFields(V& v) {
    v("switching", switching,
      plant::FieldMeta{.unit = "",
                       .provenance = plant::Provenance::kPaper,
                       .min = -plant::kInf,
                       .max = plant::kInf,
                       .doc = "sgn (paper) or sat (boundary layer)"});
    v("boundary_layer", boundary_layer,
      plant::FieldMeta{.unit = "unit of s",
                       .provenance = plant::Provenance::kAssumed,
                       .min = 0.0,
                       .max = plant::kInf,
                       .min_open = true,
                       .doc = "boundary-layer width for sat(s/boundary_layer)"});
  }
  void Validate() const {}
};

inline double Switch(const SwitchingParams& p, double s) noexcept {
  if (p.switching == SwitchingKind::kSign) return s > 0.0 ? 1.0 : (s < 0.0 ? -1.0 : 0.0);
  const double r = s / p.boundary_layer;
  return r > 1.0 ? 1.0 : (r < -1.0 ? -1.0 : r);
}

}  // namespace seatbench::controllers

namespace seatbench::plant {
template <>
struct EnumNames<controllers::SwitchingKind> {
  static constexpr std::pair<controllers::SwitchingKind, std::string_view> kTable[] = {
      {controllers::SwitchingKind::kSign, "sgn"},
      {controllers::SwitchingKind::kSaturation, "sat"}};
};
}  // namespace seatbench::plant
