#pragma once
// A damper model fitted to datasheet points: peak forces of sine tests at a stroke amplitude,
// a frequency and a constant command (docs/model.md §3.6). Each test is simulated to steady
// state (SynthesizeRig, damper/rig_synth.hpp) and its peak force, half the peak-to-peak force
// of the steady cycle (an offset such as f0 or a gas preload cancels), is matched to the
// published one: least squares over the points' relative errors.
//
// The model's shape comes from a named prior, the model's registry defaults (tanh: the paper's
// Table 1). The prior is first scaled as a whole (every force coefficient by one factor s, its
// command axis mapped from [0, prior φ_max] onto [0, the points' highest command]: a closed
// form, the peak force being linear in s). Then a few point parameters are freed, each a factor
// on the scaled prior: the yield force at the lowest and highest command (f_y, f_c or α), the
// viscous damping at both (c_po, c_0 or c0) and, for tanh, the pre-yield steepness λ2. Which
// ones the points determine follows from their layout, not only their count: two ends of the
// command need two command levels (one level: one factor for both); the split of yield and
// viscous force needs two peak velocities at one command (at two commands for both ends);
// λ2 needs three velocities at one command. Every parameter the points do not determine is
// held at the scaled prior: the fit is then regularised toward the prior and says so, or it is
// refused when the options ask for a determined fit.
// The peak force is blind to a constant offset: the fitted Bingham damper gets f0 = 0 and the
// Bouc–Wen one x0 = 0, as identify writes them; tanh keeps its f0 (balanced by the static
// deflection unless include_offset_force, docs/model.md §1).
#include <cstddef>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "damper/damper_model_params.hpp"
#include "damper/least_squares.hpp"
#include "damper/model_fit.hpp"
#include "plant/parameter.hpp"

namespace seatbench::damper {

// the unit of the command column, named by its header: command_v (volts) or command_a
// (amperes); the model's command input takes the number as it is (its "V" reads as A)
enum class CommandUnit { kVolt, kAmpere };

struct PeakForcePoint {
  double amplitude_m = 0.0;     // stroke amplitude of the sine, > 0
  double frequency_hz = 0.0;    // > 0
  double command = 0.0;         // in the file's unit, >= 0
  double peak_force_n = 0.0;    // published peak force, > 0
  std::optional<double> velocity_m_per_s;  // published peak velocity, checked against 2π f A
  std::size_t line = 0;         // the file's line (1-based)
  double PeakVelocity() const;  // 2π f A
};

struct PeakForcePoints {
  std::string source;  // the file
  CommandUnit unit = CommandUnit::kVolt;
  std::string command_column;  // "command_v" or "command_a"
  std::vector<PeakForcePoint> points;
};

// a given peak velocity farther than this (relative) from 2π f A is refused: the test is then
// no sine of that amplitude and frequency
inline constexpr double kPeakVelocityTolerance = 0.02;

// Reads the columns amplitude_m, frequency_hz, command_v or command_a, peak_force_n and
// optionally velocity_m_per_s (io/csv.hpp: '#' comments, quoted fields). Throws
// std::invalid_argument "<path>: line N: …" naming the row and column for a missing column, a
// command column whose unit is not named ("command", "command_ma", …), a cell that is not a
// finite number, a negative or zero amplitude, frequency or peak force, a negative command, a
// peak velocity off 2π f A; and for fewer than 2 points.
PeakForcePoints ReadPeakForcePoints(const std::string& path);

// "V" or "A"
std::string_view CommandUnitSymbol(CommandUnit unit);

// thrown when the policy refuses an underdetermined fit
struct UnderdeterminedFit : std::invalid_argument {
  using std::invalid_argument::invalid_argument;
};

enum class UnderdeterminedPolicy {
  kPrior,   // hold what the points do not determine at the scaled prior, and say which
  kRefuse,  // throw instead, naming what is not determined
};

struct PointsFitOptions {
  UnderdeterminedPolicy underdetermined = UnderdeterminedPolicy::kPrior;
  LeastSquaresOptions solver{.pso = {.swarm_size = 12, .iterations = 30}, .refine_lm = true, .initial = {}};
  int samples_per_period = 200;  // of the simulated steady cycle
  double settle_periods = 3.0;   // simulated before the measured cycle (hysteresis transients)
  void Validate() const;
};

// one point with the fit's peak force
struct PointResidual {
  PeakForcePoint point;
  double prior_peak_force_n = 0.0;  // the scaled prior's
  double model_peak_force_n = 0.0;  // the fit's
  double ErrorPct() const { return 100.0 * (model_peak_force_n / point.peak_force_n - 1.0); }
};

struct PointsFit {
  std::string model;        // the registry name
  std::string prior;        // the shape prior's name
  double prior_scale = 1.0;  // s
  DamperModelParams params;  // the fitted damper
  double phi_max_v = 0.0;    // its phi_max_v: the points' highest command (the prior's when that is 0)
  std::vector<FittedParam> free;  // the freed point parameters, value ± standard error
  std::vector<std::string> held;  // the model's point parameters held at the scaled prior
  bool regularised() const { return !held.empty(); }
  std::string held_by_design;     // what a point fit never frees (the scaled prior's always)
  std::vector<PointResidual> residuals;
  double rms_error_pct = 0.0;
  double max_abs_error_pct = 0.0;
  FitStats stats;
  std::string validation_error;  // why params are not a usable damper; empty when they are
};

// the peak force (half the peak-to-peak force of the steady cycle) of `model` driven by
// x = A sin(2π f t) at the constant command `command`
double SteadyPeakForce(const DamperModelParams& model, double amplitude_m, double frequency_hz, double command,
                       const PointsFitOptions& options = {});

// the prior of a model: its registry defaults ("tanh" → the paper's Table 1), with its name
struct ShapePrior {
  std::string name;
  DamperModelParams params;
};
// throws std::invalid_argument when `model` has no point fit
ShapePrior DefaultShapePrior(std::string_view model);

// fits the prior's model to the points; throws std::invalid_argument when the policy refuses
// an underdetermined fit or the model has no point fit. Deterministic for a uniform stream.
PointsFit FitPeakForcePoints(const PeakForcePoints& points, const ShapePrior& prior,
                             const PointsFitOptions& options, const Uniform01Fn& uniform01,
                             const ParallelMapFn& map = {});

}  // namespace seatbench::damper

namespace seatbench::plant {
template <>
struct EnumNames<damper::UnderdeterminedPolicy> {
  static constexpr std::pair<damper::UnderdeterminedPolicy, std::string_view> kTable[] = {
      {damper::UnderdeterminedPolicy::kPrior, "prior"}, {damper::UnderdeterminedPolicy::kRefuse, "refuse"}};
};
}  // namespace seatbench::plant
