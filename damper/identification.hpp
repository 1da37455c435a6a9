#pragma once
// Identification of the modified hyperbolic tangent MR damper from rig data (paper eq. 26
// and Table 1; docs/model.md §3.4).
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
#include "damper/rig_fit.hpp"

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

// eq. 7 including the offset f0 (what a rig measures)
double RigForce(const TanhVoltageParams& p, double x_m, double xd_m_per_s,
                double xdd_m_per_s2) noexcept;

// the model force at every sample of `s` (Table 1 model at each sample's field voltage, the
// command through CommandTrack with p.phi_max_v and p.eta_per_s; or one parameter set)
std::vector<double> ModelForce(const MrDamperParams& p, const RigSeries& s,
                               NegativeCommand negative = NegativeCommand::kClamp);
std::vector<double> ModelForce(const TanhVoltageParams& p, const RigSeries& s);

// the data-scaled default bounds for a set of samples, with F_span = max|F − mean F|,
// x_span = max|x − mean x|, v = max|ẋ|, a = max|ẍ|:
//   k_d [0, 3 F_span/x_span] (docs/model.md §3.5: every curve ≥ 0), c_po [0, 3 F_span/v], m_f [0, F_span/a],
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

// throws std::invalid_argument on unusable data or options; deterministic for a given
// uniform stream (voltages are fitted in increasing order)
IdentificationResult Identify(const std::vector<RigSeries>& data, const IdentifyOptions& options,
                              const Uniform01Fn& uniform01, const IdentifyProgressFn& progress = {});

}  // namespace seatbench::damper
