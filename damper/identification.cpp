#include "damper/identification.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numeric>
#include <sstream>
#include <stdexcept>
#include <unsupported/Eigen/NonLinearOptimization>

#include "damper/tanh.hpp"

namespace seatbench::damper {

namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();
constexpr std::size_t kCurves = 5;  // k_d, c_po, m_f, f_y, lambda2
constexpr std::array<std::size_t, kCurves> kCurveParam{0, 1, 2, 3, 5};  // in TanhVoltageParams
constexpr std::size_t kLambda1 = 4;
constexpr std::size_t kF0 = 6;

double Sign(double v) { return v > 0.0 ? 1.0 : (v < 0.0 ? -1.0 : 0.0); }

// Eq. 26 over a set of samples. The parameter vector holds each curve's values at K voltage
// nodes (K = 1: one constant voltage), then λ1 and f0:
//   θ = [k_d(K), c_po(K), m_f(K), f_y(K), λ2(K), λ1, f0]
// and a curve at sample i is Σ_j L_j(φ_i) θ_curve,j with the Lagrange basis L of the nodes.
class TanhProblem {
 public:
  TanhProblem(const std::vector<const RigSeries*>& data, std::vector<double> nodes)
      : nodes_(std::move(nodes)), k_(static_cast<Eigen::Index>(nodes_.size())) {
    std::size_t n = 0;
    for (const RigSeries* s : data) n += s->size();
    x_.resize(static_cast<Eigen::Index>(n));
    xd_.resize(x_.size());
    xdd_.resize(x_.size());
    sgn_.resize(x_.size());
    f_.resize(x_.size());
    Eigen::ArrayXd phi(x_.size());
    Eigen::Index i = 0;
    for (const RigSeries* s : data) {
      for (std::size_t j = 0; j < s->size(); ++j, ++i) {
        x_[i] = s->x_m[j];
        xd_[i] = s->xd_m_per_s[j];
        xdd_[i] = s->xdd_m_per_s2[j];
        sgn_[i] = Sign(s->xdd_m_per_s2[j]);
        f_[i] = s->force_n[j];
        phi[i] = s->phi_v[j];
      }
    }
    if (k_ > 1) {
      basis_.resize(x_.size(), k_);
      for (Eigen::Index j = 0; j < k_; ++j) {
        Eigen::ArrayXd l = Eigen::ArrayXd::Ones(x_.size());
        for (Eigen::Index m = 0; m < k_; ++m) {
          if (m != j) l *= (phi - nodes_[m]) / (nodes_[j] - nodes_[m]);
        }
        basis_.col(j) = l.matrix();
      }
    }
  }

  Eigen::Index Nodes() const { return k_; }
  Eigen::Index Dims() const { return static_cast<Eigen::Index>(kCurves) * k_ + 2; }
  Eigen::Index Samples() const { return x_.size(); }
  Eigen::Index Lambda1Index() const { return static_cast<Eigen::Index>(kCurves) * k_; }
  Eigen::Index F0Index() const { return Lambda1Index() + 1; }
  // index in θ of TanhVoltageParams field `param` at node `node`
  Eigen::Index Index(std::size_t param, Eigen::Index node) const {
    if (param == kLambda1) return Lambda1Index();
    if (param == kF0) return F0Index();
    const auto curve = static_cast<Eigen::Index>(
        std::find(kCurveParam.begin(), kCurveParam.end(), param) - kCurveParam.begin());
    return curve * k_ + node;
  }

  // eq. 26 (the PSO objective): one allocation-free pass over the samples
  double Sse(const Eigen::VectorXd& th) const {
    const double lambda1 = th[Lambda1Index()];
    const double f0 = th[F0Index()];
    std::array<double, kCurves> c{};
    for (std::size_t j = 0; j < kCurves; ++j) c[j] = th[static_cast<Eigen::Index>(j) * k_];
    double sse = 0.0;
    for (Eigen::Index i = 0; i < Samples(); ++i) {
      if (k_ > 1) {
        for (std::size_t j = 0; j < kCurves; ++j) {
          c[j] = basis_.row(i).dot(th.segment(static_cast<Eigen::Index>(j) * k_, k_));
        }
      }
      const double model = f0 + c[0] * x_[i] + c[1] * xd_[i] + c[2] * xdd_[i] +
                           c[3] * Tanh((xd_[i] + lambda1 * sgn_[i]) * c[4]);
      sse += (model - f_[i]) * (model - f_[i]);
    }
    return sse;
  }

  // residuals model − measured
  void Residuals(const Eigen::VectorXd& th, Eigen::VectorXd& r) const {
    Eigen::ArrayXd u, t;
    r = (Model(th, u, t) - f_).matrix();
  }

  // ∂(model − measured)/∂θ
  void Jacobian(const Eigen::VectorXd& th, Eigen::MatrixXd& jac) const {
    Eigen::ArrayXd u, t;
    Model(th, u, t);
    const Eigen::ArrayXd fy = Curve(th, 3);
    const Eigen::ArrayXd lambda2 = Curve(th, 4);
    const double lambda1 = th[Lambda1Index()];
    const Eigen::ArrayXd sech2 = 1.0 - t.square();
    const std::array<Eigen::ArrayXd, kCurves> partial{
        x_, xd_, xdd_, t, fy * sech2 * (xd_ + lambda1 * sgn_)};
    jac.resize(Samples(), Dims());
    for (std::size_t c = 0; c < kCurves; ++c) {
      for (Eigen::Index j = 0; j < k_; ++j) {
        const Eigen::Index col = static_cast<Eigen::Index>(c) * k_ + j;
        if (k_ == 1) {
          jac.col(col) = partial[c].matrix();
        } else {
          jac.col(col) = (partial[c] * basis_.col(j).array()).matrix();
        }
      }
    }
    jac.col(Lambda1Index()) = (fy * sech2 * lambda2 * sgn_).matrix();
    jac.col(F0Index()).setOnes();
  }

  const Eigen::ArrayXd& x() const { return x_; }
  const Eigen::ArrayXd& xd() const { return xd_; }
  const Eigen::ArrayXd& xdd() const { return xdd_; }
  const Eigen::ArrayXd& f() const { return f_; }

 private:
  Eigen::ArrayXd Curve(const Eigen::VectorXd& th, Eigen::Index c) const {
    if (k_ == 1) return Eigen::ArrayXd::Constant(Samples(), th[c]);
    return (basis_ * th.segment(c * k_, k_)).array();
  }
  // the eq. 7 force; u is the tanh argument and t = tanh(u)
  Eigen::ArrayXd Model(const Eigen::VectorXd& th, Eigen::ArrayXd& u, Eigen::ArrayXd& t) const {
    const double lambda1 = th[Lambda1Index()];
    const double f0 = th[F0Index()];
    if (k_ == 1) {
      // one voltage: scalar coefficients, no per-sample curves
      u = (xd_ + lambda1 * sgn_) * th[4];
      t = u.tanh();
      return f0 + th[0] * x_ + th[1] * xd_ + th[2] * xdd_ + th[3] * t;
    }
    u = (xd_ + lambda1 * sgn_) * Curve(th, 4);
    t = u.tanh();
    return f0 + Curve(th, 0) * x_ + Curve(th, 1) * xd_ + Curve(th, 2) * xdd_ + Curve(th, 3) * t;
  }

  std::vector<double> nodes_;
  Eigen::Index k_;
  Eigen::ArrayXd x_, xd_, xdd_, sgn_, f_;
  Eigen::MatrixXd basis_;
};

// Eigen's MINPACK-style LM over the free entries of θ
struct LmFunctor {
  using Scalar = double;
  enum { InputsAtCompileTime = Eigen::Dynamic, ValuesAtCompileTime = Eigen::Dynamic };
  using InputType = Eigen::VectorXd;
  using ValueType = Eigen::VectorXd;
  using JacobianType = Eigen::MatrixXd;

  const TanhProblem& problem;
  Eigen::VectorXd base;
  std::vector<Eigen::Index> free;

  Eigen::VectorXd Full(const Eigen::VectorXd& xf) const {
    Eigen::VectorXd th = base;
    th(free) = xf;
    return th;
  }
  int inputs() const { return static_cast<int>(free.size()); }
  int values() const { return static_cast<int>(problem.Samples()); }
  int operator()(const Eigen::VectorXd& xf, Eigen::VectorXd& fvec) const {
    problem.Residuals(Full(xf), fvec);
    return 0;
  }
  int df(const Eigen::VectorXd& xf, Eigen::MatrixXd& fjac) const {
    Eigen::MatrixXd jac;
    problem.Jacobian(Full(xf), jac);
    fjac = jac(Eigen::all, free);
    return 0;
  }
};

const char* LmStatusText(Eigen::LevenbergMarquardtSpace::Status s) {
  using namespace Eigen::LevenbergMarquardtSpace;
  switch (s) {
    case RelativeReductionTooSmall:
      return "converged (relative reduction)";
    case RelativeErrorTooSmall:
      return "converged (relative step)";
    case RelativeErrorAndReductionTooSmall:
      return "converged (step and reduction)";
    case CosinusTooSmall:
      return "converged (gradient orthogonal)";
    case TooManyFunctionEvaluation:
      return "stopped at the evaluation limit";
    case FtolTooSmall:
    case XtolTooSmall:
    case GtolTooSmall:
      return "stopped (tolerance at machine precision)";
    default:
      return "failed";
  }
}

struct FitOutcome {
  Eigen::VectorXd theta;
  Eigen::MatrixXd covariance;  // of θ; 0 rows for fixed or bound parameters, +inf unconstrained
  FitStats stats;
};

std::string BoundName(const TanhProblem& problem, Eigen::Index index,
                      const std::vector<double>& nodes) {
  for (std::size_t p = 0; p < TanhVoltageParams::kCount; ++p) {
    for (Eigen::Index j = 0; j < problem.Nodes(); ++j) {
      if (problem.Index(p, j) != index) continue;
      std::string name(TanhVoltageParams::kNames[p]);
      if (problem.Nodes() > 1 && p != kLambda1 && p != kF0) {
        char buf[32];
        std::snprintf(buf, sizeof buf, "@%.3g V", nodes[static_cast<std::size_t>(j)]);
        name += buf;
      }
      return name;
    }
  }
  return "?";
}

// s²(JᵀJ)⁻¹ over the given parameters (columns scaled to unit norm first); a direction
// with a negligible eigenvalue gives +inf variance to the parameters it involves
Eigen::MatrixXd Covariance(const TanhProblem& problem, const Eigen::VectorXd& th, double sse,
                           const std::vector<Eigen::Index>& active) {
  const Eigen::Index d = problem.Dims();
  Eigen::MatrixXd cov = Eigen::MatrixXd::Zero(d, d);
  const auto p = static_cast<Eigen::Index>(active.size());
  if (p == 0) return cov;
  Eigen::MatrixXd jac;
  problem.Jacobian(th, jac);
  Eigen::MatrixXd ja = jac(Eigen::all, active);
  Eigen::VectorXd scale = ja.colwise().norm().transpose();
  for (Eigen::Index i = 0; i < p; ++i) scale[i] = scale[i] > 0.0 ? scale[i] : 1.0;
  ja = ja * scale.cwiseInverse().asDiagonal();
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(ja.transpose() * ja);
  const Eigen::VectorXd& lambda = eig.eigenvalues();
  const double dof = static_cast<double>(std::max<Eigen::Index>(1, problem.Samples() - p));
  const double s2 = sse / dof;
  Eigen::MatrixXd inv = Eigen::MatrixXd::Zero(p, p);
  std::vector<bool> unbounded(static_cast<std::size_t>(p), false);
  const double floor = 1e-13 * lambda.maxCoeff();
  for (Eigen::Index k = 0; k < p; ++k) {
    const Eigen::VectorXd v = eig.eigenvectors().col(k);
    if (lambda[k] <= floor) {
      for (Eigen::Index i = 0; i < p; ++i) {
        if (std::abs(v[i]) > 1e-3) unbounded[static_cast<std::size_t>(i)] = true;
      }
      continue;
    }
    inv += v * v.transpose() / lambda[k];
  }
  inv = s2 * scale.cwiseInverse().asDiagonal() * inv * scale.cwiseInverse().asDiagonal();
  for (Eigen::Index i = 0; i < p; ++i) {
    for (Eigen::Index j = 0; j < p; ++j) cov(active[i], active[j]) = inv(i, j);
    if (unbounded[static_cast<std::size_t>(i)]) cov(active[i], active[i]) = kInfinity;
  }
  return cov;
}

FitOutcome Fit(const TanhProblem& problem, const Eigen::VectorXd& lower,
               const Eigen::VectorXd& upper, const std::vector<double>& nodes,
               const IdentifyOptions& options, const Uniform01Fn& uniform01,
               std::string_view stage, const IdentifyProgressFn& progress) {
  const Eigen::Index d = problem.Dims();
  FitOutcome out;
  out.stats.samples = static_cast<std::size_t>(problem.Samples());
  const PsoProgressFn pso_progress =
      progress ? PsoProgressFn([&](const PsoProgress& p) { progress(stage, p); }) : PsoProgressFn();
  const PsoResult pso = MinimizePso([&](const Eigen::VectorXd& th) { return problem.Sse(th); },
                                    lower, upper, options.pso, uniform01, pso_progress);
  out.theta = pso.best;
  out.stats.pso_sse = pso.best_value;
  out.stats.sse = pso.best_value;
  out.stats.pso_iterations = pso.iterations;
  out.stats.evaluations = pso.evaluations;

  std::vector<bool> fixed(static_cast<std::size_t>(d));
  for (Eigen::Index i = 0; i < d; ++i) fixed[static_cast<std::size_t>(i)] = lower[i] == upper[i];
  std::vector<bool> on_bound(static_cast<std::size_t>(d), false);
  if (options.refine_lm) {
    // active set: a parameter that leaves its box is fixed at the bound and the rest refitted
    Eigen::VectorXd th = pso.best;
    std::string note;
    bool clean = false;
    for (Eigen::Index round = 0; round <= d && !clean; ++round) {
      LmFunctor functor{problem, th, {}};
      for (Eigen::Index i = 0; i < d; ++i) {
        if (!fixed[static_cast<std::size_t>(i)] && !on_bound[static_cast<std::size_t>(i)]) {
          functor.free.push_back(i);
        }
      }
      if (functor.free.empty()) break;
      Eigen::VectorXd xf = th(functor.free);
      Eigen::LevenbergMarquardt<LmFunctor> lm(functor);
      lm.parameters.maxfev = 200 * (static_cast<Eigen::Index>(functor.free.size()) + 1);
      lm.parameters.ftol = 1e-12;
      lm.parameters.xtol = 1e-12;
      const auto status = lm.minimize(xf);
      note = LmStatusText(status);
      Eigen::VectorXd candidate = th;
      candidate(functor.free) = xf;
      clean = true;
      for (const Eigen::Index i : functor.free) {
        if (!std::isfinite(candidate[i])) candidate[i] = th[i];
        if (candidate[i] < lower[i] || candidate[i] > upper[i]) {
          candidate[i] = std::clamp(candidate[i], lower[i], upper[i]);
          on_bound[static_cast<std::size_t>(i)] = true;
          clean = false;
        }
      }
      th = candidate;
    }
    const double sse = problem.Sse(th);
    if (sse < out.stats.pso_sse) {
      out.theta = th;
      out.stats.sse = sse;
      out.stats.lm_accepted = true;
      out.stats.lm_note = note;
    } else {
      std::fill(on_bound.begin(), on_bound.end(), false);
      out.stats.lm_note = std::string(note) + "; no improvement on the PSO optimum, which is kept";
    }
  } else {
    out.stats.lm_note = "not run";
  }
  // parameters on a bound (from LM's active set or PSO's clamp) carry no standard error
  std::vector<Eigen::Index> active;
  for (Eigen::Index i = 0; i < d; ++i) {
    const bool bound = !fixed[static_cast<std::size_t>(i)] &&
                       (on_bound[static_cast<std::size_t>(i)] || out.theta[i] <= lower[i] ||
                        out.theta[i] >= upper[i]);
    if (bound) out.stats.at_bound.push_back(BoundName(problem, i, nodes));
    if (!fixed[static_cast<std::size_t>(i)] && !bound) active.push_back(i);
  }
  out.stats.free_params = active.size();
  out.covariance = Covariance(problem, out.theta, out.stats.sse, active);
  return out;
}

struct DataScale {
  double f_mean, f_span, x_span, v_max, a_max;
};

DataScale Scale(const std::vector<const RigSeries*>& data) {
  double sum = 0.0, x_sum = 0.0;
  std::size_t n = 0;
  for (const RigSeries* s : data) {
    for (std::size_t i = 0; i < s->size(); ++i) {
      sum += s->force_n[i];
      x_sum += s->x_m[i];
    }
    n += s->size();
  }
  if (n == 0) throw std::invalid_argument("identify: no samples");
  DataScale sc{sum / static_cast<double>(n), 0.0, 0.0, 0.0, 0.0};
  const double x_mean = x_sum / static_cast<double>(n);
  for (const RigSeries* s : data) {
    for (std::size_t i = 0; i < s->size(); ++i) {
      sc.f_span = std::max(sc.f_span, std::abs(s->force_n[i] - sc.f_mean));
      sc.x_span = std::max(sc.x_span, std::abs(s->x_m[i] - x_mean));
      sc.v_max = std::max(sc.v_max, std::abs(s->xd_m_per_s[i]));
      sc.a_max = std::max(sc.a_max, std::abs(s->xdd_m_per_s2[i]));
    }
  }
  if (!(sc.f_span > 0.0 && sc.x_span > 0.0 && sc.v_max > 0.0 && sc.a_max > 0.0)) {
    throw std::invalid_argument(
        "identify: the data need a varying force, displacement, velocity and acceleration");
  }
  return sc;
}

std::array<ParamBounds, TanhVoltageParams::kCount> BoundsFor(
    const std::vector<const RigSeries*>& data, const IdentifyOptions& options) {
  auto b = DefaultBounds(data);
  for (std::size_t p = 0; p < TanhVoltageParams::kCount; ++p) {
    const auto it = options.bounds.find(TanhVoltageParams::kNames[p]);
    if (it != options.bounds.end()) b[p] = it->second;
  }
  return b;
}

// the matrix that maps values at `phi` to the coefficients of their least-squares polynomial
// of degree `degree` (the pseudo-inverse of the Vandermonde matrix)
Eigen::MatrixXd PolyFitMatrix(const std::vector<double>& phi, int degree) {
  Eigen::MatrixXd v(static_cast<Eigen::Index>(phi.size()), degree + 1);
  for (std::size_t i = 0; i < phi.size(); ++i) {
    for (int k = 0; k <= degree; ++k) v(static_cast<Eigen::Index>(i), k) = std::pow(phi[i], k);
  }
  return v.colPivHouseholderQr().solve(
      Eigen::MatrixXd::Identity(static_cast<Eigen::Index>(phi.size()),
                                static_cast<Eigen::Index>(phi.size())));
}

// coefficients c = a·values with covariance a·cov·aᵀ; a coefficient that draws on an
// unconstrained value (infinite variance) is itself unconstrained
void MapCurve(const Eigen::MatrixXd& a, const Eigen::VectorXd& values, const Eigen::MatrixXd& cov,
              CurveFit& curve) {
  const Eigen::VectorXd c = a * values;
  Eigen::MatrixXd finite_cov = cov;
  std::vector<bool> unconstrained(static_cast<std::size_t>(a.rows()), false);
  for (Eigen::Index i = 0; i < cov.rows(); ++i) {
    if (std::isfinite(cov(i, i))) continue;
    finite_cov.row(i).setZero();
    finite_cov.col(i).setZero();
    for (Eigen::Index k = 0; k < a.rows(); ++k) {
      if (a(k, i) != 0.0) unconstrained[static_cast<std::size_t>(k)] = true;
    }
  }
  const Eigen::MatrixXd cc = a * finite_cov * a.transpose();
  for (Eigen::Index k = 0; k < 3; ++k) {
    const auto uk = static_cast<std::size_t>(k);
    curve.coeff[uk] = k < c.size() ? c[k] : 0.0;
    for (Eigen::Index l = 0; l < 3; ++l) {
      const auto ul = static_cast<std::size_t>(l);
      const bool inside = k < c.size() && l < c.size();
      const bool unbounded = inside && (unconstrained[uk] || unconstrained[ul]);
      curve.covariance[uk][ul] = unbounded ? kInfinity : (inside ? cc(k, l) : 0.0);
    }
    curve.std_error[uk] = std::sqrt(std::max(0.0, curve.covariance[uk][uk]));
  }
}

void SetTable1(IdentificationResult& r, double phi_max_v) {
  MrDamperParams& p = r.table1;
  const auto& c = r.curves;
  p.kd0_n_per_m = c[0].coeff[0];
  p.kd1_n_per_m_v = c[0].coeff[1];
  p.kd2_n_per_m_v2 = c[0].coeff[2];
  p.cpo0_n_s_per_m = c[1].coeff[0];
  p.cpo1_n_s_per_m_v = c[1].coeff[1];
  p.cpo2_n_s_per_m_v2 = c[1].coeff[2];
  p.mf0_kg = c[2].coeff[0];
  p.mf1_kg_per_v = c[2].coeff[1];
  p.mf2_kg_per_v2 = c[2].coeff[2];
  p.fy0_n = c[3].coeff[0];
  p.fy1_n_per_v = c[3].coeff[1];
  p.fy2_n_per_v2 = c[3].coeff[2];
  p.lambda2_0_s_per_m = c[4].coeff[0];
  p.lambda2_1_s_per_m_v = c[4].coeff[1];
  p.lambda2_2_s_per_m_v2 = c[4].coeff[2];
  p.lambda1_m_per_s = r.lambda1_m_per_s;
  p.f0_n = r.f0_n;
  p.phi_max_v = phi_max_v;
  p.include_offset_force = false;
  try {
    p.Validate();
  } catch (const std::invalid_argument& e) {
    r.validation_error = e.what();
  }
}

std::string VoltageLabel(double phi) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g V", phi);
  return buf;
}

void IdentifyPerVoltage(const std::vector<RigSeries>& data, const IdentifyOptions& options,
                        const Uniform01Fn& uniform01, const IdentifyProgressFn& progress,
                        IdentificationResult& r) {
  // files sorted by voltage, grouped within the tolerance of the group's first file
  std::vector<std::size_t> order(data.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return data[a].MeanVoltage() < data[b].MeanVoltage();
  });
  std::vector<std::vector<const RigSeries*>> groups;
  double group_start = 0.0;
  for (const std::size_t i : order) {
    const double v = data[i].MeanVoltage();
    if (groups.empty() || v - group_start > options.voltage_tolerance_v) {
      groups.emplace_back();
      group_start = v;
    }
    groups.back().push_back(&data[i]);
  }

  std::vector<double> phis;
  for (const auto& g : groups) {
    const TanhProblem problem(g, {0.0});
    const auto bounds = BoundsFor(g, options);
    Eigen::VectorXd lower(problem.Dims()), upper(problem.Dims());
    for (std::size_t p = 0; p < TanhVoltageParams::kCount; ++p) {
      lower[problem.Index(p, 0)] = bounds[p].lower;
      upper[problem.Index(p, 0)] = bounds[p].upper;
    }
    VoltageFit fit;
    double weighted = 0.0;
    std::size_t n = 0;
    for (const RigSeries* s : g) {
      fit.sources.push_back(s->source);
      weighted += s->MeanVoltage() * static_cast<double>(s->size());
      n += s->size();
    }
    fit.phi_v = weighted / static_cast<double>(n);
    fit.bounds = bounds;
    const FitOutcome outcome =
        Fit(problem, lower, upper, {fit.phi_v}, options, uniform01, VoltageLabel(fit.phi_v), progress);
    for (std::size_t p = 0; p < TanhVoltageParams::kCount; ++p) {
      const Eigen::Index i = problem.Index(p, 0);
      fit.params[p] = outcome.theta[i];
      fit.std_error[p] = std::sqrt(outcome.covariance(i, i));
    }
    fit.stats = outcome.stats;
    std::vector<double> measured, model;
    for (const RigSeries* s : g) {
      measured.insert(measured.end(), s->force_n.begin(), s->force_n.end());
      const auto m = ModelForce(fit.params, *s);
      model.insert(model.end(), m.begin(), m.end());
    }
    fit.quality = CompareForces(measured, model);
    phis.push_back(fit.phi_v);
    r.voltages.push_back(std::move(fit));
  }

  // Table 1: each curve least-squares fitted over voltage
  const auto count = static_cast<Eigen::Index>(r.voltages.size());
  r.degree = static_cast<int>(std::min<Eigen::Index>(2, count - 1));
  const Eigen::MatrixXd a = PolyFitMatrix(phis, r.degree);
  for (std::size_t c = 0; c < kCurves; ++c) {
    Eigen::VectorXd values(count);
    Eigen::MatrixXd cov = Eigen::MatrixXd::Zero(count, count);
    for (Eigen::Index g = 0; g < count; ++g) {
      const VoltageFit& f = r.voltages[static_cast<std::size_t>(g)];
      values[g] = f.params[kCurveParam[c]];
      cov(g, g) = f.std_error[kCurveParam[c]] * f.std_error[kCurveParam[c]];
    }
    r.curves[c].name = TanhVoltageParams::kNames[kCurveParam[c]];
    MapCurve(a, values, cov, r.curves[c]);
  }
  // λ1 and f0: constants, the mean over the voltages
  double l1 = 0.0, l1_var = 0.0, f0 = 0.0, f0_var = 0.0;
  for (const VoltageFit& f : r.voltages) {
    l1 += f.params.lambda1_m_per_s;
    l1_var += f.std_error.lambda1_m_per_s * f.std_error.lambda1_m_per_s;
    f0 += f.params.f0_n;
    f0_var += f.std_error.f0_n * f.std_error.f0_n;
  }
  const double g = static_cast<double>(count);
  r.lambda1_m_per_s = l1 / g;
  r.lambda1_std_error = std::sqrt(l1_var) / g;
  r.f0_n = f0 / g;
  r.f0_std_error = std::sqrt(f0_var) / g;
}

void IdentifyDirect(const std::vector<RigSeries>& data, const IdentifyOptions& options,
                    const Uniform01Fn& uniform01, const IdentifyProgressFn& progress,
                    IdentificationResult& r) {
  std::vector<double> phi;
  std::vector<const RigSeries*> all;
  for (const RigSeries& s : data) {
    phi.insert(phi.end(), s.phi_v.begin(), s.phi_v.end());
    all.push_back(&s);
  }
  std::sort(phi.begin(), phi.end());
  std::size_t levels = 1;
  double level_start = phi.front();
  for (const double v : phi) {
    if (v - level_start > options.voltage_tolerance_v) {
      ++levels;
      level_start = v;
    }
  }
  if (levels < 2) {
    throw std::invalid_argument(
        "identify: direct mode needs data at two or more voltages; all samples are within " +
        std::to_string(options.voltage_tolerance_v) + " V of " + std::to_string(phi.front()) + " V");
  }
  const double lo = phi.front();
  const double hi = phi.back();
  r.nodes_v = levels >= 3 ? std::vector<double>{lo, 0.5 * (lo + hi), hi} : std::vector<double>{lo, hi};
  r.degree = static_cast<int>(r.nodes_v.size()) - 1;

  const TanhProblem problem(all, r.nodes_v);
  r.direct_bounds = BoundsFor(all, options);
  Eigen::VectorXd lower(problem.Dims()), upper(problem.Dims());
  for (std::size_t p = 0; p < TanhVoltageParams::kCount; ++p) {
    for (Eigen::Index j = 0; j < problem.Nodes(); ++j) {
      lower[problem.Index(p, j)] = r.direct_bounds[p].lower;
      upper[problem.Index(p, j)] = r.direct_bounds[p].upper;
    }
  }
  const FitOutcome outcome =
      Fit(problem, lower, upper, r.nodes_v, options, uniform01, "direct", progress);
  r.direct = outcome.stats;

  // node values → power-basis coefficients (exact interpolation of the nodes)
  const Eigen::MatrixXd a = PolyFitMatrix(r.nodes_v, r.degree);
  for (std::size_t c = 0; c < kCurves; ++c) {
    std::vector<Eigen::Index> idx;
    for (Eigen::Index j = 0; j < problem.Nodes(); ++j) idx.push_back(problem.Index(kCurveParam[c], j));
    r.curves[c].name = TanhVoltageParams::kNames[kCurveParam[c]];
    MapCurve(a, outcome.theta(idx), outcome.covariance(idx, idx), r.curves[c]);
  }
  r.lambda1_m_per_s = outcome.theta[problem.Lambda1Index()];
  r.lambda1_std_error =
      std::sqrt(outcome.covariance(problem.Lambda1Index(), problem.Lambda1Index()));
  r.f0_n = outcome.theta[problem.F0Index()];
  r.f0_std_error = std::sqrt(outcome.covariance(problem.F0Index(), problem.F0Index()));
}

}  // namespace

double CurveFit::StdErrorAt(double phi_v) const {
  const std::array<double, 3> b{1.0, phi_v, phi_v * phi_v};
  double var = 0.0;
  for (std::size_t k = 0; k < 3; ++k) {
    for (std::size_t l = 0; l < 3; ++l) {
      if (b[k] * b[l] == 0.0) continue;
      var += b[k] * covariance[k][l] * b[l];
    }
  }
  return std::sqrt(std::max(0.0, var));
}

double& TanhVoltageParams::operator[](std::size_t i) {
  std::array<double*, kCount> f{&k_d_n_per_m, &c_po_n_s_per_m,  &m_f_kg, &f_y_n,
                                &lambda1_m_per_s, &lambda2_s_per_m, &f0_n};
  return *f.at(i);
}

double TanhVoltageParams::operator[](std::size_t i) const {
  return const_cast<TanhVoltageParams&>(*this)[i];
}

TanhVoltageParams ParamsAtVoltage(const MrDamperParams& p, double phi_v) {
  const TanhCoefficients c = CoefficientsAt(p, phi_v);
  return {c.k_d_n_per_m, c.c_po_n_s_per_m, c.m_f_kg, c.f_y_n, p.lambda1_m_per_s, c.lambda2_s_per_m,
          p.f0_n};
}

double RigForce(const TanhVoltageParams& p, double x, double xd, double xdd) noexcept {
  return p.f0_n + p.k_d_n_per_m * x + p.c_po_n_s_per_m * xd + p.m_f_kg * xdd +
         p.f_y_n * Tanh((xd + p.lambda1_m_per_s * Sign(xdd)) * p.lambda2_s_per_m);
}

std::vector<double> ModelForce(const MrDamperParams& p, const RigSeries& s) {
  std::vector<double> f(s.size());
  for (std::size_t i = 0; i < s.size(); ++i) {
    f[i] = RigForce(ParamsAtVoltage(p, s.phi_v[i]), s.x_m[i], s.xd_m_per_s[i], s.xdd_m_per_s2[i]);
  }
  return f;
}

std::vector<double> ModelForce(const TanhVoltageParams& p, const RigSeries& s) {
  std::vector<double> f(s.size());
  for (std::size_t i = 0; i < s.size(); ++i) {
    f[i] = RigForce(p, s.x_m[i], s.xd_m_per_s[i], s.xdd_m_per_s2[i]);
  }
  return f;
}

FitQuality CompareForces(const std::vector<double>& measured, const std::vector<double>& model) {
  if (measured.size() != model.size()) throw std::invalid_argument("CompareForces: size mismatch");
  FitQuality q;
  q.samples = measured.size();
  if (measured.empty()) return q;
  const double n = static_cast<double>(measured.size());
  const double mean = std::accumulate(measured.begin(), measured.end(), 0.0) / n;
  double sse = 0.0, sst = 0.0;
  for (std::size_t i = 0; i < measured.size(); ++i) {
    const double e = measured[i] - model[i];
    sse += e * e;
    sst += (measured[i] - mean) * (measured[i] - mean);
    q.max_abs_error_n = std::max(q.max_abs_error_n, std::abs(e));
  }
  q.rmse_n = std::sqrt(sse / n);
  q.nrmse = sst > 0.0 ? std::sqrt(sse / sst) : kInfinity;
  q.r2 = sst > 0.0 ? 1.0 - sse / sst : -kInfinity;
  return q;
}

void IdentifyOptions::Validate() const {
  pso.Validate();
  if (!(voltage_tolerance_v >= 0.0 && std::isfinite(voltage_tolerance_v))) {
    throw std::invalid_argument("identify: voltage_tolerance_v must be a finite value >= 0");
  }
  if (!(phi_max_v >= 0.0 && phi_max_v <= 24.0)) {
    throw std::invalid_argument("identify: phi_max_v must be in [0, 24] V (0: from the data)");
  }
  for (const auto& [name, b] : bounds) {
    if (std::find(TanhVoltageParams::kNames.begin(), TanhVoltageParams::kNames.end(), name) ==
        TanhVoltageParams::kNames.end()) {
      std::string list;
      for (const auto n : TanhVoltageParams::kNames) list += (list.empty() ? "" : ", ") + std::string(n);
      throw std::invalid_argument("identify: unknown parameter '" + name + "' in a bound; known: " + list);
    }
    if (!(std::isfinite(b.lower) && std::isfinite(b.upper) && b.lower <= b.upper)) {
      std::ostringstream out;
      out << "identify: bound of " << name << " is [" << b.lower << ", " << b.upper
          << "]; it must be finite with lower <= upper";
      throw std::invalid_argument(out.str());
    }
  }
}

std::array<ParamBounds, TanhVoltageParams::kCount> DefaultBounds(
    const std::vector<const RigSeries*>& data) {
  const DataScale s = Scale(data);
  return {{{-s.f_span / s.x_span, 3.0 * s.f_span / s.x_span},
           {0.0, 3.0 * s.f_span / s.v_max},
           {0.0, s.f_span / s.a_max},
           {0.0, 2.0 * s.f_span},
           {0.0, 0.05 * s.v_max},
           {1.0 / s.v_max, 300.0 / s.v_max},
           {s.f_mean - s.f_span, s.f_mean + s.f_span}}};
}

IdentificationResult Identify(const std::vector<RigSeries>& data, const IdentifyOptions& options,
                              const Uniform01Fn& uniform01, const IdentifyProgressFn& progress) {
  options.Validate();
  if (data.empty()) throw std::invalid_argument("identify: no data");
  IdentificationResult r;
  bool varying = false;
  for (const RigSeries& s : data) {
    if (s.size() < 3) throw std::invalid_argument("identify: '" + s.source + "' has fewer than 3 samples");
    const auto [lo, hi] = std::minmax_element(s.phi_v.begin(), s.phi_v.end());
    if (*hi - *lo > options.voltage_tolerance_v) {
      varying = true;
      if (options.mode == IdentifyMode::kPerVoltage) {
        std::ostringstream out;
        out << "identify: '" << s.source << "' has a time-varying voltage (" << *lo << " to " << *hi
            << " V); per_voltage mode needs constant-voltage files (use mode direct or auto)";
        throw std::invalid_argument(out.str());
      }
    }
  }
  r.mode = options.mode == IdentifyMode::kAuto
               ? (varying ? IdentifyMode::kDirect : IdentifyMode::kPerVoltage)
               : options.mode;
  if (r.mode == IdentifyMode::kPerVoltage) {
    IdentifyPerVoltage(data, options, uniform01, progress, r);
  } else {
    IdentifyDirect(data, options, uniform01, progress, r);
  }
  double phi_max = options.phi_max_v;
  if (phi_max <= 0.0) {
    for (const RigSeries& s : data) {
      phi_max = std::max(phi_max, *std::max_element(s.phi_v.begin(), s.phi_v.end()));
    }
    if (phi_max <= 0.0) phi_max = MrDamperParams{}.phi_max_v;
  }
  SetTable1(r, phi_max);
  return r;
}

}  // namespace seatbench::damper
