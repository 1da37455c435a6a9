#include "damper/identification.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <numeric>
#include <sstream>
#include <stdexcept>

#include "io/csv.hpp"
#include "damper/tanh.hpp"

namespace seatbench::damper {

namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();
constexpr std::size_t kCurves = 5;  // k_d, c_po, m_f, f_y, lambda2
constexpr std::array<std::size_t, kCurves> kCurveParam{0, 1, 2, 3, 5};  // in TanhVoltageParams
constexpr std::size_t kLambda1 = 4;
constexpr std::size_t kF0 = 6;

double Sign(double v) { return v > 0.0 ? 1.0 : (v < 0.0 ? -1.0 : 0.0); }

// Eq. 26 over a set of samples. The parameter vector holds each curve at K points, then λ1,
// f0 and, with the command lag, ln η:
//   θ = [k_d(K), c_po(K), m_f(K), f_y(K), λ2(K), λ1, f0 (, ln η)]
// K = 1: one constant voltage, the curve values themselves. K ≥ 2: the Bernstein coefficients
// of the curve's polynomial of degree K − 1 on [0, φ_max], evaluated at t = u/φ_max, u the
// field's voltage (the command, clamped, through the lag). Bernstein coefficients ≥ 0 make
// the curve ≥ 0 over the whole range, so the physical bounds hold between the points too.
class TanhProblem final : public LeastSquaresProblem {
 public:
  TanhProblem(const std::vector<const RigSeries*>& data, Eigen::Index points, double phi_max_v,
              bool lag, NegativeCommand negative)
      : k_(points), phi_max_(phi_max_v), lag_(lag), track_(data, phi_max_v, negative) {
    const auto n = static_cast<Eigen::Index>(track_.phi.size());
    x_.resize(n);
    xd_.resize(n);
    xdd_.resize(n);
    sgn_.resize(n);
    f_.resize(n);
    Eigen::Index i = 0;
    for (const RigSeries* s : data) {
      for (std::size_t j = 0; j < s->size(); ++j, ++i) {
        x_[i] = s->x_m[j];
        xd_[i] = s->xd_m_per_s[j];
        xdd_[i] = s->xdd_m_per_s2[j];
        sgn_[i] = Sign(s->xdd_m_per_s2[j]);
        f_[i] = s->force_n[j];
      }
    }
    if (k_ > 1 && !lag_) basis_ = BasisAt(Eigen::Map<const Eigen::ArrayXd>(track_.phi.data(), n));
  }

  Eigen::Index Points() const { return k_; }
  Eigen::Index Dims() const override { return static_cast<Eigen::Index>(kCurves) * k_ + (lag_ ? 3 : 2); }
  Eigen::Index Samples() const override { return x_.size(); }
  Eigen::Index Lambda1Index() const { return static_cast<Eigen::Index>(kCurves) * k_; }
  Eigen::Index F0Index() const { return Lambda1Index() + 1; }
  Eigen::Index EtaIndex() const { return F0Index() + 1; }  // with the lag
  // the voltage a point stands for (the Bernstein coefficient's abscissa)
  double PointVoltage(Eigen::Index j) const {
    return k_ > 1 ? phi_max_ * static_cast<double>(j) / static_cast<double>(k_ - 1) : 0.0;
  }
  // index in θ of TanhVoltageParams field `param` at point `j`
  Eigen::Index Index(std::size_t param, Eigen::Index j) const {
    if (param == kLambda1) return Lambda1Index();
    if (param == kF0) return F0Index();
    const auto curve = static_cast<Eigen::Index>(
        std::find(kCurveParam.begin(), kCurveParam.end(), param) - kCurveParam.begin());
    return curve * k_ + j;
  }
  std::string ParamName(Eigen::Index index) const override {
    if (lag_ && index == EtaIndex()) return "eta";
    for (std::size_t p = 0; p < TanhVoltageParams::kCount; ++p) {
      for (Eigen::Index j = 0; j < k_; ++j) {
        if (Index(p, j) != index) continue;
        std::string name(TanhVoltageParams::kNames[p]);
        if (k_ > 1 && p != kLambda1 && p != kF0) {
          char buf[32];
          std::snprintf(buf, sizeof buf, "@%.3g V", PointVoltage(j));
          name += buf;
        }
        return name;
      }
    }
    return "?";
  }

  // eq. 26 (the PSO objective): one pass over the samples
  double Sse(const Eigen::VectorXd& th) const override {
    const double lambda1 = th[Lambda1Index()];
    const double f0 = th[F0Index()];
    std::vector<double> u;
    if (lag_) u = track_.Filtered(std::exp(th[EtaIndex()]));
    std::array<double, kCurves> c{};
    for (std::size_t j = 0; j < kCurves; ++j) c[j] = th[static_cast<Eigen::Index>(j) * k_];
    std::array<double, 3> b{};
    double sse = 0.0;
    for (Eigen::Index i = 0; i < Samples(); ++i) {
      if (k_ > 1) {
        if (lag_) {
          Bernstein(u[static_cast<std::size_t>(i)] / phi_max_, b);
        } else {
          for (Eigen::Index m = 0; m < k_; ++m) b[static_cast<std::size_t>(m)] = basis_(i, m);
        }
        for (std::size_t j = 0; j < kCurves; ++j) {
          double v = 0.0;
          for (Eigen::Index m = 0; m < k_; ++m) {
            v += b[static_cast<std::size_t>(m)] * th[static_cast<Eigen::Index>(j) * k_ + m];
          }
          c[j] = v;
        }
      }
      const double model = f0 + c[0] * x_[i] + c[1] * xd_[i] + c[2] * xdd_[i] +
                           c[3] * Tanh((xd_[i] + lambda1 * sgn_[i]) * c[4]);
      sse += (model - f_[i]) * (model - f_[i]);
    }
    return sse;
  }

  // residuals model − measured
  void Residuals(const Eigen::VectorXd& th, Eigen::VectorXd& r) const override {
    Eigen::ArrayXd t;
    r = (Model(th, Basis(th), t) - f_).matrix();
  }

  // ∂(model − measured)/∂θ: analytic but for ln η (central differences)
  void Jacobian(const Eigen::VectorXd& th, Eigen::MatrixXd& jac) const override {
    const Eigen::MatrixXd basis = Basis(th);
    Eigen::ArrayXd t;
    Model(th, basis, t);
    const Eigen::ArrayXd fy = Curve(th, basis, 3);
    const Eigen::ArrayXd lambda2 = Curve(th, basis, 4);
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
          jac.col(col) = (partial[c] * basis.col(j).array()).matrix();
        }
      }
    }
    jac.col(Lambda1Index()) = (fy * sech2 * lambda2 * sgn_).matrix();
    jac.col(F0Index()).setOnes();
    if (lag_) {
      constexpr double h = 1e-5;
      Eigen::VectorXd plus = th, minus = th;
      plus[EtaIndex()] += h;
      minus[EtaIndex()] -= h;
      Eigen::VectorXd rp, rm;
      Residuals(plus, rp);
      Residuals(minus, rm);
      jac.col(EtaIndex()) = (rp - rm) / (2.0 * h);
    }
  }

 private:
  void Bernstein(double t, std::array<double, 3>& b) const {
    if (k_ == 2) {
      b = {1.0 - t, t, 0.0};
    } else {
      b = {(1.0 - t) * (1.0 - t), 2.0 * t * (1.0 - t), t * t};
    }
  }
  Eigen::MatrixXd BasisAt(const Eigen::ArrayXd& u) const {
    Eigen::MatrixXd basis(u.size(), k_);
    std::array<double, 3> b{};
    for (Eigen::Index i = 0; i < u.size(); ++i) {
      Bernstein(u[i] / phi_max_, b);
      for (Eigen::Index m = 0; m < k_; ++m) basis(i, m) = b[static_cast<std::size_t>(m)];
    }
    return basis;
  }
  // the basis at every sample (N × K; empty for K = 1)
  Eigen::MatrixXd Basis(const Eigen::VectorXd& th) const {
    if (k_ == 1) return {};
    if (!lag_) return basis_;
    const std::vector<double> u = track_.Filtered(std::exp(th[EtaIndex()]));
    return BasisAt(Eigen::Map<const Eigen::ArrayXd>(u.data(), static_cast<Eigen::Index>(u.size())));
  }
  Eigen::ArrayXd Curve(const Eigen::VectorXd& th, const Eigen::MatrixXd& basis, Eigen::Index c) const {
    if (k_ == 1) return Eigen::ArrayXd::Constant(Samples(), th[c]);
    return (basis * th.segment(c * k_, k_)).array();
  }
  // the eq. 7 force; t = tanh of its argument
  Eigen::ArrayXd Model(const Eigen::VectorXd& th, const Eigen::MatrixXd& basis, Eigen::ArrayXd& t) const {
    const double lambda1 = th[Lambda1Index()];
    const double f0 = th[F0Index()];
    t = ((xd_ + lambda1 * sgn_) * Curve(th, basis, 4)).tanh();
    return f0 + Curve(th, basis, 0) * x_ + Curve(th, basis, 1) * xd_ + Curve(th, basis, 2) * xdd_ +
           Curve(th, basis, 3) * t;
  }

  Eigen::Index k_;
  double phi_max_;
  bool lag_;
  CommandTrack track_;
  Eigen::ArrayXd x_, xd_, xdd_, sgn_, f_;
  Eigen::MatrixXd basis_;
};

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
    std::string files, held;
    for (const RigSeries* s : data) files += (files.empty() ? "" : ", ") + s->source;
    for (const auto& [name, span] : {std::pair{"force", sc.f_span}, std::pair{"displacement", sc.x_span},
                                     std::pair{"velocity", sc.v_max}, std::pair{"acceleration", sc.a_max}}) {
      if (!(span > 0.0)) held += (held.empty() ? "" : ", ") + std::string(name);
    }
    throw std::invalid_argument(io::Shorten(files, 400) + ": no variation in " + held +
                                " (the same value in every sample); a fit needs the damper stroked: check the "
                                "column names and that the rig was moving");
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

// the lag's bounds (1/s): the option's, the upper one π × the highest sample rate by default
ParamBounds EtaBounds(const std::vector<const RigSeries*>& data, const IdentifyOptions& options) {
  ParamBounds b = options.eta_bounds;
  if (b.upper <= 0.0) {
    double step = kInfinity;
    for (const RigSeries* s : data) step = std::min(step, NominalStep(*s));
    b.upper = std::numbers::pi / step;
  }
  return b;
}

// the maps PSO → LM → covariance of every identify fit, with the stage named in progress
FitOutcome RunFit(TanhProblem& problem, const Eigen::VectorXd& lower, const Eigen::VectorXd& upper,
                  const IdentifyOptions& options, const Uniform01Fn& uniform01,
                  const std::string& stage, const IdentifyProgressFn& progress) {
  LeastSquaresOptions lsq;
  lsq.pso = options.pso;
  lsq.refine_lm = options.refine_lm;
  const PsoProgressFn pso_progress =
      progress ? PsoProgressFn([&](const PsoProgress& p) { progress(stage, p); }) : PsoProgressFn();
  return FitLeastSquares(problem, lower, upper, lsq, uniform01, options.map, pso_progress);
}

// Bernstein coefficients on [0, φ_max] → power-basis coefficients, degree 1 or 2
Eigen::MatrixXd BernsteinToPower(double phi_max, int degree) {
  const double s = 1.0 / phi_max;
  if (degree == 1) return (Eigen::MatrixXd(2, 2) << 1.0, 0.0, -s, s).finished();
  return (Eigen::MatrixXd(3, 3) << 1.0, 0.0, 0.0, -2.0 * s, 2.0 * s, 0.0, s * s, -2.0 * s * s, s * s)
      .finished();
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
  p.eta_per_s = r.eta_per_s;
  p.include_offset_force = false;
  try {
    p.Validate();
  } catch (const std::invalid_argument& e) {
    r.validation_error = e.what();
    // where each curve that must stay >= 0 is lowest, and the remedy
    for (const std::size_t curve : {0u, 1u, 2u, 3u, 4u}) {
      const CurveFit& cv = r.curves[curve];
      double lowest = kInfinity, at = 0.0;
      for (int k = 0; k <= 1000; ++k) {
        const double phi = phi_max_v * k / 1000;
        if (cv.At(phi) < lowest) lowest = cv.At(phi), at = phi;
      }
      if (lowest >= 0.0) continue;
      char buf[160];
      std::snprintf(buf, sizeof buf, "; %s has its minimum %.4g at %.3g V", std::string(cv.name).c_str(), lowest, at);
      r.validation_error += buf;
    }
    r.validation_error +=
        " (the default bounds keep these curves >= 0 over [0, phi_max] in direct mode: drop a --bound "
        "that lets one go negative; per voltage, fit more voltages or use --mode direct)";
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
    TanhProblem problem(g, 1, 1.0, false, options.negative_command);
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
    const FitOutcome outcome = RunFit(problem, lower, upper, options, uniform01,
                                      VoltageLabel(fit.phi_v), progress);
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
                    double phi_max_v, const Uniform01Fn& uniform01,
                    const IdentifyProgressFn& progress, IdentificationResult& r) {
  const std::vector<const RigSeries*> all = SeriesPointers(data);
  const CommandTrack track(all, phi_max_v, options.negative_command);
  std::vector<double> phi = track.phi;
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
  const Eigen::Index points = levels >= 3 ? 3 : 2;
  r.degree = static_cast<int>(points) - 1;
  r.lag = options.lag;

  TanhProblem problem(all, points, phi_max_v, options.lag, options.negative_command);
  for (Eigen::Index j = 0; j < points; ++j) r.nodes_v.push_back(problem.PointVoltage(j));
  r.direct_bounds = BoundsFor(all, options);
  Eigen::VectorXd lower(problem.Dims()), upper(problem.Dims());
  for (std::size_t p = 0; p < TanhVoltageParams::kCount; ++p) {
    for (Eigen::Index j = 0; j < problem.Points(); ++j) {
      ParamBounds b = r.direct_bounds[p];
      // the middle Bernstein coefficient lies beyond the curve's own range (the curve at
      // φ_max/2 is the mean of b0, b1, b1, b2): twice the span
      if (points == 3 && j == 1 && p != kLambda1 && p != kF0 && b.lower != b.upper) {
        const double mid = 0.5 * (b.lower + b.upper), half = b.upper - b.lower;
        b = {b.lower >= 0.0 ? b.lower : mid - half, mid + half};
      }
      lower[problem.Index(p, j)] = b.lower;
      upper[problem.Index(p, j)] = b.upper;
    }
  }
  if (options.lag) {
    const ParamBounds eta = EtaBounds(all, options);
    lower[problem.EtaIndex()] = std::log(eta.lower);
    upper[problem.EtaIndex()] = std::log(eta.upper);
  }
  const FitOutcome outcome = RunFit(problem, lower, upper, options, uniform01, "direct", progress);
  r.direct = outcome.stats;

  // Bernstein coefficients → power-basis coefficients (exact)
  const Eigen::MatrixXd a = BernsteinToPower(phi_max_v, r.degree);
  for (std::size_t c = 0; c < kCurves; ++c) {
    std::vector<Eigen::Index> idx;
    for (Eigen::Index j = 0; j < problem.Points(); ++j) idx.push_back(problem.Index(kCurveParam[c], j));
    r.curves[c].name = TanhVoltageParams::kNames[kCurveParam[c]];
    MapCurve(a, outcome.theta(idx), outcome.covariance(idx, idx), r.curves[c]);
  }
  r.lambda1_m_per_s = outcome.theta[problem.Lambda1Index()];
  r.lambda1_std_error =
      std::sqrt(outcome.covariance(problem.Lambda1Index(), problem.Lambda1Index()));
  r.f0_n = outcome.theta[problem.F0Index()];
  r.f0_std_error = std::sqrt(outcome.covariance(problem.F0Index(), problem.F0Index()));
  if (options.lag) {
    const Eigen::Index e = problem.EtaIndex();
    r.eta_per_s = std::exp(outcome.theta[e]);
    // ln η's standard error → η's (first order)
    r.eta_std_error = r.eta_per_s * std::sqrt(outcome.covariance(e, e));
    r.eta_on_bound = outcome.on_bound[static_cast<std::size_t>(e)];
  }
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

std::vector<double> ModelForce(const MrDamperParams& p, const RigSeries& s, NegativeCommand negative) {
  const std::vector<double> u = CommandTrack({&s}, p.phi_max_v, negative).Filtered(p.eta_per_s);
  std::vector<double> f(s.size());
  for (std::size_t i = 0; i < s.size(); ++i) {
    f[i] = RigForce(ParamsAtVoltage(p, u[i]), s.x_m[i], s.xd_m_per_s[i], s.xdd_m_per_s2[i]);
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

void IdentifyOptions::Validate() const {
  pso.Validate();
  if (bouc_wen_iterations < 1) throw std::invalid_argument("identify: bouc_wen_iterations must be >= 1");
  if (!(voltage_tolerance_v >= 0.0 && std::isfinite(voltage_tolerance_v))) {
    throw std::invalid_argument("identify: voltage_tolerance_v must be a finite value >= 0");
  }
  if (!(phi_max_v >= 0.0 && phi_max_v <= 24.0)) {
    throw std::invalid_argument("identify: phi_max_v must be in [0, 24] V (0: from the data)");
  }
  if (!(eta_bounds.lower > 0.0 && std::isfinite(eta_bounds.upper) &&
        (eta_bounds.upper == 0.0 || eta_bounds.upper >= eta_bounds.lower))) {
    throw std::invalid_argument(
        "identify: the lag bounds must be 0 < lower <= upper (1/s; upper 0: pi x the sample rate)");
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
  return {{{0.0, 3.0 * s.f_span / s.x_span},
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
  const double phi_max = ResolvePhiMax(data, options);
  if (r.mode == IdentifyMode::kPerVoltage) {
    IdentifyPerVoltage(data, options, uniform01, progress, r);
  } else {
    IdentifyDirect(data, options, phi_max, uniform01, progress, r);
  }
  SetTable1(r, phi_max);
  return r;
}

}  // namespace seatbench::damper
