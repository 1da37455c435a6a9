#pragma once
// Fits of the modified Bouc–Wen (Spencer et al. 1997) and Bingham damper models to rig data,
// each with the command lag u̇ = −η(u − φ), and one summary form for every model's fit
// (the tanh model's own procedure: damper/identification.hpp) so `identify --model all` can
// rank them.
//
// bouc_wen: θ = (ln c0a, c0b, ln k0, ln c1a, c1b, k1, f0, ln αa, αb, ln γ, ln β, ln η) with
//   A = 301 and n = 2 fixed (the variants free n and add command-path rates, BoucWenVariant) (A, α, γ and β are redundant up to a scale of z: fixing A removes
//   that direction) and the preload written as a force offset f0 = −k1·x0. Voltage slopes ≥ 0
//   keep α, c0, c1 positive over every voltage. The internal state (z, y, u) is integrated by
//   RK4 between samples (stroke from the quintic through x, ẋ, ẍ of both samples, command
//   held), with as many equal substeps as the state's fastest rate needs (h·λ ≤ 1/2). The
//   internal displacement relaxes slowly ((c0 + c1)/k0: 6.5 s for Spencer's damper), so each
//   fitted series has its start y(0) − x(0) fitted too; a prediction starts at rest (y = x).
// bingham: θ = (f_c(0), f_c(φ_max), c_0(0), c_0(φ_max), f0, ln η), the curves linear in u
//   and ≥ 0 at both ends, hence over [0, φ_max]; u is the lagged command (CommandTrack).
// The force offset f0 is the rig's (load cell, gas preload): it is reported and added to the
// predicted force but not written into the plant damper's parameters (x0 = 0, f0_n = 0), as
// the tanh model's f0 is balanced by the static deflection (docs/model.md §1).
#include <string>
#include <vector>

#include "damper/damper_model_params.hpp"
#include "damper/identification.hpp"

namespace seatbench::damper {

struct FittedParam {
  std::string name;
  std::string unit;
  double value = 0.0;
  double std_error = 0.0;  // +inf: not constrained by the data; 0 when fixed or on a bound
  ParamBounds bounds{0.0, 0.0};
  bool on_bound = false;
  bool fixed = false;
};

struct ModelFit {
  std::string model;  // the damper registry's name: tanh, bouc_wen, bingham
  DamperModelParams params;  // the plant damper (offsets excluded)
  double offset_n = 0.0;     // the rig's force offset
  NegativeCommand negative_command = NegativeCommand::kClamp;
  std::vector<FittedParam> table;
  FitStats stats;
  std::string validation_error;  // why params are not a usable damper; empty when they are
};

// what a Bouc–Wen fit frees beyond the classic one: n in [1, 4]; the field's falling rate
// η− (eta_discharge) beside its rising rate η; a second command pole η2. Each added
// parameter is appended to θ, bounded like η where it is a rate.
struct BoucWenVariant {
  bool free_n = false;
  bool directional = false;
  bool second_pole = false;
};
// "bouc_wen", "bouc_wen_n", "bouc_wen_n_dir", "bouc_wen_n_lag2", "bouc_wen_n_dir_lag2"
std::string VariantName(const BoucWenVariant& v);

ModelFit FitBoucWen(const std::vector<RigSeries>& data, const IdentifyOptions& options,
                    const Uniform01Fn& uniform01, const IdentifyProgressFn& progress = {},
                    const BoucWenVariant& variant = {});
ModelFit FitBingham(const std::vector<RigSeries>& data, const IdentifyOptions& options,
                    const Uniform01Fn& uniform01, const IdentifyProgressFn& progress = {});
// the tanh identification in the same form (the table lists the Table 1 coefficients)
ModelFit TanhModelFit(const IdentificationResult& r, NegativeCommand negative);

// whether parameter `name` (or one of its points, "name@…") is in a fit's at_bound list
bool OnBound(std::string_view name, const std::vector<std::string>& at_bound);

// the force the rig would measure (offset included) at every sample of `s`
std::vector<double> PredictForce(const ModelFit& fit, const RigSeries& s);

// Akaike's information criterion of a least-squares fit with Gaussian residuals:
// n ln(SSE/n) + 2k
double Aic(double sse, std::size_t samples, std::size_t free_params);

}  // namespace seatbench::damper
