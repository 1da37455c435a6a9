#pragma once
// What every damper model's fit to rig data shares (the tanh identification,
// damper/identification.hpp, and the Bouc–Wen and Bingham fits, damper/model_fit.hpp): the
// command as the damper's field sees it, the series' nominal step, the fit's options and
// progress, φ_max of a fit, and the goodness of a fit.
#include <functional>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "damper/least_squares.hpp"
#include "damper/pso.hpp"
#include "damper/rig_data.hpp"

namespace seatbench::damper {

// what a command below 0 V does to the field (the driver's current): nothing (clamped to
// 0 V) or the same as its magnitude
enum class NegativeCommand { kClamp, kAbs };

// the command of a set of rig series as the damper's field sees it: clamped into [0, φ_max]
// (after |φ| for kAbs), then filtered by u̇ = −η(u − φ) with the command held between samples
// (exact for a held command: u ← φ + (u − φ)·e^(−η·dt), dt the series' nominal step); a
// time gap (a step above 1.5 nominal steps) or a new series restarts the filter settled at the
// sample's command. η = 0: no lag.
struct CommandTrack {
  CommandTrack(const std::vector<const RigSeries*>& data, double phi_max_v, NegativeCommand negative);
  std::vector<double> phi;      // the clamped command
  std::vector<double> step_s;   // nominal step before each sample (0: a restart)
  std::vector<double> Filtered(double eta_per_s) const;
};

// &data[i] for every i
std::vector<const RigSeries*> SeriesPointers(const std::vector<RigSeries>& data);

// the nominal sample step of a series: the reader's rate, else the median step
double NominalStep(const RigSeries& s);

// goodness of fit: NRMSE = RMSE / std(F_meas) (so R² = 1 − NRMSE²), max |error|
struct FitQuality {
  std::size_t samples = 0;
  double rmse_n = 0.0;
  double nrmse = 0.0;
  double r2 = 0.0;
  double max_abs_error_n = 0.0;
};
FitQuality CompareForces(const std::vector<double>& measured, const std::vector<double>& model);

struct ParamBounds {
  double lower;
  double upper;
};

enum class IdentifyMode { kAuto, kPerVoltage, kDirect };

struct IdentifyOptions {
  IdentifyMode mode = IdentifyMode::kAuto;  // auto: direct when any file's voltage varies
  // the swarm stops early once its best improved by less than 1e-5 (relative) over 50
  // iterations: LM finishes the job
  PsoOptions pso = [] {
    PsoOptions p;
    p.stall_iterations = 50;
    p.stall_tolerance = 1e-5;
    return p;
  }();
  // PSO iterations of the Bouc–Wen fit (model_fit.hpp): an evaluation integrates the
  // hysteresis, 10–20 times a tanh evaluation; its swarm starts with Spencer's damper as one
  // particle and LM refines the best
  int bouc_wen_iterations = 75;
  bool refine_lm = true;
  double voltage_tolerance_v = 0.02;  // files within this of each other are one test voltage
  // bounds by parameter name (TanhVoltageParams::kNames) overriding the data-scaled
  // defaults; lower == upper fixes a parameter
  std::map<std::string, ParamBounds, std::less<>> bounds;
  // of the fitted damper; 0: the 99.9th percentile of the commands (a one-sample spike does
  // not set it)
  double phi_max_v = 0.0;
  bool lag = true;  // fit the command lag η (direct mode)
  ParamBounds eta_bounds{1.0, 0.0};  // 1/s; upper 0: π × the sample rate
  NegativeCommand negative_command = NegativeCommand::kClamp;
  ParallelMapFn map;  // evaluates PSO swarms and Jacobian columns (results do not depend on it)
  // one more particle at these values by parameter name (a fit this one extends: a Bouc–Wen
  // variant starts from the classic fit); names the model does not have are ignored
  std::map<std::string, double, std::less<>> start;
  void Validate() const;
};

// φ_max of a fit: the option's, else the 99.9th percentile of the commands (with kAbs, the
// larger of it and minus the 0.1th percentile), so a one-sample spike does not set it
double ResolvePhiMax(const std::vector<RigSeries>& data, const IdentifyOptions& options);

// stage: "1.50 V" per voltage or "direct"
using IdentifyProgressFn = std::function<void(std::string_view stage, const PsoProgress&)>;

}  // namespace seatbench::damper

namespace seatbench::plant {
template <>
struct EnumNames<damper::IdentifyMode> {
  static constexpr std::pair<damper::IdentifyMode, std::string_view> kTable[] = {
      {damper::IdentifyMode::kAuto, "auto"},
      {damper::IdentifyMode::kDirect, "direct"},
      {damper::IdentifyMode::kPerVoltage, "per_voltage"}};
};
template <>
struct EnumNames<damper::NegativeCommand> {
  static constexpr std::pair<damper::NegativeCommand, std::string_view> kTable[] = {
      {damper::NegativeCommand::kAbs, "abs"}, {damper::NegativeCommand::kClamp, "clamp"}};
};
}  // namespace seatbench::plant
