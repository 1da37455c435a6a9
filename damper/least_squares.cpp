#include "damper/least_squares.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <unsupported/Eigen/NonLinearOptimization>

namespace seatbench::damper {

namespace {

constexpr double kInfiniteVariance = std::numeric_limits<double>::infinity();

// Eigen's MINPACK-style LM over the free entries of θ
struct LmFunctor {
  using Scalar = double;
  enum { InputsAtCompileTime = Eigen::Dynamic, ValuesAtCompileTime = Eigen::Dynamic };
  using InputType = Eigen::VectorXd;
  using ValueType = Eigen::VectorXd;
  using JacobianType = Eigen::MatrixXd;

  const LeastSquaresProblem& problem;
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

// s²(JᵀJ)⁻¹ over the given parameters (columns scaled to unit norm first); a direction
// with a negligible eigenvalue gives +inf variance to the parameters it involves
Eigen::MatrixXd Covariance(const LeastSquaresProblem& problem, const Eigen::VectorXd& th, double sse,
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
    if (unbounded[static_cast<std::size_t>(i)]) cov(active[i], active[i]) = kInfiniteVariance;
  }
  return cov;
}

}  // namespace

double LeastSquaresProblem::Sse(const Eigen::VectorXd& th) const {
  Eigen::VectorXd r;
  Residuals(th, r);
  return r.squaredNorm();
}

void LeastSquaresProblem::Jacobian(const Eigen::VectorXd& th, Eigen::MatrixXd& jac) const {
  const Eigen::Index d = Dims();
  jac.resize(Samples(), d);
  auto column = [&](std::size_t c) {
    const auto i = static_cast<Eigen::Index>(c);
    const bool boxed = i < lower.size() && i < upper.size();
    const double width = boxed ? upper[i] - lower[i] : 0.0;
    const double h = 1e-6 * std::max({std::abs(th[i]), width, 1e-12});
    Eigen::VectorXd plus = th, minus = th;
    plus[i] += h;
    minus[i] -= h;
    if (boxed && plus[i] > upper[i]) plus[i] = th[i];
    if (boxed && minus[i] < lower[i]) minus[i] = th[i];
    Eigen::VectorXd rp, rm;
    Residuals(plus, rp);
    Residuals(minus, rm);
    if (plus[i] == minus[i]) {
      jac.col(i).setZero();  // a fixed parameter
    } else {
      jac.col(i) = (rp - rm) / (plus[i] - minus[i]);
    }
  };
  if (map) {
    map(static_cast<std::size_t>(d), column);
  } else {
    for (std::size_t c = 0; c < static_cast<std::size_t>(d); ++c) column(c);
  }
}

FitOutcome FitLeastSquares(LeastSquaresProblem& problem, const Eigen::VectorXd& lower,
                           const Eigen::VectorXd& upper, const LeastSquaresOptions& options,
                           const Uniform01Fn& uniform01, const ParallelMapFn& map,
                           const PsoProgressFn& progress) {
  problem.lower = lower;
  problem.upper = upper;
  problem.map = map;
  const Eigen::Index d = problem.Dims();
  FitOutcome out;
  out.stats.samples = static_cast<std::size_t>(problem.Samples());
  const PsoResult pso = MinimizePso([&](const Eigen::VectorXd& th) { return problem.Sse(th); },
                                    lower, upper, options.pso, uniform01, progress,
                                    options.initial, map);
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
  out.on_bound.assign(static_cast<std::size_t>(d), false);
  for (Eigen::Index i = 0; i < d; ++i) {
    const bool bound = !fixed[static_cast<std::size_t>(i)] &&
                       (on_bound[static_cast<std::size_t>(i)] || out.theta[i] <= lower[i] ||
                        out.theta[i] >= upper[i]);
    out.on_bound[static_cast<std::size_t>(i)] = bound;
    if (bound) out.stats.at_bound.push_back(problem.ParamName(i));
    if (!fixed[static_cast<std::size_t>(i)] && !bound) active.push_back(i);
  }
  out.stats.free_params = active.size();
  out.covariance = Covariance(problem, out.theta, out.stats.sse, active);
  return out;
}

}  // namespace seatbench::damper
