#include "scenarios/hil_bench.hpp"

#include <algorithm>
#include <cmath>

namespace seatbench::scenarios {

HilParams HilParams::AllOff() {
  HilParams p;
  p.cylinder_enabled = false;
  p.damper_mismatch_fraction = 0.0;
  p.current_lag_s = 0.0;
  p.computation_delay_samples = 0;
  p.force_noise_rms_n = 0.0;
  p.force_adc_bits = 0;
  p.sampled_force_feedback = false;
  return p;
}

damper::MrDamperParams MismatchedDamper(const damper::MrDamperParams& nominal, double fraction,
                                        std::uint64_t seed) {
  damper::MrDamperParams bench = nominal;
  if (fraction == 0.0) return bench;
  Rng rng(seed);
  double* coefficients[] = {
      &bench.kd2_n_per_m_v2,       &bench.kd1_n_per_m_v,       &bench.kd0_n_per_m,
      &bench.cpo2_n_s_per_m_v2,    &bench.cpo1_n_s_per_m_v,    &bench.cpo0_n_s_per_m,
      &bench.mf2_kg_per_v2,        &bench.mf1_kg_per_v,        &bench.mf0_kg,
      &bench.fy2_n_per_v2,         &bench.fy1_n_per_v,         &bench.fy0_n,
      &bench.lambda2_2_s_per_m_v2, &bench.lambda2_1_s_per_m_v, &bench.lambda2_0_s_per_m};
  for (double* c : coefficients) *c *= 1.0 + rng.Uniform(-fraction, fraction);
  bench.Validate();
  return bench;
}

ForceSensor::ForceSensor(const HilParams& params, std::uint64_t seed)
    : noise_rms_n_(params.force_noise_rms_n),
      lsb_n_(params.force_adc_bits > 0 ? 2.0 * params.force_range_n / std::ldexp(1.0, params.force_adc_bits) : 0.0),
      range_n_(params.force_range_n),
      rng_(seed) {}

double ForceSensor::Measure(double force_n) noexcept {
  double f = force_n;
  if (noise_rms_n_ > 0.0) f += noise_rms_n_ * rng_.StandardNormal();
  f = std::clamp(f, -range_n_, range_n_);
  if (lsb_n_ > 0.0) f = lsb_n_ * std::round(f / lsb_n_);
  return f;
}

}  // namespace seatbench::scenarios
