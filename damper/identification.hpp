#pragma once
// Identification of the modified hyperbolic tangent MR damper from rig data (paper eq. 26
// and Table 1; SPEC §3.4).
//
// per_voltage — the paper's procedure. At each test voltage the parameters
//   θ = (k_d, c_po, m_f, f_y, λ1, λ2, f0) minimise eq. 26, Σ (F_meas − F_model)², with
//   F_model = f0 + k_d x + c_po ẋ + m_f ẍ + f_y tanh((ẋ + λ1 sgn(ẍ)) λ2) (eq. 7 with its
//   offset, as a load cell measures it): particle swarm optimisation within bounds, then
//   optionally Levenberg–Marquardt (Eigen's unsupported NonLinearOptimization module, MINPACK
//   lmder, analytic Jacobian) with the bounds kept by an active set (a parameter that leaves
//   its box is fixed at the bound and the rest refitted). Then each of k_d, c_po, m_f, f_y, λ2
//   is least-squares fitted as a quadratic in voltage (Table 1's form; lower degree with
//   fewer than three voltages) and λ1, f0 are averaged over the voltages (the paper takes
//   them as constants).
// direct — for data with a time-varying voltage. The five curves are quadratics (linear with
//   two voltage levels) in the field voltage u on [0, φ_max], parameterised by their Bernstein
//   coefficients (at 0, φ_max/2 and φ_max), and fitted together with λ1, f0 and the command
//   lag η to every sample at once, PSO then LM as above. Bounds on Bernstein coefficients hold
//   the curve over the whole of [0, φ_max], so m_f, c_po, f_y and λ2 stay ≥ 0 everywhere.
//   The field voltage is the command clamped into [0, φ_max] (or |φ| clamped, an option)
//   through the first-order lag u̇ = −η(u − φ) (CommandTrack); without the lag, u = φ.
//
// Standard errors are the usual s²(JᵀJ)⁻¹ at the optimum (white residuals assumed); a
// direction the data do not constrain shows as an infinite standard error.
#include <array>
#include <functional>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "damper/least_squares.hpp"
#include "damper/mr_damper_params.hpp"
#include "damper/pso.hpp"
#include "damper/rig_data.hpp"

namespace seatbench::damper {

// eq. 7's parameters at one voltage, in the paper's order of θ (eq. 26)
struct TanhVoltageParams {
  double k_d_n_per_m = 0.0;
  double c_po_n_s_per_m = 0.0;
  double m_f_kg = 0.0;
  double f_y_n = 0.0;
  double lambda1_m_per_s = 0.0;
  double lambda2_s_per_m = 0.0;
  double f0_n = 0.0;

  static constexpr std::size_t kCount = 7;
  static constexpr std::array<std::string_view, kCount> kNames{"k_d",     "c_po",    "m_f", "f_y",
                                                               "lambda1", "lambda2", "f0"};
  static constexpr std::array<std::string_view, kCount> kUnits{"N/m", "N*s/m", "kg", "N",
                                                               "m/s", "s/m",   "N"};
  double& operator[](std::size_t i);
  double operator[](std::size_t i) const;
};

// Table 1 curves and constants evaluated at φ (not clamped)
TanhVoltageParams ParamsAtVoltage(const MrDamperParams& p, double phi_v);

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

// eq. 7 including the offset f0 (what a rig measures)
double RigForce(const TanhVoltageParams& p, double x_m, double xd_m_per_s,
                double xdd_m_per_s2) noexcept;

// the model force at every sample of `s` (Table 1 model at each sample's field voltage, the
// command through CommandTrack with p.phi_max_v and p.eta_per_s; or one parameter set)
std::vector<double> ModelForce(const MrDamperParams& p, const RigSeries& s,
                               NegativeCommand negative = NegativeCommand::kClamp);
std::vector<double> ModelForce(const TanhVoltageParams& p, const RigSeries& s);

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
  void Validate() const;
};

// the data-scaled default bounds for a set of samples, with F_span = max|F − mean F|,
// x_span = max|x − mean x|, v = max|ẋ|, a = max|ẍ|:
//   k_d [0, 3 F_span/x_span] (SPEC §3.5: every curve ≥ 0), c_po [0, 3 F_span/v], m_f [0, F_span/a],
//   f_y [0, 2 F_span], λ1 [0, 0.05 v], λ2 [1/v, 300/v], f0 [mean F − F_span, mean F + F_span]
std::array<ParamBounds, TanhVoltageParams::kCount> DefaultBounds(
    const std::vector<const RigSeries*>& data);

struct VoltageFit {
  double phi_v = 0.0;
  std::vector<std::string> sources;
  TanhVoltageParams params;
  TanhVoltageParams std_error;  // +inf: not constrained by the data; 0: fixed or on a bound
  std::array<ParamBounds, TanhVoltageParams::kCount> bounds{};
  FitStats stats;
  FitQuality quality;  // of these parameters on this voltage's data
};

// p(φ) = coeff[2] φ² + coeff[1] φ + coeff[0]
struct CurveFit {
  std::string_view name;
  std::array<double, 3> coeff{};
  std::array<double, 3> std_error{};
  std::array<std::array<double, 3>, 3> covariance{};  // of coeff (+inf where unconstrained)

  double At(double phi_v) const { return (coeff[2] * phi_v + coeff[1]) * phi_v + coeff[0]; }
  // standard error of p(φ) from the coefficient covariance
  double StdErrorAt(double phi_v) const;
};

struct IdentificationResult {
  IdentifyMode mode = IdentifyMode::kPerVoltage;  // as resolved
  std::vector<VoltageFit> voltages;               // per_voltage
  int degree = 2;                                 // of the voltage curves
  std::array<CurveFit, 5> curves{};               // k_d, c_po, m_f, f_y, lambda2
  double lambda1_m_per_s = 0.0, lambda1_std_error = 0.0;
  double f0_n = 0.0, f0_std_error = 0.0;
  // direct: the voltages of the Bernstein points (0, φ_max/2, φ_max)
  std::vector<double> nodes_v;
  bool lag = false;
  double eta_per_s = 0.0, eta_std_error = 0.0;  // 0: no lag fitted
  bool eta_on_bound = false;
  std::array<ParamBounds, TanhVoltageParams::kCount> direct_bounds{};
  FitStats direct;
  // the curves as a damper parameter set (phi_max_v from the options or the data; eta_per_s)
  MrDamperParams table1;
  std::string validation_error;  // why table1 is not a usable damper; empty when it is
};

// φ_max of a fit: the option's, else the 99.9th percentile of the commands (with kAbs, the
// larger of it and minus the 0.1th percentile), so a one-sample spike does not set it
double ResolvePhiMax(const std::vector<RigSeries>& data, const IdentifyOptions& options);

// stage: "1.50 V" per voltage or "direct"
using IdentifyProgressFn = std::function<void(std::string_view stage, const PsoProgress&)>;

// throws std::invalid_argument on unusable data or options; deterministic for a given
// uniform stream (voltages are fitted in increasing order)
IdentificationResult Identify(const std::vector<RigSeries>& data, const IdentifyOptions& options,
                              const Uniform01Fn& uniform01, const IdentifyProgressFn& progress = {});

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
