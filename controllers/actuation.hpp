#pragma once
// The one actuation path every controller's command goes through (docs/model.md §6):
//   semi-active gate (eq. 22, switchable) → layer:
//   ideal_active      the desired force is applied as is;
//   ideal_semiactive  applied only while dissipative (F_d·ẋ ≥ 0), else 0;
//   mr                inverse model → voltage in [0, φ_max] → forward MR model;
//   hil               the same voltage, sent to the emulated bench (scenarios/hil_bench.hpp).
// Voltage commands (passive) always drive the MR damper directly.
#include <limits>

#include "controllers/controller.hpp"
#include "damper/inverse_model.hpp"
#include "damper/mr_tanh_damper.hpp"

namespace seatbench::controllers {

enum class ActuationLayer { kIdealActive, kIdealSemiactive, kMr, kHil };

struct ActuationParams {
  ActuationLayer layer = ActuationLayer::kMr;
  bool semi_active_gate = true;
  damper::InverseKind inverse = damper::InverseKind::kExact;
  // the loop's delay between a command and its effect, a whole number of control periods (a
  // rig's computation, bus and driver; Feng et al. 2025 measured 40 ms, docs/model.md §12.8)
  double delay_s = 0.0;

  template <class V>
  void VisitFields(V& v) {
    constexpr auto P = plant::Provenance::kPaper;
    v("layer", layer,
      plant::FieldMeta{.unit = "", .provenance = P, .min = -plant::kInf, .max = plant::kInf, .doc = "actuation layer"});
    v("semi_active_gate", semi_active_gate,
      plant::FieldMeta{.unit = "", .provenance = P, .min = 0, .max = 1, .doc = "eq. 22: pass F_d only when zs_dot*(zs_dot - zv_dot) >= 0"});
    v("inverse", inverse,
      plant::FieldMeta{.unit = "",
                       .provenance = plant::Provenance::kAssumed,
                       .min = -plant::kInf,
                       .max = plant::kInf,
                       .doc = "inverse damper model (force to voltage)"});
    v("delay_s", delay_s,
      plant::FieldMeta{.unit = "s",
                       .provenance = plant::Provenance::kAssumed,
                       .min = 0.0,
                       .max = 1.0,
                       .doc = "delay between a command and its effect on the plant (a whole number of control "
                              "periods; the plant holds the idle command until the first arrives)"});
  }
  void Validate() const {}
};

// what is held over one control period
struct Actuation {
  bool drives_damper = true;  // MR damper at voltage_v; else the ideal force force_n
  double voltage_v = 0.0;
  double force_n = 0.0;
  bool clip_when_active = false;  // ideal_semiactive: 0 whenever F·ẋ < 0
  // the law's force after the gate (NaN for voltage commands)
  double demanded_force_n = std::numeric_limits<double>::quiet_NaN();
};

class Actuator {
 public:
  Actuator(const ActuationParams& params, const damper::MrTanhDamper& damper)
      : params_(params), damper_(damper), inverse_(damper, params.inverse) {}

  // gate and layer for one command; obs supplies the stroke state for the inverse
  Actuation Apply(const Command& command, const Observation& obs) noexcept;

  // the force on the stroke for the held actuation at one integration stage
  // (`coeffs` are the damper coefficients at the held voltage)
  plant::AppliedForces StrokeForces(const Actuation& a, const damper::TanhCoefficients& coeffs,
                                    double x_m, double xd_m_per_s,
                                    double accel_sign) const noexcept {
    plant::AppliedForces f;
    if (a.drives_damper) {
      f.stroke_force_n = damper_.ForceWithoutInertia(coeffs, x_m, xd_m_per_s, accel_sign);
      f.stroke_inertia_kg = coeffs.m_f_kg;
    } else {
      f.stroke_force_n = (a.clip_when_active && a.force_n * xd_m_per_s < 0.0) ? 0.0 : a.force_n;
    }
    return f;
  }

  const ActuationParams& params() const { return params_; }
  const damper::MrTanhDamper& damper() const { return damper_; }
  const damper::InverseModel& inverse() const { return inverse_; }
  void Reset() { inverse_.ResetCounters(); }

 private:
  ActuationParams params_;
  damper::MrTanhDamper damper_;
  damper::InverseModel inverse_;
};

}  // namespace seatbench::controllers

namespace seatbench::plant {
template <>
struct EnumNames<controllers::ActuationLayer> {
  static constexpr std::pair<controllers::ActuationLayer, std::string_view> kTable[] = {
      {controllers::ActuationLayer::kIdealActive, "ideal_active"},
      {controllers::ActuationLayer::kIdealSemiactive, "ideal_semiactive"},
      {controllers::ActuationLayer::kMr, "mr"},
      {controllers::ActuationLayer::kHil, "hil"}};
};
}  // namespace seatbench::plant
