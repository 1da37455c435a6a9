#include "damper/model_fit.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "damper/rig_synth.hpp"
#include "plant/rk4.hpp"

namespace seatbench::damper {

namespace {

constexpr double kHysteresisA = 301.0;  // Bouc–Wen A, fixed (see the header)
constexpr double kHysteresisN = 2.0;
constexpr int kMaxSubsteps = 64;
// substep × the state's fastest rate (a bound, BoucWenDamper::FastestRate): RK4 is stable to
// 2.79; at 1 the recovery of a synthetic damper integrated 100 times finer is the same as at 0.5
constexpr double kSubstepRate = 1.0;

// the samples of several series in one run, with the command as the field sees it
struct RigSamples {
  RigSamples(const std::vector<const RigSeries*>& data, double phi_max_v, NegativeCommand negative)
      : track(data, phi_max_v, negative) {
    for (const RigSeries* s : data) {
      starts.push_back(x.size());
      x.insert(x.end(), s->x_m.begin(), s->x_m.end());
      xd.insert(xd.end(), s->xd_m_per_s.begin(), s->xd_m_per_s.end());
      xdd.insert(xdd.end(), s->xdd_m_per_s2.begin(), s->xdd_m_per_s2.end());
      f.insert(f.end(), s->force_n.begin(), s->force_n.end());
    }
  }
  std::size_t size() const { return x.size(); }
  CommandTrack track;
  std::vector<double> x, xd, xdd, f;
  std::vector<std::size_t> starts;  // first sample of each series
};

// Bouc–Wen force at every sample without the preload (x0 = 0 in p). The internal
// displacement y starts at x + y0_minus_x0[k] in series k (at x when not given) and at x after
// a gap: y relaxes with the slow time constant (c0 + c1)/k0, seconds for Spencer's damper, so
// a series that starts mid-test needs its own.
void BoucWenForces(const BoucWenParams& p, const RigSamples& s, const std::vector<double>& y0_minus_x0,
                   double* out) {
  const BoucWenDamper damper(p);
  BoucWenDamper::State state = BoucWenDamper::State::Zero();
  double w = 0.0;  // the second pole's output (the command without it)
  std::size_t series = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const double h = s.track.step_s[i];
    if (h == 0.0) {
      state = damper.RestState(s.x[i], s.track.phi[i]);
      w = s.track.phi[i];
      while (series + 1 < s.starts.size() && s.starts[series + 1] <= i) ++series;
      if (s.starts[series] == i && series < y0_minus_x0.size()) state[1] += y0_minus_x0[series];
    } else {
      const StrokeKinematics a{s.x[i - 1], s.xd[i - 1], s.xdd[i - 1]};
      const StrokeKinematics b{s.x[i], s.xd[i], s.xdd[i]};
      const double phi = s.track.phi[i - 1];
      if (!state.allFinite()) {  // diverged (parameters the swarm tries): no force from here on
        std::fill(out + i, out + s.size(), std::numeric_limits<double>::quiet_NaN());
        return;
      }
      const double want = std::ceil(h * damper.FastestRate(state, a.x, a.xd) / kSubstepRate);
      const int parts = want > 1.0 ? static_cast<int>(std::min(want, static_cast<double>(kMaxSubsteps))) : 1;
      const double sub = h / parts;
      const double w0 = w;
      for (int k = 0; k < parts; ++k) {
        const double t0 = k * sub;
        state = plant::Rk4Step<3>(state, sub, [&](const BoucWenDamper::State& q, double tau) {
          const auto [x, xd] = QuinticHermite(a, b, h, t0 + tau);
          return damper.Derivative(q, x, xd, damper.CommandStage(w0, phi, t0 + tau));
        });
      }
      w = damper.CommandStage(w0, phi, h);
    }
    out[i] = damper.Force(state, s.x[i], s.xd[i]);
  }
}

// Bingham force at every sample (f0_n included: 0 for a fitted damper)
void BinghamForces(const BinghamParams& p, const RigSamples& s, double* out) {
  const BinghamDamper damper(p);
  const std::vector<double> u = s.track.Filtered(p.eta_per_s);
  for (std::size_t i = 0; i < s.size(); ++i) out[i] = damper.Force(u[i], s.xd[i]);
}

struct ParamSpec {
  std::string name;
  std::string unit;
  bool log;  // fitted as ln(value)
  ParamBounds bounds;
};

// a model's force from its physical parameter values (offset excluded); throws
// std::invalid_argument for values the model rejects
using ForcesFn = std::function<void(const std::vector<double>& values, const RigSamples&, double*)>;

class ModelProblem final : public LeastSquaresProblem {
 public:
  ModelProblem(const std::vector<ParamSpec>& specs, std::size_t offset_index, const RigSamples& samples,
               ForcesFn forces)
      : specs_(specs), offset_(offset_index), samples_(samples), forces_(std::move(forces)) {}
  Eigen::Index Dims() const override { return static_cast<Eigen::Index>(specs_.size()); }
  Eigen::Index Samples() const override { return static_cast<Eigen::Index>(samples_.size()); }
  std::string ParamName(Eigen::Index i) const override { return specs_[static_cast<std::size_t>(i)].name; }
  std::vector<double> Values(const Eigen::VectorXd& th) const {
    std::vector<double> v(specs_.size());
    for (std::size_t i = 0; i < v.size(); ++i) {
      const double t = th[static_cast<Eigen::Index>(i)];
      v[i] = specs_[i].log ? std::exp(t) : t;
    }
    return v;
  }
  void Residuals(const Eigen::VectorXd& th, Eigen::VectorXd& r) const override {
    r.resize(Samples());
    const std::vector<double> v = Values(th);
    try {
      forces_(v, samples_, r.data());
    } catch (const std::invalid_argument&) {
      r.setConstant(std::numeric_limits<double>::infinity());
      return;
    }
    const Eigen::Map<const Eigen::VectorXd> f(samples_.f.data(), Samples());
    r.array() += v[offset_] - f.array();
  }

 private:
  const std::vector<ParamSpec>& specs_;
  std::size_t offset_;
  const RigSamples& samples_;
  ForcesFn forces_;
};

struct FitScale {
  double f_mean = 0.0, f_span = 0.0, x_span = 0.0, v_max = 0.0, phi_max = 0.0, eta_lo = 1.0, eta_hi = 1.0;
};

FitScale FitScaleOf(const std::vector<const RigSeries*>& data, const IdentifyOptions& options, double phi_max) {
  const auto b = DefaultBounds(data);  // f0's default bounds are mean ± span; c_po's is 3 span / v
  FitScale s;
  s.f_mean = 0.5 * (b[6].lower + b[6].upper);
  s.f_span = 0.5 * (b[6].upper - b[6].lower);
  s.v_max = 3.0 * s.f_span / b[1].upper;
  s.x_span = s.f_span / (b[0].upper / 3.0);
  s.phi_max = phi_max;
  double step = std::numeric_limits<double>::infinity();
  for (const RigSeries* r : data) step = std::min(step, NominalStep(*r));
  s.eta_lo = options.eta_bounds.lower;
  s.eta_hi = options.eta_bounds.upper > 0.0 ? options.eta_bounds.upper : std::numbers::pi / step;
  return s;
}

// PSO → LM → covariance over the specs; the outcome's values, standard errors and bounds in
// physical units
ModelFit FitModel(std::string model, const std::vector<ParamSpec>& specs, std::size_t offset_index,
                  const RigSamples& samples, const ForcesFn& forces, const std::vector<Eigen::VectorXd>& initial,
                  const IdentifyOptions& options, const Uniform01Fn& uniform01,
                  const IdentifyProgressFn& progress, std::vector<double>& values,
                  int fit_model_iterations = 0) {
  ModelProblem problem(specs, offset_index, samples, forces);
  const auto d = static_cast<Eigen::Index>(specs.size());
  Eigen::VectorXd lower(d), upper(d);
  for (std::size_t i = 0; i < specs.size(); ++i) {
    const ParamBounds& b = specs[i].bounds;
    lower[static_cast<Eigen::Index>(i)] = specs[i].log ? std::log(b.lower) : b.lower;
    upper[static_cast<Eigen::Index>(i)] = specs[i].log ? std::log(b.upper) : b.upper;
  }
  LeastSquaresOptions lsq;
  lsq.pso = options.pso;
  if (fit_model_iterations > 0) lsq.pso.iterations = fit_model_iterations;  // 0: the options'
  lsq.refine_lm = options.refine_lm;
  lsq.initial = initial;
  const PsoProgressFn pso_progress =
      progress ? PsoProgressFn([&](const PsoProgress& p) { progress(model, p); }) : PsoProgressFn();
  const FitOutcome out = FitLeastSquares(problem, lower, upper, lsq, uniform01, options.map, pso_progress);
  values = problem.Values(out.theta);
  ModelFit fit;
  fit.model = std::move(model);
  fit.negative_command = options.negative_command;
  fit.stats = out.stats;
  fit.offset_n = values[offset_index];
  for (std::size_t i = 0; i < specs.size(); ++i) {
    const auto k = static_cast<Eigen::Index>(i);
    const double se = std::sqrt(out.covariance(k, k));
    fit.table.push_back({specs[i].name, specs[i].unit, values[i], specs[i].log ? values[i] * se : se,
                         specs[i].bounds, out.on_bound[i], lower[k] == upper[k]});
  }
  return fit;
}

void Validated(ModelFit& fit) {
  try {
    std::visit([](const auto& p) { p.Validate(); }, fit.params);
  } catch (const std::invalid_argument& e) {
    fit.validation_error = e.what();
  }
}

// θ's layout: the 12 classic parameters, then the variant's (n, eta_discharge, eta2, in that
// order when present), then each series' y(0) − x(0)
struct BoucWenLayout {
  explicit BoucWenLayout(const BoucWenVariant& v) {
    std::size_t next = 12;
    if (v.free_n) n = next++;
    if (v.directional) eta_down = next++;
    if (v.second_pole) eta2 = next++;
    size = next;
  }
  static constexpr std::size_t kNone = static_cast<std::size_t>(-1);
  std::size_t n = kNone, eta_down = kNone, eta2 = kNone, size = 12;
};

BoucWenParams BoucWenOf(const std::vector<double>& v, double phi_max, const BoucWenLayout& at) {
  BoucWenParams p;
  p.c0a_n_s_per_m = v[0];
  p.c0b_n_s_per_m_v = v[1];
  p.k0_n_per_m = v[2];
  p.c1a_n_s_per_m = v[3];
  p.c1b_n_s_per_m_v = v[4];
  p.k1_n_per_m = v[5];
  p.x0_m = 0.0;
  p.alpha_a_n_per_m = v[7];
  p.alpha_b_n_per_m_v = v[8];
  p.gamma_per_m2 = v[9];
  p.beta_per_m2 = v[10];
  p.a = kHysteresisA;
  p.n = at.n != BoucWenLayout::kNone ? v[at.n] : kHysteresisN;
  p.eta_per_s = v[11];
  p.eta_discharge_per_s = at.eta_down != BoucWenLayout::kNone ? v[at.eta_down] : 0.0;
  p.eta2_per_s = at.eta2 != BoucWenLayout::kNone ? v[at.eta2] : 0.0;
  p.phi_max_v = phi_max;
  return p;
}

BinghamParams BinghamOf(const std::vector<double>& v, double phi_max) {
  BinghamParams p;
  p.fc0_n = v[0];
  p.fc1_n_per_v = (v[1] - v[0]) / phi_max;
  p.c00_n_s_per_m = v[2];
  p.c01_n_s_per_m_v = (v[3] - v[2]) / phi_max;
  p.f0_n = 0.0;
  p.eta_per_s = v[5];
  p.phi_max_v = phi_max;
  return p;
}

}  // namespace

std::string VariantName(const BoucWenVariant& v) {
  return std::string("bouc_wen") + (v.free_n ? "_n" : "") + (v.directional ? "_dir" : "") +
         (v.second_pole ? "_lag2" : "");
}

ModelFit FitBoucWen(const std::vector<RigSeries>& data, const IdentifyOptions& options,
                    const Uniform01Fn& uniform01, const IdentifyProgressFn& progress,
                    const BoucWenVariant& variant) {
  options.Validate();
  const auto all = SeriesPointers(data);
  const double phi_max = ResolvePhiMax(data, options);
  const FitScale s = FitScaleOf(all, options, phi_max);
  const double c = s.f_span / s.v_max;  // a damping that makes the whole force
  const double k = s.f_span / s.x_span;  // a stiffness that makes the whole force
  std::vector<ParamSpec> specs{
      {"c0a", "N*s/m", true, {0.01 * c, 10.0 * c}},
      {"c0b", "N*s/(m*V)", false, {0.0, 10.0 * c / phi_max}},
      {"k0", "N/m", true, {1e-4 * k, 3.0 * k}},
      {"c1a", "N*s/m", true, {c, 1000.0 * c}},
      {"c1b", "N*s/(m*V)", false, {0.0, 100.0 * c / phi_max}},
      {"k1", "N/m", false, {0.0, k}},
      {"f0", "N", false, {s.f_mean - s.f_span, s.f_mean + s.f_span}},
      {"alpha_a", "N/m", true, {1e-3 * k, 10.0 * k}},
      {"alpha_b", "N/(m*V)", false, {0.0, 10.0 * k / phi_max}},
      {"gamma", "1/m^2", true, {1e3, 1e9}},
      {"beta", "1/m^2", true, {1e3, 1e9}},
      {"eta", "1/s", true, {s.eta_lo, s.eta_hi}}};
  // Spencer's values, clamped into the box, seed one particle
  const BoucWenParams spencer;
  std::vector<double> start{spencer.c0a_n_s_per_m, spencer.c0b_n_s_per_m_v, spencer.k0_n_per_m,
                            spencer.c1a_n_s_per_m, spencer.c1b_n_s_per_m_v, spencer.k1_n_per_m,
                            s.f_mean,              spencer.alpha_a_n_per_m, spencer.alpha_b_n_per_m_v,
                            spencer.gamma_per_m2,  spencer.beta_per_m2,     spencer.eta_per_s};
  // the variant's parameters, each starting where it changes nothing: n = 2, the falling rate
  // at the rising one, the second pole near the highest rate (w ≈ φ)
  const BoucWenLayout layout(variant);
  if (variant.free_n) specs.push_back({"n", "", false, {1.0, 4.0}}), start.push_back(kHysteresisN);
  if (variant.directional) {
    specs.push_back({"eta_discharge", "1/s", true, {s.eta_lo, s.eta_hi}});
    start.push_back(spencer.eta_per_s);
  }
  if (variant.second_pole) {
    specs.push_back({"eta2", "1/s", true, {s.eta_lo, s.eta_hi}});
    start.push_back(0.5 * s.eta_hi);
  }
  Eigen::VectorXd initial(static_cast<Eigen::Index>(specs.size()));
  for (std::size_t i = 0; i < specs.size(); ++i) {
    initial[static_cast<Eigen::Index>(i)] = specs[i].log ? std::log(start[i]) : start[i];
  }
  // the internal displacement's start in each series
  const double x_span = s.f_span / k;
  std::vector<ParamSpec> all_specs = specs;
  for (std::size_t i = 0; i < data.size(); ++i) {
    all_specs.push_back({"y0_minus_x0#" + std::to_string(i + 1), "m", false, {-10.0 * x_span, 10.0 * x_span}});
  }
  Eigen::VectorXd start_point = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(all_specs.size()));
  start_point.head(initial.size()) = initial;
  std::vector<Eigen::VectorXd> starts{start_point};
  // a variant's swarm also starts from the classic fit (given, else fitted here; the added
  // parameters where they change nothing), so it fits at least as well as the model it extends
  std::map<std::string, double, std::less<>> from = options.start;
  if (from.empty() && (variant.free_n || variant.directional || variant.second_pole)) {
    for (const FittedParam& p : FitBoucWen(data, options, uniform01, progress, {}).table) from[p.name] = p.value;
  }
  if (!from.empty()) {
    if (variant.directional && !from.contains("eta_discharge") && from.contains("eta")) {
      from["eta_discharge"] = from.at("eta");
    }
    Eigen::VectorXd warm = start_point;
    for (std::size_t i = 0; i < all_specs.size(); ++i) {
      const auto it = from.find(all_specs[i].name);
      if (it == from.end() || (all_specs[i].log && !(it->second > 0.0))) continue;
      warm[static_cast<Eigen::Index>(i)] = all_specs[i].log ? std::log(it->second) : it->second;
    }
    starts.push_back(warm);
    // a second pole: also with the one pole split in two of the same total delay,
    // 1/η + 1/η2 = 1/η_classic with η2 = 3η (a pole near the highest rate changes nothing,
    // but leaves the least squares no slope toward a slower one)
    if (variant.second_pole && from.contains("eta") && from.at("eta") > 0.0) {
      const double eta = from.at("eta");
      warm[11] = std::log(std::clamp(4.0 / 3.0 * eta, s.eta_lo, s.eta_hi));
      warm[static_cast<Eigen::Index>(layout.eta2)] = std::log(std::clamp(4.0 * eta, s.eta_lo, s.eta_hi));
      if (variant.directional) warm[static_cast<Eigen::Index>(layout.eta_down)] = warm[11];
      starts.push_back(warm);
    }
  }
  const RigSamples samples(all, phi_max, options.negative_command);
  std::vector<double> values;
  ModelFit fit = FitModel(
      VariantName(variant), all_specs, 6, samples,
      [phi_max, layout](const std::vector<double>& v, const RigSamples& r, double* out) {
        BoucWenForces(BoucWenOf(v, phi_max, layout), r,
                      std::vector<double>(v.begin() + static_cast<std::ptrdiff_t>(layout.size), v.end()), out);
      },
      starts, options, uniform01, progress, values, options.bouc_wen_iterations);
  // two poles in series without a direction commute: eta names the slower one
  if (variant.second_pole && !variant.directional && values[layout.eta2] < values[11]) {
    std::swap(values[layout.eta2], values[11]);
    std::swap(fit.table[layout.eta2].value, fit.table[11].value);
    std::swap(fit.table[layout.eta2].std_error, fit.table[11].std_error);
    std::swap(fit.table[layout.eta2].on_bound, fit.table[11].on_bound);
  }
  fit.params = BoucWenOf(values, phi_max, layout);
  fit.table.push_back({"A", "", kHysteresisA, 0.0, {kHysteresisA, kHysteresisA}, false, true});
  if (!variant.free_n) fit.table.push_back({"n", "", kHysteresisN, 0.0, {kHysteresisN, kHysteresisN}, false, true});
  Validated(fit);
  return fit;
}

ModelFit FitBingham(const std::vector<RigSeries>& data, const IdentifyOptions& options,
                    const Uniform01Fn& uniform01, const IdentifyProgressFn& progress) {
  options.Validate();
  const auto all = SeriesPointers(data);
  const double phi_max = ResolvePhiMax(data, options);
  const FitScale s = FitScaleOf(all, options, phi_max);
  const double c = 3.0 * s.f_span / s.v_max;
  const std::vector<ParamSpec> specs{{"f_c@0 V", "N", false, {0.0, 2.0 * s.f_span}},
                                     {"f_c@phi_max", "N", false, {0.0, 2.0 * s.f_span}},
                                     {"c_0@0 V", "N*s/m", false, {0.0, c}},
                                     {"c_0@phi_max", "N*s/m", false, {0.0, c}},
                                     {"f0", "N", false, {s.f_mean - s.f_span, s.f_mean + s.f_span}},
                                     {"eta", "1/s", true, {s.eta_lo, s.eta_hi}}};
  Eigen::VectorXd initial(6);
  initial << 0.1 * s.f_span, 0.5 * s.f_span, 0.1 * c, 0.2 * c, s.f_mean, std::log(std::sqrt(s.eta_lo * s.eta_hi));
  const RigSamples samples(all, phi_max, options.negative_command);
  std::vector<double> values;
  ModelFit fit = FitModel(
      "bingham", specs, 4, samples,
      [phi_max](const std::vector<double>& v, const RigSamples& r, double* out) {
        BinghamForces(BinghamOf(v, phi_max), r, out);
      },
      {initial}, options, uniform01, progress, values);
  fit.params = BinghamOf(values, phi_max);
  Validated(fit);
  return fit;
}

ModelFit TanhModelFit(const IdentificationResult& r, NegativeCommand negative) {
  ModelFit fit;
  fit.model = "tanh";
  fit.params = r.table1;
  fit.offset_n = r.f0_n;
  fit.negative_command = negative;
  fit.stats = r.mode == IdentifyMode::kDirect ? r.direct : FitStats{};
  if (r.mode == IdentifyMode::kPerVoltage) {
    for (const VoltageFit& v : r.voltages) {
      fit.stats.samples += v.stats.samples;
      fit.stats.sse += v.stats.sse;
      fit.stats.free_params += v.stats.free_params;
      fit.stats.evaluations += v.stats.evaluations;
    }
  }
  auto on_bound = [&](std::string_view name) { return OnBound(name, fit.stats.at_bound); };
  static constexpr std::array<std::string_view, 3> kPower{"0", "1", "2"};
  for (const CurveFit& cv : r.curves) {
    for (std::size_t k = 0; k <= static_cast<std::size_t>(r.degree); ++k) {
      fit.table.push_back({std::string(cv.name) + "_" + std::string(kPower[k]), "", cv.coeff[k],
                           cv.std_error[k], {0.0, 0.0}, on_bound(cv.name), false});
    }
  }
  fit.table.push_back({"lambda1", "m/s", r.lambda1_m_per_s, r.lambda1_std_error, {0.0, 0.0}, on_bound("lambda1"), false});
  fit.table.push_back({"f0", "N", r.f0_n, r.f0_std_error, {0.0, 0.0}, on_bound("f0"), false});
  if (r.lag) fit.table.push_back({"eta", "1/s", r.eta_per_s, r.eta_std_error, {0.0, 0.0}, r.eta_on_bound, false});
  fit.validation_error = r.validation_error;
  return fit;
}

bool OnBound(std::string_view name, const std::vector<std::string>& at_bound) {
  for (const auto& b : at_bound) {
    if (b == name || (b.starts_with(name) && b.size() > name.size() && b[name.size()] == '@')) return true;
  }
  return false;
}

std::vector<double> PredictForce(const ModelFit& fit, const RigSeries& s) {
  if (const auto* tanh = std::get_if<MrDamperParams>(&fit.params)) {
    return ModelForce(*tanh, s, fit.negative_command);  // f0 included
  }
  const double phi_max = std::visit([](const auto& p) { return p.phi_max_v; }, fit.params);
  const RigSamples samples({&s}, phi_max, fit.negative_command);
  std::vector<double> f(s.size());
  if (const auto* bw = std::get_if<BoucWenParams>(&fit.params)) {
    BoucWenForces(*bw, samples, {}, f.data());  // y starts at x: the series' own start is unknown
  } else {
    BinghamForces(std::get<BinghamParams>(fit.params), samples, f.data());
  }
  for (double& v : f) v += fit.offset_n;
  return f;
}

double Aic(double sse, std::size_t samples, std::size_t free_params) {
  const double n = static_cast<double>(samples);
  return n * std::log(sse / n) + 2.0 * static_cast<double>(free_params);
}

}  // namespace seatbench::damper
