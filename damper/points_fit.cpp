#include "damper/points_fit.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <limits>
#include <sstream>
#include <numbers>
#include <stdexcept>
#include <type_traits>

#include "damper/rig_synth.hpp"
#include "io/csv.hpp"
#include "io/format.hpp"

namespace seatbench::damper {

namespace {

using io::CsvWhere;
using io::FormatNumber;

constexpr const char* kCommandColumns[] = {"command_v", "command_a"};

// the header's command-like columns that name no unit this reader knows
std::vector<std::string> UnnamedCommandColumns(const std::vector<std::string>& header) {
  std::vector<std::string> out;
  for (const std::string& h : header) {
    if (!h.starts_with("command")) continue;
    if (h == kCommandColumns[0] || h == kCommandColumns[1]) continue;
    out.push_back(h);
  }
  return out;
}

// ---- the point parameters of each model -------------------------------------------------

// the factors on the scaled prior: yield force at command 0 and at the highest command,
// viscous damping at both, tanh's λ2, and (tanh, whose curves are quadratic) the yield force
// and the viscous damping half way; a half-way factor that is not free is NaN (the prior's
// shape between the ends)
enum Factor : std::size_t { kYield0, kYield1, kViscous0, kViscous1, kSteepness, kYieldMid, kViscousMid, kFactorCount };
using Factors = std::array<double, kFactorCount>;

// p(φ) = q2 φ² + q1 φ + q0 through its values at 0, φ_m/2 and φ_m multiplied by f0, fm, f1
void ScaleThree(double& q2, double& q1, double& q0, double phi_m, double f0, double fm, double f1) {
  const double h = 0.5 * phi_m;
  const double d0 = f0 * q0, dm = fm * (q2 * h * h + q1 * h + q0), d1 = f1 * (4.0 * q2 * h * h + 2.0 * q1 * h + q0);
  q2 = (d1 - 2.0 * dm + d0) / (2.0 * h * h);
  q1 = (dm - d0 - q2 * h * h) / h;
  q0 = d0;
}

// p(φ) = q2 φ² + q1 φ + q0 with its ends at 0 and φ_m multiplied by f0 and f1, the shape
// between them kept (linear when the prior's ends coincide)
void ScaleEnds(double& q2, double& q1, double& q0, double phi_m, double f0, double f1) {
  if (f0 == f1 || phi_m <= 0.0) {
    q2 *= f0;
    q1 *= f0;
    q0 *= f0;
    return;
  }
  const double e0 = q0, e1 = q2 * phi_m * phi_m + q1 * phi_m + q0;
  const double d0 = f0 * e0, d1 = f1 * e1;
  if (std::abs(e1 - e0) > 1e-9 * std::max(std::abs(e0), std::abs(e1))) {
    const double ratio = (d1 - d0) / (e1 - e0);
    q2 *= ratio;
    q1 *= ratio;
  } else {
    q2 = 0.0;
    q1 = (d1 - d0) / phi_m;
  }
  q0 = d0;
}

// p(φ) = a + b φ with its ends at 0 and φ_m multiplied by f0 and f1
void ScaleEndsLinear(double& a, double& b, double phi_m, double f0, double f1) {
  double q2 = 0.0;
  ScaleEnds(q2, b, a, phi_m, f0, f1);
}

struct ModelLayout {
  std::string yield, viscous;  // the names of the curves in reports
  std::string yield_unit, viscous_unit;
  bool steepness = false;      // has λ2
  bool quadratic = false;      // its curves are quadratics in the command (three points each)
  std::string held_by_design;  // what always stays the scaled prior's
};

// tanh (eq. 7, Table 1)
struct TanhPoints {
  using Params = MrDamperParams;
  static ModelLayout Layout() {
    return {"f_y", "c_po", "N", "N*s/m", true, true, "k_d and m_f (scaled by s), lambda1, f0 (scaled), eta_per_s"};
  }
  // every force coefficient by s, the command axis from [0, prior φ_max] onto [0, φ_m]
  static Params Map(Params p, double s, double phi_m) {
    const double r = phi_m > 0.0 ? p.phi_max_v / phi_m : 1.0;
    for (double* c : {&p.kd2_n_per_m_v2, &p.cpo2_n_s_per_m_v2, &p.mf2_kg_per_v2, &p.fy2_n_per_v2}) *c *= s * r * r;
    for (double* c : {&p.kd1_n_per_m_v, &p.cpo1_n_s_per_m_v, &p.mf1_kg_per_v, &p.fy1_n_per_v}) *c *= s * r;
    for (double* c : {&p.kd0_n_per_m, &p.cpo0_n_s_per_m, &p.mf0_kg, &p.fy0_n, &p.f0_n}) *c *= s;
    p.lambda2_2_s_per_m_v2 *= r * r;
    p.lambda2_1_s_per_m_v *= r;
    if (phi_m > 0.0) p.phi_max_v = phi_m;
    return p;
  }
  static Params Apply(Params p, const Factors& f, double phi_m) {
    if (std::isnan(f[kYieldMid])) {
      ScaleEnds(p.fy2_n_per_v2, p.fy1_n_per_v, p.fy0_n, phi_m, f[kYield0], f[kYield1]);
    } else {
      ScaleThree(p.fy2_n_per_v2, p.fy1_n_per_v, p.fy0_n, phi_m, f[kYield0], f[kYieldMid], f[kYield1]);
    }
    if (std::isnan(f[kViscousMid])) {
      ScaleEnds(p.cpo2_n_s_per_m_v2, p.cpo1_n_s_per_m_v, p.cpo0_n_s_per_m, phi_m, f[kViscous0], f[kViscous1]);
    } else {
      ScaleThree(p.cpo2_n_s_per_m_v2, p.cpo1_n_s_per_m_v, p.cpo0_n_s_per_m, phi_m, f[kViscous0], f[kViscousMid],
                 f[kViscous1]);
    }
    ScaleEnds(p.lambda2_2_s_per_m_v2, p.lambda2_1_s_per_m_v, p.lambda2_0_s_per_m, phi_m, f[kSteepness],
              f[kSteepness]);
    return p;
  }
  // the curves' values at the ends (factor order), of the scaled prior
  static Factors Ends(const Params& p, double phi_m) {
    const TanhCoefficients a = CoefficientsAt(p, 0.0), b = CoefficientsAt(p, phi_m), m = CoefficientsAt(p, 0.5 * phi_m);
    return {a.f_y_n, b.f_y_n, a.c_po_n_s_per_m, b.c_po_n_s_per_m, a.lambda2_s_per_m, m.f_y_n, m.c_po_n_s_per_m};
  }
};

// a model whose yield and viscous terms are both linear in the command, a + b φ
template <class P, double P::*kYieldA, double P::*kYieldB, double P::*kViscousA, double P::*kViscousB>
struct LinearPoints {
  using Params = P;
  static Params Apply(Params p, const Factors& f, double phi_m) {
    ScaleEndsLinear(p.*kYieldA, p.*kYieldB, phi_m, f[kYield0], f[kYield1]);
    ScaleEndsLinear(p.*kViscousA, p.*kViscousB, phi_m, f[kViscous0], f[kViscous1]);
    return p;
  }
  static Factors Ends(const Params& p, double phi_m) {
    return {p.*kYieldA, p.*kYieldA + p.*kYieldB * phi_m, p.*kViscousA, p.*kViscousA + p.*kViscousB * phi_m,
            0.0, 0.0, 0.0};
  }
};

// Bingham: f_c + c_0 ẋ
struct BinghamPoints : LinearPoints<BinghamParams, &BinghamParams::fc0_n, &BinghamParams::fc1_n_per_v,
                                    &BinghamParams::c00_n_s_per_m, &BinghamParams::c01_n_s_per_m_v> {
  static ModelLayout Layout() {
    return {"f_c", "c_0", "N", "N*s/m", false, false, "eta_per_s; f0 = 0 (peak forces carry no offset)"};
  }
  static Params Map(Params p, double s, double phi_m) {
    const double r = phi_m > 0.0 ? p.phi_max_v / phi_m : 1.0;
    for (double* c : {&p.fc0_n, &p.c00_n_s_per_m}) *c *= s;
    p.f0_n = 0.0;  // an offset is the rig's, not the plant damper's (as identify writes it)
    for (double* c : {&p.fc1_n_per_v, &p.c01_n_s_per_m_v}) *c *= s * r;
    if (phi_m > 0.0) p.phi_max_v = phi_m;
    return p;
  }
};

// modified Bouc–Wen: α and c0 of the filtered command; c1, k0, k1 scaled with s only
struct BoucWenPoints : LinearPoints<BoucWenParams, &BoucWenParams::alpha_a_n_per_m, &BoucWenParams::alpha_b_n_per_m_v,
                                    &BoucWenParams::c0a_n_s_per_m, &BoucWenParams::c0b_n_s_per_m_v> {
  static ModelLayout Layout() {
    return {"alpha", "c0", "N/m", "N*s/m", false, false,
            "c1, k0, k1 (scaled by s), gamma, beta, A, n, eta_per_s; x0 = 0 (peak forces carry no offset)"};
  }
  static Params Map(Params p, double s, double phi_m) {
    const double r = phi_m > 0.0 ? p.phi_max_v / phi_m : 1.0;
    for (double* c : {&p.c0a_n_s_per_m, &p.k0_n_per_m, &p.c1a_n_s_per_m, &p.k1_n_per_m, &p.alpha_a_n_per_m}) *c *= s;
    for (double* c : {&p.c0b_n_s_per_m_v, &p.c1b_n_s_per_m_v, &p.alpha_b_n_per_m_v}) *c *= s * r;
    p.x0_m = 0.0;  // its force offset -k1 x0 is the rig's, not the plant damper's (as identify writes it)
    if (phi_m > 0.0) p.phi_max_v = phi_m;
    return p;
  }
};

template <class P>
struct PointsOf;
template <>
struct PointsOf<MrDamperParams> : TanhPoints {};
template <>
struct PointsOf<BinghamParams> : BinghamPoints {};
template <>
struct PointsOf<BoucWenParams> : BoucWenPoints {};

template <class P>
concept HasPointFit = requires { PointsOf<P>::Layout(); };

// the model's point functions, whichever alternative it is
struct PointModel {
  ModelLayout layout;
  std::function<DamperModelParams(const DamperModelParams&, double s, double phi_m)> map;
  std::function<DamperModelParams(const DamperModelParams&, const Factors&, double phi_m)> apply;
  std::function<Factors(const DamperModelParams&, double phi_m)> ends;
  double phi_max_v = 0.0;  // of the parameters it was made from
};

PointModel PointModelOf(const DamperModelParams& params) {
  return std::visit(
      [](const auto& p) -> PointModel {
        using P = std::decay_t<decltype(p)>;
        if constexpr (HasPointFit<P>) {
          using M = PointsOf<P>;
          return {M::Layout(),
                  [](const DamperModelParams& q, double s, double phi_m) { return DamperModelParams(M::Map(std::get<P>(q), s, phi_m)); },
                  [](const DamperModelParams& q, const Factors& f, double phi_m) {
                    return DamperModelParams(M::Apply(std::get<P>(q), f, phi_m));
                  },
                  [](const DamperModelParams& q, double phi_m) { return M::Ends(std::get<P>(q), phi_m); },
                  p.phi_max_v};
        } else {
          throw std::invalid_argument("the damper model '" + std::string(ModelName(DamperModelParams(p))) +
                                      "' has no fit to peak-force points");
        }
      },
      params);
}

// throws when the parameters are no damper (each model's Validate)
void ValidateModel(const DamperModelParams& params) {
  std::visit([](const auto& p) { p.Validate(); }, params);
}

// ---- the layout of the points --------------------------------------------------------------

struct CommandLevel {
  double command = 0.0;
  std::vector<double> velocities;  // distinct peak velocities (5 % apart)
};

std::vector<CommandLevel> Levels(const std::vector<PeakForcePoint>& points, double phi_m) {
  std::vector<CommandLevel> levels;
  const double tol = 1e-6 * std::max(1.0, phi_m);
  for (const PeakForcePoint& p : points) {
    auto it = std::find_if(levels.begin(), levels.end(),
                           [&](const CommandLevel& l) { return std::abs(l.command - p.command) <= tol; });
    if (it == levels.end()) {
      levels.push_back({p.command, {}});
      it = levels.end() - 1;
    }
    const double v = p.PeakVelocity();
    const bool known = std::any_of(it->velocities.begin(), it->velocities.end(),
                                   [&](double w) { return std::abs(w - v) <= 0.05 * std::max(w, v); });
    if (!known) it->velocities.push_back(v);
  }
  return levels;
}

// a freed point parameter: the factors it sets
struct FreeParam {
  std::string name, unit;
  std::vector<Factor> factors;
  ParamBounds bounds{0.0, 50.0};
};

// ---- the least-squares problem --------------------------------------------------------------

constexpr double kInvalidResidual = 1e3;  // a candidate that is no damper: 100000 % per point

class PointsProblem final : public LeastSquaresProblem {
 public:
  PointsProblem(const PeakForcePoints& points, const PointModel& model, const DamperModelParams& scaled,
                double phi_m, const std::vector<FreeParam>& free, const PointsFitOptions& options)
      : points_(points), model_(model), scaled_(scaled), phi_m_(phi_m), free_(free), options_(options) {}

  Eigen::Index Dims() const override { return static_cast<Eigen::Index>(free_.size()); }
  Eigen::Index Samples() const override { return static_cast<Eigen::Index>(points_.points.size()); }
  std::string ParamName(Eigen::Index i) const override { return free_[static_cast<std::size_t>(i)].name; }

  DamperModelParams At(const Eigen::VectorXd& th) const {
    Factors f;
    f.fill(1.0);
    f[kYieldMid] = f[kViscousMid] = std::numeric_limits<double>::quiet_NaN();
    for (std::size_t j = 0; j < free_.size(); ++j) {
      for (const Factor k : free_[j].factors) f[k] = th[static_cast<Eigen::Index>(j)];
    }
    return model_.apply(scaled_, f, phi_m_);
  }

  void Residuals(const Eigen::VectorXd& th, Eigen::VectorXd& r) const override {
    r.resize(Samples());
    const DamperModelParams params = At(th);
    try {
      ValidateModel(params);
      for (Eigen::Index i = 0; i < Samples(); ++i) {
        const PeakForcePoint& p = points_.points[static_cast<std::size_t>(i)];
        r[i] = SteadyPeakForce(params, p.amplitude_m, p.frequency_hz, p.command, options_) / p.peak_force_n - 1.0;
      }
    } catch (const std::invalid_argument&) {
      r.setConstant(kInvalidResidual);
    }
  }

 private:
  const PeakForcePoints& points_;
  const PointModel& model_;
  const DamperModelParams& scaled_;
  double phi_m_;
  const std::vector<FreeParam>& free_;
  const PointsFitOptions& options_;
};

std::string AtCommand(const std::string& curve, double command, CommandUnit unit) {
  return curve + "(" + FormatNumber(command, 4) + " " + std::string(CommandUnitSymbol(unit)) + ")";
}

}  // namespace

double PeakForcePoint::PeakVelocity() const { return 2.0 * std::numbers::pi * frequency_hz * amplitude_m; }

std::string_view CommandUnitSymbol(CommandUnit unit) { return unit == CommandUnit::kVolt ? "V" : "A"; }

PeakForcePoints ReadPeakForcePoints(const std::string& path) {
  std::istringstream in = io::OpenCsv(path);
  const std::vector<io::CsvColumnRequest> requests{{"amplitude_m", true},      {"frequency_hz", true},
                                                   {kCommandColumns[0], false}, {kCommandColumns[1], false},
                                                   {"peak_force_n", true},     {"velocity_m_per_s", false}};
  const io::CsvColumns c = io::ReadCsvColumns(in, path, requests, false);
  const std::string header_at = CsvWhere(path, c.header_line);
  PeakForcePoints out;
  out.source = path;
  const std::vector<std::string> unnamed = UnnamedCommandColumns(c.header);
  if (c.present[2] && c.present[3]) {
    throw std::invalid_argument(header_at + ": columns 'command_v' and 'command_a' both given; keep the one in the "
                                "unit of the test");
  }
  if (!c.present[2] && !c.present[3]) {
    if (!unnamed.empty()) {
      throw std::invalid_argument(header_at + ": column '" + io::Shorten(unnamed.front()) +
                                  "' does not name its unit: call it command_v (volts) or command_a (amperes)");
    }
    throw std::invalid_argument(header_at + ": no command column: expected command_v (volts) or command_a (amperes)");
  }
  out.unit = c.present[2] ? CommandUnit::kVolt : CommandUnit::kAmpere;
  out.command_column = kCommandColumns[c.present[2] ? 0 : 1];
  const std::vector<double>& command = c.values[c.present[2] ? 2 : 3];
  for (std::size_t i = 0; i < c.lines.size(); ++i) {
    PeakForcePoint p;
    p.amplitude_m = c.values[0][i];
    p.frequency_hz = c.values[1][i];
    p.command = command[i];
    p.peak_force_n = c.values[4][i];
    p.line = c.lines[i];
    const std::string at = CsvWhere(path, p.line);
    const auto require = [&](bool ok, const std::string& column, double value, const char* allowed) {
      if (!ok) {
        throw std::invalid_argument(at + ": column '" + column + "': " + FormatNumber(value, 6) + " must be " +
                                    allowed);
      }
    };
    require(p.amplitude_m > 0.0, "amplitude_m", p.amplitude_m, "> 0 (the sine's amplitude)");
    require(p.frequency_hz > 0.0, "frequency_hz", p.frequency_hz, "> 0");
    require(p.command >= 0.0, out.command_column, p.command, ">= 0");
    require(p.peak_force_n > 0.0, "peak_force_n", p.peak_force_n, "> 0");
    if (c.present[5]) {
      const double v = c.values[5][i], expected = p.PeakVelocity();
      if (!(std::abs(v - expected) <= kPeakVelocityTolerance * expected)) {
        throw std::invalid_argument(at + ": column 'velocity_m_per_s': " + FormatNumber(v, 6) + " m/s is not the "
                                    "peak velocity 2 pi f A = " + FormatNumber(expected, 6) + " m/s of a sine of " +
                                    FormatNumber(p.amplitude_m, 6) + " m at " + FormatNumber(p.frequency_hz, 6) +
                                    " Hz (within " + FormatNumber(100.0 * kPeakVelocityTolerance, 3) + " %)");
      }
      p.velocity_m_per_s = v;
    }
    out.points.push_back(p);
  }
  if (out.points.size() < 2) {
    throw std::invalid_argument(header_at + ": " + std::to_string(out.points.size()) +
                                " point(s) below the header; a fit needs at least 2");
  }
  return out;
}

void PointsFitOptions::Validate() const {
  solver.pso.Validate();
  if (samples_per_period < 20 || samples_per_period > 100000) {
    throw std::invalid_argument("points fit: samples_per_period = " + std::to_string(samples_per_period) +
                                " must be in [20, 100000]");
  }
  if (!(settle_periods >= 0.0 && settle_periods <= 100.0)) {
    throw std::invalid_argument("points fit: settle_periods = " + FormatNumber(settle_periods, 6) +
                                " must be in [0, 100]");
  }
}

double SteadyPeakForce(const DamperModelParams& model, double amplitude_m, double frequency_hz, double command,
                       const PointsFitOptions& options) {
  SynthExcitation e;
  e.kind = ExcitationKind::kSine;
  e.amplitude_m = amplitude_m;
  e.frequency_hz = frequency_hz;
  e.sample_rate_hz = frequency_hz * options.samples_per_period;
  e.duration_s = 1.0 / frequency_hz;
  e.warmup_s = options.settle_periods / frequency_hz;
  SynthVoltage v;
  v.levels_v = {command};
  v.step_s = e.duration_s + e.warmup_s + 1.0;
  const RandomSource none{[] { return 0.5; }, [] { return 0.0; }};  // a sine without noise draws nothing
  const RigSeries s = SynthesizeRig(model, e, v, SynthNoise{}, none);
  const auto [lo, hi] = std::minmax_element(s.force_n.begin(), s.force_n.end());
  return 0.5 * (*hi - *lo);
}

ShapePrior DefaultShapePrior(std::string_view model) {
  if (model == "tanh") return {"tanh defaults (the paper's Table 1)", MrDamperParams{}};
  if (model == "bingham") return {"bingham defaults (Table 1's f_y and c_po at 0 and 2.5 V)", BinghamParams{}};
  if (model == "bouc_wen") return {"bouc_wen defaults (Spencer 1997's prototype)", BoucWenParams{}};
  throw std::invalid_argument("the damper model '" + std::string(model) +
                              "' has no fit to peak-force points (tanh, bingham, bouc_wen have)");
}

PointsFit FitPeakForcePoints(const PeakForcePoints& points, const ShapePrior& prior, const PointsFitOptions& options,
                             const Uniform01Fn& uniform01, const ParallelMapFn& map) {
  options.Validate();
  if (points.points.size() < 2) throw std::invalid_argument(points.source + ": a fit needs at least 2 points");
  const PointModel model = PointModelOf(prior.params);
  const ModelLayout& layout = model.layout;
  PointsFit out;
  out.model = std::string(ModelName(prior.params));
  out.prior = prior.name;
  double phi_m = 0.0;
  for (const PeakForcePoint& p : points.points) phi_m = std::max(phi_m, p.command);
  const double phi_ends = phi_m > 0.0 ? phi_m : model.phi_max_v;
  out.phi_max_v = phi_ends;

  // the prior scaled as a whole: its peak force is linear in s, so s is the least-squares
  // factor of the relative errors, Σ r / Σ r² with r = prior / published
  const DamperModelParams mapped = model.map(prior.params, 1.0, phi_m);
  std::vector<double> unit_peak;
  double sum_r = 0.0, sum_r2 = 0.0;
  for (const PeakForcePoint& p : points.points) {
    unit_peak.push_back(SteadyPeakForce(mapped, p.amplitude_m, p.frequency_hz, p.command, options));
    const double r = unit_peak.back() / p.peak_force_n;
    sum_r += r;
    sum_r2 += r * r;
  }
  if (!(sum_r2 > 0.0) || !std::isfinite(sum_r2)) {
    throw std::invalid_argument(points.source + ": the prior '" + prior.name + "' gives no force at these points");
  }
  out.prior_scale = sum_r / sum_r2;
  const DamperModelParams scaled = model.map(prior.params, out.prior_scale, phi_m);

  // what the points' layout determines
  const std::vector<CommandLevel> levels = Levels(points.points, phi_m);
  std::size_t rich = 0;  // command levels with two peak velocities or more
  bool three = false;
  for (const CommandLevel& l : levels) {
    rich += l.velocities.size() >= 2 ? 1 : 0;
    three = three || l.velocities.size() >= 3;
  }
  const std::string y0 = AtCommand(layout.yield, 0.0, points.unit), y1 = AtCommand(layout.yield, phi_ends, points.unit);
  const std::string c0 = AtCommand(layout.viscous, 0.0, points.unit),
                    c1 = AtCommand(layout.viscous, phi_ends, points.unit);
  std::vector<FreeParam> free;
  std::vector<std::string> why;  // what each held parameter would need
  const Factors ends = model.ends(scaled, phi_ends);
  const std::string ym = AtCommand(layout.yield, 0.5 * phi_ends, points.unit),
                    cm = AtCommand(layout.viscous, 0.5 * phi_ends, points.unit);
  // a curve's ends (and, for a quadratic, its middle) from `given` levels that show it
  const auto curve = [&](std::size_t given, const std::string& name, const std::string& unit, const std::string& e0,
                         const std::string& mid, const std::string& e1, Factor f0, Factor fm, Factor f1,
                         const std::string& one_level, const std::string& second_level, const std::string& third_level) {
    const std::string u(CommandUnitSymbol(points.unit));
    const std::string values = FormatNumber(ends[f0], 4) + " " + unit + " at 0 " + u + ", " +
                               FormatNumber(ends[f1], 4) + " " + unit + " at " + FormatNumber(phi_ends, 4) + " " + u;
    if (given >= 3 && layout.quadratic) {
      free.push_back({e0, unit, {f0}});
      free.push_back({mid, unit, {fm}});
      free.push_back({e1, unit, {f1}});
      return;
    }
    if (given >= 2) {
      free.push_back({e0, unit, {f0}});
      free.push_back({e1, unit, {f1}});
    } else if (given == 1) {
      free.push_back({name, unit, {f0, f1}});
      out.held.push_back(e1 + "/" + e0 + " (the prior's ratio)");
      why.push_back(e1 + "/" + e0 + ": " + second_level);
    } else {
      out.held.push_back(name + " (the scaled prior's curve: " + values + ")");
      why.push_back(name + ": " + one_level);
      return;
    }
    if (layout.quadratic) {
      out.held.push_back(mid + " (the prior's shape between the ends)");
      why.push_back(mid + ": " + third_level);
    }
  };
  curve(levels.size(), layout.yield, layout.yield_unit, y0, ym, y1, kYield0, kYieldMid, kYield1, "a point",
        "points at a second command", "points at a third command");
  curve(rich, layout.viscous, layout.viscous_unit, c0, cm, c1, kViscous0, kViscousMid, kViscous1,
        "two peak velocities (amplitude or frequency) at one command", "two peak velocities at a second command", "two peak velocities at a third command");
  if (layout.steepness) {
    if (three && free.size() < points.points.size()) {
      free.push_back({"lambda2", "s/m", {kSteepness}, {0.02, 50.0}});
    } else {
      out.held.emplace_back("lambda2 (the prior's curve)");
      why.emplace_back("lambda2: three peak velocities at one command");
    }
  }
  if (free.size() > points.points.size()) {
    throw std::logic_error("points fit: more free parameters than points");  // the rules above prevent it
  }
  if (!out.held.empty() && options.underdetermined == UnderdeterminedPolicy::kRefuse) {
    std::string need;
    for (const std::string& w : why) need += (need.empty() ? "" : "; ") + w;
    throw UnderdeterminedFit(points.source + ": the " + std::to_string(points.points.size()) +
                                " points determine " + std::to_string(free.size()) + " of the " +
                                std::to_string(2 * (layout.quadratic ? 3 : 2) + (layout.steepness ? 1 : 0)) +
                                " point parameters of '" + out.model +
                                "'; not determined (each needs): " + need +
                                "; the fit was refused rather than held at the prior");
  }

  // the factors on the scaled prior, by PSO and LM
  PointsProblem problem(points, model, scaled, phi_m, free, options);
  const auto d = static_cast<Eigen::Index>(free.size());
  Eigen::VectorXd lower(d), upper(d);
  for (Eigen::Index j = 0; j < d; ++j) {
    lower[j] = free[static_cast<std::size_t>(j)].bounds.lower;
    upper[j] = free[static_cast<std::size_t>(j)].bounds.upper;
  }
  LeastSquaresOptions solver = options.solver;
  solver.initial.insert(solver.initial.begin(), Eigen::VectorXd::Ones(d));  // the scaled prior itself
  const FitOutcome fit = FitLeastSquares(problem, lower, upper, solver, uniform01, map);
  out.stats = fit.stats;
  out.params = problem.At(fit.theta);
  try {
    ValidateModel(out.params);
  } catch (const std::invalid_argument& e) {
    out.validation_error = e.what();
  }

  // the freed parameters in their units: factor × the scaled prior's value at that end
  const bool exact = points.points.size() == free.size();
  for (Eigen::Index j = 0; j < d; ++j) {
    const FreeParam& f = free[static_cast<std::size_t>(j)];
    const double base = ends[f.factors.front()];
    FittedParam p;
    p.name = f.name;
    p.unit = f.unit;
    p.value = fit.theta[j] * base;
    const double var = fit.covariance.rows() == d ? fit.covariance(j, j) : 0.0;
    // as many points as parameters leave no residual to estimate an error from
    p.std_error = exact ? std::numeric_limits<double>::quiet_NaN() : std::sqrt(std::max(var, 0.0)) * std::abs(base);
    p.bounds = {f.bounds.lower * base, f.bounds.upper * base};
    p.on_bound = fit.on_bound[static_cast<std::size_t>(j)];
    out.free.push_back(p);
  }
  out.held_by_design = layout.held_by_design;

  double sum2 = 0.0;
  for (std::size_t i = 0; i < points.points.size(); ++i) {
    const PeakForcePoint& p = points.points[i];
    PointResidual r{p, out.prior_scale * unit_peak[i],
                    SteadyPeakForce(out.params, p.amplitude_m, p.frequency_hz, p.command, options)};
    sum2 += r.ErrorPct() * r.ErrorPct();
    out.max_abs_error_pct = std::max(out.max_abs_error_pct, std::abs(r.ErrorPct()));
    out.residuals.push_back(r);
  }
  out.rms_error_pct = std::sqrt(sum2 / static_cast<double>(points.points.size()));
  return out;
}

}  // namespace seatbench::damper
