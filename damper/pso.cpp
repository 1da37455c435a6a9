#include "damper/pso.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace seatbench::damper {

void PsoOptions::Validate() const {
  plant::ValidateFields(*this, "pso.");
}

namespace {

// the swarm: asynchronous through `objective`, or synchronous through `swarm` when given
PsoResult Minimize(const std::function<double(const Eigen::VectorXd&)>& objective, const SwarmObjectiveFn& swarm,
                   const Eigen::VectorXd& lower, const Eigen::VectorXd& upper, const PsoOptions& options,
                   const Uniform01Fn& uniform01, const PsoProgressFn& progress,
                   const std::vector<Eigen::VectorXd>& initial) {
  const bool synchronous = static_cast<bool>(swarm);
  options.Validate();
  const Eigen::Index dims = lower.size();
  if (dims == 0 || upper.size() != dims) {
    throw std::invalid_argument("pso: lower and upper bounds must be non-empty and of equal size");
  }
  for (Eigen::Index d = 0; d < dims; ++d) {
    if (!std::isfinite(lower[d]) || !std::isfinite(upper[d]) || lower[d] > upper[d]) {
      std::ostringstream out;
      out << "pso: bound " << d << " is [" << lower[d] << ", " << upper[d]
          << "]; bounds must be finite with lower <= upper";
      throw std::invalid_argument(out.str());
    }
  }
  if (!uniform01) throw std::invalid_argument("pso: no uniform random source");

  const Eigen::VectorXd width = upper - lower;
  const Eigen::VectorXd v_max = options.max_velocity_fraction * width;
  const int n = options.swarm_size;
  std::int64_t evaluations = 0;
  auto finite_or_inf = [](double value) {
    return std::isfinite(value) ? value : std::numeric_limits<double>::infinity();
  };
  auto evaluate = [&](const Eigen::VectorXd& x) {
    ++evaluations;
    return finite_or_inf(objective(x));
  };

  // initial swarm: given positions first, the rest uniform in the box
  std::vector<Eigen::VectorXd> x(n, Eigen::VectorXd(dims));
  std::vector<Eigen::VectorXd> v(n, Eigen::VectorXd(dims));
  for (int i = 0; i < n; ++i) {
    for (Eigen::Index d = 0; d < dims; ++d) x[i][d] = lower[d] + uniform01() * width[d];
    for (Eigen::Index d = 0; d < dims; ++d) v[i][d] = (2.0 * uniform01() - 1.0) * v_max[d];
    if (static_cast<std::size_t>(i) < initial.size()) {
      if (initial[i].size() != dims) throw std::invalid_argument("pso: initial position of wrong size");
      x[i] = initial[i].cwiseMax(lower).cwiseMin(upper);
    }
  }
  std::vector<Eigen::VectorXd> p_best = x;
  std::vector<double> p_value(n);
  // synchronous mode: the whole swarm at once
  std::vector<double> batch;
  auto evaluate_swarm = [&] {
    batch = swarm(x);
    if (batch.size() != x.size()) throw std::logic_error("pso: the swarm objective must give one value per position");
    for (double& value : batch) value = finite_or_inf(value);
    evaluations += n;
  };
  if (synchronous) evaluate_swarm();
  int g = 0;
  for (int i = 0; i < n; ++i) {
    p_value[i] = synchronous ? batch[static_cast<std::size_t>(i)] : evaluate(x[i]);
    if (p_value[i] < p_value[g]) g = i;
  }
  Eigen::VectorXd g_best = p_best[g];
  double g_value = p_value[g];
  if (progress) progress({0, options.iterations, g_value, g_best, evaluations});

  auto improve = [&](int i, double value) {
    if (value < p_value[i]) {
      p_value[i] = value;
      p_best[i] = x[i];
      if (value < g_value) {
        g_value = value;
        g_best = x[i];
      }
    }
  };
  double window_start_value = g_value;
  int window_start = 0;
  int it = 0;
  for (it = 1; it <= options.iterations; ++it) {
    for (int i = 0; i < n; ++i) {
      for (Eigen::Index d = 0; d < dims; ++d) {
        const double r1 = uniform01();
        const double r2 = uniform01();
        double vd = options.inertia * v[i][d] + options.cognitive * r1 * (p_best[i][d] - x[i][d]) +
                    options.social * r2 * (g_best[d] - x[i][d]);
        vd = std::clamp(vd, -v_max[d], v_max[d]);
        double xd = x[i][d] + vd;
        if (xd < lower[d] || xd > upper[d]) {
          xd = std::clamp(xd, lower[d], upper[d]);
          vd = 0.0;
        }
        x[i][d] = xd;
        v[i][d] = vd;
      }
      if (!synchronous) improve(i, evaluate(x[i]));
    }
    if (synchronous) {
      evaluate_swarm();
      for (int i = 0; i < n; ++i) improve(i, batch[static_cast<std::size_t>(i)]);
    }
    if (progress) progress({it, options.iterations, g_value, g_best, evaluations});
    if (options.stall_iterations > 0 && it - window_start >= options.stall_iterations) {
      const double gain = window_start_value - g_value;
      if (!(gain > options.stall_tolerance * std::abs(window_start_value))) break;
      window_start = it;
      window_start_value = g_value;
    }
  }
  return {g_best, g_value, std::min(it, options.iterations), evaluations};
}

}  // namespace

PsoResult MinimizePso(const std::function<double(const Eigen::VectorXd&)>& objective,
                      const Eigen::VectorXd& lower, const Eigen::VectorXd& upper,
                      const PsoOptions& options, const Uniform01Fn& uniform01,
                      const PsoProgressFn& progress, const std::vector<Eigen::VectorXd>& initial,
                      const ParallelMapFn& map) {
  SwarmObjectiveFn swarm;
  if (map) {
    swarm = [&](const std::vector<Eigen::VectorXd>& positions) {
      std::vector<double> values(positions.size());
      map(positions.size(), [&](std::size_t i) { values[i] = objective(positions[i]); });
      return values;
    };
  }
  return Minimize(objective, swarm, lower, upper, options, uniform01, progress, initial);
}

PsoResult MinimizePsoSwarm(const SwarmObjectiveFn& objective, const Eigen::VectorXd& lower,
                           const Eigen::VectorXd& upper, const PsoOptions& options,
                           const Uniform01Fn& uniform01, const PsoProgressFn& progress,
                           const std::vector<Eigen::VectorXd>& initial) {
  if (!objective) throw std::invalid_argument("pso: no swarm objective");
  return Minimize({}, objective, lower, upper, options, uniform01, progress, initial);
}

}  // namespace seatbench::damper
