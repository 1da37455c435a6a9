#pragma once
// Bounded nonlinear least squares as `identify` runs it for every damper model: particle
// swarm optimisation over the box (damper/pso.hpp), then Levenberg–Marquardt (Eigen's
// unsupported NonLinearOptimization module, MINPACK lmder) with the bounds kept by an active
// set (a parameter that leaves its box is fixed at the bound and the rest refitted), then the
// usual standard errors s²(JᵀJ)⁻¹ at the optimum (white residuals assumed). A direction the
// data do not constrain shows as an infinite standard error; a parameter on a bound has none.
#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "damper/pso.hpp"

namespace seatbench::damper {

// residuals r(θ) = model − measured over a fixed set of samples
class LeastSquaresProblem {
 public:
  LeastSquaresProblem() = default;
  LeastSquaresProblem(const LeastSquaresProblem&) = delete;
  LeastSquaresProblem& operator=(const LeastSquaresProblem&) = delete;
  virtual ~LeastSquaresProblem() = default;

  virtual Eigen::Index Dims() const = 0;
  virtual Eigen::Index Samples() const = 0;
  // the name of θ_i in reports ("c_po@1.25 V", "eta")
  virtual std::string ParamName(Eigen::Index i) const = 0;
  virtual void Residuals(const Eigen::VectorXd& th, Eigen::VectorXd& r) const = 0;
  // Σ r² (the PSO objective); override with an allocation-free pass where it matters. Must
  // be safe to call from several threads at once.
  virtual double Sse(const Eigen::VectorXd& th) const;
  // ∂r/∂θ; the default is central differences with steps 1e-6·max(|θ_i|, width_i), width
  // the bound width given to FitLeastSquares, one-sided where a step would leave the box
  // (a model may reject values outside it); columns through `map`
  virtual void Jacobian(const Eigen::VectorXd& th, Eigen::MatrixXd& jac) const;

  // set by FitLeastSquares for the default Jacobian
  Eigen::VectorXd lower, upper;
  ParallelMapFn map;
};

// how one optimisation went
struct FitStats {
  std::size_t samples = 0;
  std::size_t free_params = 0;
  double pso_sse = 0.0;  // N²
  double sse = 0.0;      // final
  int pso_iterations = 0;
  std::int64_t evaluations = 0;
  bool lm_accepted = false;  // LM improved on the PSO optimum and was kept
  std::string lm_note;       // what LM did
  std::vector<std::string> at_bound;  // parameters that ended on a bound
};

struct FitOutcome {
  Eigen::VectorXd theta;
  Eigen::MatrixXd covariance;  // of θ; 0 rows for fixed or bound parameters, +inf unconstrained
  std::vector<bool> on_bound;  // per θ_i (not set for fixed parameters)
  FitStats stats;
};

struct LeastSquaresOptions {
  PsoOptions pso;
  bool refine_lm = true;
  std::vector<Eigen::VectorXd> initial;  // PSO particles placed before the random ones
};

// lower == upper fixes a parameter. Deterministic for a uniform stream; with `map` the PSO
// is synchronous and the result is the same however the map spreads the work.
FitOutcome FitLeastSquares(LeastSquaresProblem& problem, const Eigen::VectorXd& lower,
                           const Eigen::VectorXd& upper, const LeastSquaresOptions& options,
                           const Uniform01Fn& uniform01, const ParallelMapFn& map,
                           const PsoProgressFn& progress = {});

}  // namespace seatbench::damper
