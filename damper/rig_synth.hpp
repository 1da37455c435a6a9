#pragma once
// Synthetic damper test-rig data (for tests, demos and checking `identify`): a displacement
// excitation drives one forward model — modified tanh (Table 1), Bouc–Wen or Bingham — under
// a voltage schedule; sensor noise is added to the measured force and displacement. The
// excitation is analytic in time, so the exact velocity and acceleration are known.
#include <functional>
#include <utility>
#include <vector>

#include "damper/damper_model_params.hpp"
#include "damper/pso.hpp"
#include "damper/rig_data.hpp"

namespace seatbench::damper {

// the randomness of damper-side algorithms; back it with scenarios::Rng (RandomSourceOf)
struct RandomSource {
  Uniform01Fn uniform01;
  std::function<double()> standard_normal;
};

// a RandomSource drawing from any generator with Uniform01() and StandardNormal()
template <class Rng>
RandomSource RandomSourceOf(Rng& rng) {
  return {[&rng] { return rng.Uniform01(); }, [&rng] { return rng.StandardNormal(); }};
}

// the stroke at one instant
struct StrokeKinematics {
  double x, xd, xdd;  // m, m/s, m/s²
};

// x and ẋ at tau ∈ [0, h] of the quintic that matches x, ẋ, ẍ at both ends (how the standalone
// Bouc–Wen integration sees a sampled stroke between its samples)
std::pair<double, double> QuinticHermite(const StrokeKinematics& a, const StrokeKinematics& b, double h,
                                         double tau);

enum class ExcitationKind { kSine, kRandom };
enum class VoltageKind { kConstant, kSteps, kRandom };

struct SynthExcitation {
  ExcitationKind kind = ExcitationKind::kSine;
  double amplitude_m = 0.01;  // sine: amplitude; random: RMS
  double frequency_hz = 1.0;  // sine
  // random: equal-amplitude sines with random phases at the multiples of 1/duration in
  // [band_low_hz, band_high_hz] (flat displacement spectrum, periodic over the record)
  double band_low_hz = 0.5;
  double band_high_hz = 10.0;
  double duration_s = 4.0;
  double sample_rate_hz = 1000.0;
  double warmup_s = 0.5;  // simulated before t = 0 and dropped (hysteresis transients)
  void Validate() const;
};

struct SynthVoltage {
  VoltageKind kind = VoltageKind::kConstant;
  // constant: the first level; steps: the levels in turn, each held step_s, cycling
  std::vector<double> levels_v{0.0};
  double step_s = 1.0;
  // random: a uniform level in [low_v, high_v] every step_s
  double low_v = 0.0;
  double high_v = 2.5;
  void Validate() const;
};

struct SynthNoise {
  double force_fraction = 0.0;  // Gaussian force noise σ as a fraction of the clean force RMS
  double force_n = 0.0;         // plus an absolute σ
  double displacement_m = 0.0;  // Gaussian displacement sensor noise σ
  void Validate() const;
};

// samples at t = k / sample_rate_hz, k = 0..duration·rate − 1; x is the measured (noisy)
// displacement, ẋ and ẍ the exact ones, the force includes every offset (f0 for tanh and
// Bingham, −k1·x0 for Bouc–Wen) as a load cell would see it. Draws, in order: the random
// excitation's phases, the random voltage levels, then per sample the force and the
// displacement noise.
RigSeries SynthesizeRig(const DamperModelParams& model, const SynthExcitation& excitation,
                        const SynthVoltage& voltage, const SynthNoise& noise,
                        const RandomSource& random);

}  // namespace seatbench::damper

namespace seatbench::plant {
template <>
struct EnumNames<damper::ExcitationKind> {
  static constexpr std::pair<damper::ExcitationKind, std::string_view> kTable[] = {
      {damper::ExcitationKind::kRandom, "random"}, {damper::ExcitationKind::kSine, "sine"}};
};
template <>
struct EnumNames<damper::VoltageKind> {
  static constexpr std::pair<damper::VoltageKind, std::string_view> kTable[] = {
      {damper::VoltageKind::kConstant, "constant"},
      {damper::VoltageKind::kRandom, "random"},
      {damper::VoltageKind::kSteps, "steps"}};
};
}  // namespace seatbench::plant
