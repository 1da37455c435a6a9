#include "damper/rig_synth.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include "damper/mr_tanh_damper.hpp"

namespace seatbench::damper {

namespace {

void Require(bool ok, std::string_view what, double value, std::string_view allowed) {
  if (!ok) {
    std::ostringstream out;
    out << "synth: " << what << " = " << value << " must be " << allowed;
    throw std::invalid_argument(out.str());
  }
}

using Kinematics = StrokeKinematics;

// the displacement as a sum of sines: Σ a_i sin(ω_i t + ϕ_i)
struct MultiSine {
  std::vector<double> amplitude, omega, phase;
  Kinematics At(double t) const {
    Kinematics k{0.0, 0.0, 0.0};
    for (std::size_t i = 0; i < omega.size(); ++i) {
      const double s = std::sin(omega[i] * t + phase[i]);
      const double c = std::cos(omega[i] * t + phase[i]);
      k.x += amplitude[i] * s;
      k.xd += amplitude[i] * omega[i] * c;
      k.xdd -= amplitude[i] * omega[i] * omega[i] * s;
    }
    return k;
  }
};

MultiSine MakeExcitation(const SynthExcitation& e, const RandomSource& random) {
  MultiSine m;
  const double two_pi = 2.0 * std::numbers::pi;
  if (e.kind == ExcitationKind::kSine) {
    m.amplitude = {e.amplitude_m};
    m.omega = {two_pi * e.frequency_hz};
    m.phase = {0.0};
    return m;
  }
  const double df = 1.0 / e.duration_s;
  const auto first = static_cast<long>(std::ceil(e.band_low_hz / df - 1e-9));
  const auto last = static_cast<long>(std::floor(e.band_high_hz / df + 1e-9));
  if (last < std::max(first, 1L)) {
    std::ostringstream out;
    out << "synth: the band [" << e.band_low_hz << ", " << e.band_high_hz
        << "] Hz holds no multiple of 1/duration = " << df << " Hz";
    throw std::invalid_argument(out.str());
  }
  for (long k = std::max(first, 1L); k <= last; ++k) {
    m.omega.push_back(two_pi * df * static_cast<double>(k));
    m.phase.push_back(two_pi * random.uniform01());
  }
  // equal amplitudes with the requested RMS
  const double a = e.amplitude_m * std::sqrt(2.0 / static_cast<double>(m.omega.size()));
  m.amplitude.assign(m.omega.size(), a);
  return m;
}

}  // namespace

std::pair<double, double> QuinticHermite(const StrokeKinematics& a, const StrokeKinematics& b, double h,
                                         double tau) {
  const double s = tau / h, s2 = s * s, s3 = s2 * s, s4 = s3 * s, s5 = s4 * s;
  const double x = a.x * (1 - 10 * s3 + 15 * s4 - 6 * s5) + h * a.xd * (s - 6 * s3 + 8 * s4 - 3 * s5) +
                   h * h * a.xdd * 0.5 * (s2 - 3 * s3 + 3 * s4 - s5) +
                   h * h * b.xdd * 0.5 * (s3 - 2 * s4 + s5) + h * b.xd * (-4 * s3 + 7 * s4 - 3 * s5) +
                   b.x * (10 * s3 - 15 * s4 + 6 * s5);
  const double dx = a.x * (-30 * s2 + 60 * s3 - 30 * s4) + h * a.xd * (1 - 18 * s2 + 32 * s3 - 15 * s4) +
                    h * h * a.xdd * 0.5 * (2 * s - 9 * s2 + 12 * s3 - 5 * s4) +
                    h * h * b.xdd * 0.5 * (3 * s2 - 8 * s3 + 5 * s4) +
                    h * b.xd * (-12 * s2 + 28 * s3 - 15 * s4) + b.x * (30 * s2 - 60 * s3 + 30 * s4);
  return {x, dx / h};
}

void SynthExcitation::Validate() const {
  Require(std::isfinite(amplitude_m) && amplitude_m > 0.0, "amplitude_m", amplitude_m, "> 0");
  Require(std::isfinite(sample_rate_hz) && sample_rate_hz > 0.0, "sample_rate_hz", sample_rate_hz,
          "> 0");
  Require(std::isfinite(duration_s) && duration_s * sample_rate_hz >= 3.0, "duration_s", duration_s,
          "at least three samples long");
  Require(std::isfinite(warmup_s) && warmup_s >= 0.0, "warmup_s", warmup_s, ">= 0");
  if (kind == ExcitationKind::kSine) {
    Require(std::isfinite(frequency_hz) && frequency_hz > 0.0 && frequency_hz < 0.5 * sample_rate_hz,
            "frequency_hz", frequency_hz, "in (0, sample_rate_hz / 2)");
  } else {
    Require(std::isfinite(band_low_hz) && band_low_hz >= 0.0, "band_low_hz", band_low_hz, ">= 0");
    Require(std::isfinite(band_high_hz) && band_high_hz > band_low_hz &&
                band_high_hz < 0.5 * sample_rate_hz,
            "band_high_hz", band_high_hz, "in (band_low_hz, sample_rate_hz / 2)");
  }
}

void SynthVoltage::Validate() const {
  if (kind != VoltageKind::kRandom && levels_v.empty()) {
    throw std::invalid_argument("synth: the voltage schedule has no level");
  }
  for (const double v : levels_v) Require(std::isfinite(v) && v >= 0.0, "voltage level", v, ">= 0");
  Require(std::isfinite(step_s) && step_s > 0.0, "step_s", step_s, "> 0");
  if (kind == VoltageKind::kRandom) {
    Require(std::isfinite(low_v) && low_v >= 0.0, "low_v", low_v, ">= 0");
    Require(std::isfinite(high_v) && high_v >= low_v, "high_v", high_v, ">= low_v");
  }
}

void SynthNoise::Validate() const {
  Require(std::isfinite(force_fraction) && force_fraction >= 0.0, "force_fraction", force_fraction,
          ">= 0");
  Require(std::isfinite(force_n) && force_n >= 0.0, "force_n", force_n, ">= 0");
  Require(std::isfinite(displacement_m) && displacement_m >= 0.0, "displacement_m", displacement_m,
          ">= 0");
}

RigSeries SynthesizeRig(const DamperModelParams& model, const SynthExcitation& excitation,
                        const SynthVoltage& voltage, const SynthNoise& noise,
                        const RandomSource& random) {
  excitation.Validate();
  voltage.Validate();
  noise.Validate();
  const MultiSine motion = MakeExcitation(excitation, random);

  const double dt = 1.0 / excitation.sample_rate_hz;
  const auto count = static_cast<std::size_t>(std::floor(excitation.duration_s / dt + 1e-9));
  const auto warmup = static_cast<std::size_t>(std::ceil(excitation.warmup_s / dt - 1e-9));
  const double t_start = -static_cast<double>(warmup) * dt;

  // the voltage schedule, one level per step_s from t_start
  std::vector<double> levels;
  const auto steps = static_cast<std::size_t>(
      std::ceil((excitation.duration_s - t_start) / voltage.step_s + 1e-9)) + 1;
  for (std::size_t i = 0; i < steps; ++i) {
    if (voltage.kind == VoltageKind::kConstant) {
      levels.push_back(voltage.levels_v.front());
    } else if (voltage.kind == VoltageKind::kSteps) {
      levels.push_back(voltage.levels_v[i % voltage.levels_v.size()]);
    } else {
      levels.push_back(voltage.low_v + (voltage.high_v - voltage.low_v) * random.uniform01());
    }
  }
  const auto phi_at = [&](double t) {
    const auto i = static_cast<std::size_t>(std::floor((t - t_start) / voltage.step_s + 1e-9));
    return levels[std::min(i, levels.size() - 1)];
  };

  RigSeries s;
  s.source = "synthetic " + std::string(ModelName(model));
  s.Reserve(count);
  std::vector<double> force;  // clean
  force.reserve(count);
  // samples from t_start; force_of(t, kinematics, φ) may advance the model's state to t + dt
  auto run = [&](auto&& force_of) {
    for (std::size_t k = 0; k < warmup + count; ++k) {
      const double t = (static_cast<double>(k) - static_cast<double>(warmup)) * dt;
      const Kinematics q = motion.At(t);
      const double phi = phi_at(t);
      const double f = force_of(t, q, phi);
      if (k < warmup) continue;
      s.t_s.push_back(t);
      s.x_m.push_back(q.x);
      s.xd_m_per_s.push_back(q.xd);
      s.xdd_m_per_s2.push_back(q.xdd);
      s.phi_v.push_back(phi);
      force.push_back(f);
    }
  };
  // the field voltage of the tanh and Bingham models: the command through the lag
  // u̇ = −η(u − φ), the command held over each sample step (exact), settled at the start
  double u = phi_at(t_start);
  auto lagged = [&](double phi, double eta_per_s) {
    if (eta_per_s <= 0.0) return phi;
    const double now = u;
    u = phi + (u - phi) * std::exp(-eta_per_s * dt);
    return now;
  };
  if (const auto* p = std::get_if<MrDamperParams>(&model)) {
    MrDamperParams full = *p;
    full.include_offset_force = true;
    const MrTanhDamper damper(full);
    run([&](double, const Kinematics& q, double phi) {
      return damper.Force(lagged(phi, full.eta_per_s), q.x, q.xd, q.xdd);
    });
  } else if (const auto* b = std::get_if<BinghamParams>(&model)) {
    const BinghamDamper damper(*b);
    run([&](double, const Kinematics& q, double phi) { return damper.Force(lagged(phi, b->eta_per_s), q.xd); });
  } else {
    const BoucWenDamper damper(std::get<BoucWenParams>(model));
    BoucWenDamper::State state = damper.RestState(motion.At(t_start).x, phi_at(t_start));
    run([&](double t, const Kinematics& q, double phi) {
      const double f = damper.Force(state, q.x, q.xd);
      // the substeps see the stroke through a quintic Hermite interpolant of the samples
      // (error ~ (ω dt)^6, far below the noise), not the costly sum of sines
      const Kinematics next = motion.At(t + dt);
      state = damper.Step(state, dt, phi, [&](double tau) { return QuinticHermite(q, next, dt, tau); });
      return f;
    });
  }

  // sensor noise
  double sum2 = 0.0;
  for (const double f : force) sum2 += f * f;
  const double force_rms = std::sqrt(sum2 / static_cast<double>(force.size()));
  const double sigma_f = noise.force_fraction * force_rms + noise.force_n;
  s.force_n.resize(force.size());
  for (std::size_t i = 0; i < force.size(); ++i) {
    s.force_n[i] = force[i] + (sigma_f > 0.0 ? sigma_f * random.standard_normal() : 0.0);
    if (noise.displacement_m > 0.0) s.x_m[i] += noise.displacement_m * random.standard_normal();
  }
  s.line.assign(s.size(), 0);
  RigImportReport& r = s.report;
  r.rows_read = s.size();
  r.velocity_source = r.acceleration_source = "exact (synthetic)";
  r.sample_rate_hz = excitation.sample_rate_hz;
  const auto [vmin, vmax] = std::minmax_element(s.phi_v.begin(), s.phi_v.end());
  r.voltage_min_v = *vmin;
  r.voltage_max_v = *vmax;
  r.constant_voltage = *vmax - *vmin <= 0.0;
  return s;
}

}  // namespace seatbench::damper
