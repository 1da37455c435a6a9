#pragma once
// Emulated hardware-in-the-loop bench (paper Fig. 15–16, docs/model.md §7.3). The control model
// (plant + reference + controller) computes the seat stroke; a servo-hydraulic cylinder
// with a second-order position loop drives a separate damper instance whose Table 1
// coefficients differ from the controller's inverse model; the coil current lags the
// command (then the damper's own command filter acts, when its eta_per_s > 0); the command
// reaches the bench one controller sample late; a force sensor with noise and ADC
// quantisation measures the damper force, and the measured force feeds back into the
// control model. Every element can be switched off.
#include <cstdint>

#include "damper/mr_tanh_damper.hpp"
#include "plant/parameter.hpp"
#include "scenarios/rng.hpp"

namespace seatbench::scenarios {

struct HilParams {
  bool cylinder_enabled = true;
  double cylinder_bandwidth_hz = 15.0;
  double cylinder_damping_ratio = 0.7;
  double damper_mismatch_fraction = 0.1;
  double current_lag_s = 0.010;
  int computation_delay_samples = 1;
  double force_noise_rms_n = 5.0;
  int force_adc_bits = 16;
  double force_range_n = 5000.0;
  bool sampled_force_feedback = true;

  template <class V>
  void VisitFields(V& v) {
    using plant::FieldMeta;
    constexpr auto A = plant::Provenance::kAssumed;
    constexpr auto P = plant::Provenance::kPaper;
    v("cylinder_enabled", cylinder_enabled,
      FieldMeta{.unit = "", .provenance = A, .min = 0, .max = 1, .doc = "servo cylinder position loop (off: the damper follows the model stroke exactly)"});
    v("cylinder_bandwidth_hz", cylinder_bandwidth_hz,
      FieldMeta{.unit = "Hz", .provenance = A, .min = 0.0, .max = 1e3, .min_open = true, .doc = "natural frequency of the 2nd-order cylinder position loop"});
    v("cylinder_damping_ratio", cylinder_damping_ratio,
      FieldMeta{.unit = "", .provenance = A, .min = 0.0, .max = 10.0, .min_open = true, .doc = "damping ratio of the cylinder position loop"});
    v("damper_mismatch_fraction", damper_mismatch_fraction,
      FieldMeta{.unit = "", .provenance = A, .min = 0.0, .max = 0.5, .doc = "each Table 1 coefficient of the bench damper scaled by 1 + U(-f, f)"});
    v("current_lag_s", current_lag_s,
      FieldMeta{.unit = "s", .provenance = A, .min = 0.0, .max = 1.0, .doc = "first-order coil current/field lag tau (0: none)"});
    v("computation_delay_samples", computation_delay_samples,
      FieldMeta{.unit = "", .provenance = P, .min = 0.0, .max = 10.0, .doc = "controller samples between computing and applying a command"});
    v("force_noise_rms_n", force_noise_rms_n,
      FieldMeta{.unit = "N", .provenance = A, .min = 0.0, .max = 1e4, .doc = "white noise of the force sensor"});
    v("force_adc_bits", force_adc_bits,
      FieldMeta{.unit = "", .provenance = A, .min = 0.0, .max = 32.0, .doc = "ADC resolution over +-force_range_n (0: no quantisation)"});
    v("force_range_n", force_range_n,
      FieldMeta{.unit = "N", .provenance = A, .min = 0.0, .max = 1e6, .min_open = true, .doc = "force sensor full scale (readings clip at +-range)"});
    v("sampled_force_feedback", sampled_force_feedback,
      FieldMeta{.unit = "", .provenance = P, .min = 0, .max = 1, .doc = "feed the measured force back at the controller rate (off: continuously, noise-free)"});
  }
  void Validate() const {
    plant::ValidateFields(*this, "hil.");
  }

  // every element switched off: the bench is then the mr layer
  static HilParams AllOff();
};

// the bench damper: the nominal coefficients with a seeded mismatch
damper::MrDamperParams MismatchedDamper(const damper::MrDamperParams& nominal, double fraction,
                                        std::uint64_t seed);

// the force sensor: noise, quantisation over ±range, clipping
class ForceSensor {
 public:
  ForceSensor(const HilParams& params, std::uint64_t seed);
  double Measure(double force_n) noexcept;

 private:
  double noise_rms_n_;
  double lsb_n_;  // 0: no quantisation
  double range_n_;
  Rng rng_;
};

// the cylinder position loop ẍ_c = ω²(x_ref − x_c) − 2ζω ẋ_c
inline double CylinderAcceleration(const HilParams& p, double x_ref_m, double x_c_m,
                                   double xd_c_m_per_s) noexcept {
  const double w = 2.0 * 3.14159265358979323846 * p.cylinder_bandwidth_hz;
  return w * w * (x_ref_m - x_c_m) - 2.0 * p.cylinder_damping_ratio * w * xd_c_m_per_s;
}

// the effective voltage after the current lag over a time t from phi_start towards phi_cmd
inline double LaggedVoltage(double lag_s, double phi_start_v, double phi_cmd_v, double t_s) noexcept {
  if (lag_s <= 0.0) return phi_cmd_v;
  return phi_cmd_v + (phi_start_v - phi_cmd_v) * std::exp(-t_s / lag_s);
}

// the bench damper's field state u after a time t when the lagged voltage above also passes
// its command filter u̇ = −η (u − φ_eff) (docs/model.md §3.5; η = 0: none, u = φ_eff), from u_start:
//   u = φ_cmd + (u_start − φ_cmd) e^(−ηt) + η (φ_start − φ_cmd) (e^(−t/τ) − e^(−ηt)) / (η − 1/τ)
// (the last fraction → t e^(−ηt) at η τ = 1; expm1 keeps it accurate near there)
inline double FilteredVoltage(double eta_per_s, double lag_s, double u_start_v, double phi_start_v,
                              double phi_cmd_v, double t_s) noexcept {
  if (eta_per_s <= 0.0) return LaggedVoltage(lag_s, phi_start_v, phi_cmd_v, t_s);
  const double e_eta = std::exp(-eta_per_s * t_s);
  double u = phi_cmd_v + (u_start_v - phi_cmd_v) * e_eta;
  if (lag_s > 0.0) {
    const double d = eta_per_s - 1.0 / lag_s;
    const double g = d != 0.0 ? e_eta * std::expm1(d * t_s) / d : t_s * e_eta;
    u += eta_per_s * (phi_start_v - phi_cmd_v) * g;
  }
  return u;
}

}  // namespace seatbench::scenarios
