#include "damper/model_fit.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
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
  std::size_t series = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const double h = s.track.step_s[i];
    if (h == 0.0) {
      state = damper.RestState(s.x[i], s.track.phi[i]);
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
      for (int k = 0; k < parts; ++k) {
        const double t0 = k * sub;
        state = plant::Rk4Step<3>(state, sub, [&](const BoucWenDamper::State& q, double tau) {
          const auto [x, xd] = QuinticHermite(a, b, h, t0 + tau);
          return damper.Derivative(q, x, xd, phi);
        });
      }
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
                  const RigSamples& samples, const ForcesFn& forces, const Eigen::VectorXd& initial,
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
  lsq.initial = {initial};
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

BoucWenParams BoucWenOf(const std::vector<double>& v, double phi_max) {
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
  p.n = kHysteresisN;
  p.eta_per_s = v[11];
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

ModelFit FitBoucWen(const std::vector<RigSeries>& data, const IdentifyOptions& options,
                    const Uniform01Fn& uniform01, const IdentifyProgressFn& progress) {
  options.Validate();
  const auto all = SeriesPointers(data);
  const double phi_max = ResolvePhiMax(data, options);
  const FitScale s = FitScaleOf(all, options, phi_max);
  const double c = s.f_span / s.v_max;  // a damping that makes the whole force
  const double k = s.f_span / s.x_span;  // a stiffness that makes the whole force
  const std::vector<ParamSpec> specs{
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
  const std::vector<double> start{spencer.c0a_n_s_per_m, spencer.c0b_n_s_per_m_v, spencer.k0_n_per_m,
                                  spencer.c1a_n_s_per_m, spencer.c1b_n_s_per_m_v, spencer.k1_n_per_m,
                                  s.f_mean,              spencer.alpha_a_n_per_m, spencer.alpha_b_n_per_m_v,
                                  spencer.gamma_per_m2,  spencer.beta_per_m2,     spencer.eta_per_s};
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
  const RigSamples samples(all, phi_max, options.negative_command);
  std::vector<double> values;
  ModelFit fit = FitModel(
      "bouc_wen", all_specs, 6, samples,
      [phi_max, n = specs.size()](const std::vector<double>& v, const RigSamples& r, double* out) {
        BoucWenForces(BoucWenOf(v, phi_max), r, std::vector<double>(v.begin() + static_cast<std::ptrdiff_t>(n), v.end()), out);
      },
      start_point, options, uniform01, progress, values, options.bouc_wen_iterations);
  fit.params = BoucWenOf(values, phi_max);
  fit.table.push_back({"A", "", kHysteresisA, 0.0, {kHysteresisA, kHysteresisA}, false, true});
  fit.table.push_back({"n", "", kHysteresisN, 0.0, {kHysteresisN, kHysteresisN}, false, true});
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
      initial, options, uniform01, progress, values);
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
