// Particle swarm optimisation: known optima of test functions, bounds, determinism.
#include "damper/pso.hpp"

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>

#include "scenarios/rng.hpp"

namespace seatbench::damper {
namespace {

using Catch::Matchers::Contains;
using Catch::Matchers::WithinAbs;

struct PsoRun {
  PsoResult result;
  std::vector<Eigen::VectorXd> evaluated;
};

// minimises f with a fresh generator of that seed, recording every evaluated point
PsoRun Minimise(const std::function<double(const Eigen::VectorXd&)>& f, const Eigen::VectorXd& lower,
             const Eigen::VectorXd& upper, const PsoOptions& options, std::uint64_t seed) {
  scenarios::Rng rng(seed);
  PsoRun run;
  auto recorded = [&](const Eigen::VectorXd& x) {
    run.evaluated.push_back(x);
    return f(x);
  };
  run.result = MinimizePso(recorded, lower, upper, options, [&rng] { return rng.Uniform01(); });
  return run;
}

double Rosenbrock(const Eigen::VectorXd& x) {
  double s = 0.0;
  for (Eigen::Index i = 0; i + 1 < x.size(); ++i) {
    s += 100.0 * std::pow(x[i + 1] - x[i] * x[i], 2) + std::pow(1.0 - x[i], 2);
  }
  return s;
}

TEST_CASE("PSO finds the minimum of a shifted 4-D sphere", "[damper][pso]") {
  const Eigen::Vector4d optimum(0.3, -1.2, 2.0, 0.7);
  PsoOptions o;
  o.swarm_size = 30;
  o.iterations = 300;
  const PsoRun run = Minimise([&](const Eigen::VectorXd& x) { return (x - optimum).squaredNorm(); },
                           Eigen::Vector4d::Constant(-5.0), Eigen::Vector4d::Constant(5.0), o, 3);
  for (int d = 0; d < 4; ++d) CHECK_THAT(run.result.best[d], WithinAbs(optimum[d], 1e-6));
  CHECK(run.result.best_value < 1e-12);
  CHECK(run.result.iterations == 300);
  CHECK(run.result.evaluations == std::int64_t{30} * 301);
  CHECK(run.evaluated.size() == static_cast<std::size_t>(run.result.evaluations));
}

TEST_CASE("PSO finds the Rosenbrock valley's minimum at (1, 1)", "[damper][pso]") {
  PsoOptions o;
  o.swarm_size = 40;
  o.iterations = 500;
  const PsoRun run = Minimise(Rosenbrock, Eigen::Vector2d(-2.0, -1.0), Eigen::Vector2d(2.0, 3.0), o, 11);
  CHECK_THAT(run.result.best[0], WithinAbs(1.0, 1e-4));
  CHECK_THAT(run.result.best[1], WithinAbs(1.0, 1e-4));
  CHECK(run.result.best_value < 1e-8);
}

TEST_CASE("PSO is deterministic for a seed and reacts to it", "[damper][pso]") {
  PsoOptions o;
  o.swarm_size = 20;
  o.iterations = 60;
  const Eigen::Vector3d lo = Eigen::Vector3d::Constant(-2.0), hi = Eigen::Vector3d::Constant(2.0);
  const PsoRun a = Minimise(Rosenbrock, lo, hi, o, 5);
  const PsoRun b = Minimise(Rosenbrock, lo, hi, o, 5);
  const PsoRun c = Minimise(Rosenbrock, lo, hi, o, 6);
  REQUIRE(a.evaluated.size() == b.evaluated.size());
  for (std::size_t i = 0; i < a.evaluated.size(); ++i) CHECK(a.evaluated[i] == b.evaluated[i]);
  CHECK(a.result.best == b.result.best);
  CHECK(a.result.best_value == b.result.best_value);
  CHECK(a.evaluated.front() != c.evaluated.front());
}

TEST_CASE("PSO stays inside the bounds and ends on the bound nearest an outside optimum",
          "[damper][pso]") {
  PsoOptions o;
  o.swarm_size = 20;
  o.iterations = 100;
  const Eigen::Vector3d lower(-1.0, -1.0, 0.5), upper(1.0, 1.0, 0.5);  // third dimension fixed
  const PsoRun run = Minimise(
      [](const Eigen::VectorXd& x) { return (x - Eigen::Vector3d(3.0, -0.25, 0.0)).squaredNorm(); },
      lower, upper, o, 2);
  for (const auto& x : run.evaluated) {
    for (int d = 0; d < 3; ++d) {
      CHECK(x[d] >= lower[d]);
      CHECK(x[d] <= upper[d]);
    }
  }
  CHECK(run.result.best[0] == 1.0);
  CHECK_THAT(run.result.best[1], WithinAbs(-0.25, 1e-6));
  CHECK(run.result.best[2] == 0.5);
}

TEST_CASE("PSO reports progress, stops early when stalled, treats NaN as +inf", "[damper][pso]") {
  scenarios::Rng rng(1);
  PsoOptions o;
  o.swarm_size = 10;
  o.iterations = 1000;
  o.stall_iterations = 20;
  o.stall_tolerance = 1e-6;
  std::vector<double> best;
  const PsoResult r = MinimizePso(
      [](const Eigen::VectorXd& x) { return x[0] > 0.9 ? std::nan("") : x.squaredNorm(); },
      Eigen::Vector2d::Constant(-1.0), Eigen::Vector2d::Constant(1.0), o,
      [&rng] { return rng.Uniform01(); },
      [&](const PsoProgress& p) {
        CHECK(p.iteration == static_cast<int>(best.size()));
        best.push_back(p.best_value);
      });
  CHECK(r.iterations < 1000);
  CHECK(best.size() == static_cast<std::size_t>(r.iterations) + 1);
  for (std::size_t i = 1; i < best.size(); ++i) CHECK(best[i] <= best[i - 1]);
  CHECK(std::isfinite(r.best_value));
  CHECK(r.best_value < 1e-6);
}

TEST_CASE("PSO with a swarm objective is the synchronous swarm through a map, bitwise", "[damper][pso]") {
  const Eigen::VectorXd lower = Eigen::VectorXd::Constant(3, -2.0);
  const Eigen::VectorXd upper = Eigen::VectorXd::Constant(3, 2.0);
  PsoOptions o;
  o.swarm_size = 6;
  o.iterations = 20;
  const std::vector<Eigen::VectorXd> initial{Eigen::VectorXd::Constant(3, 0.5)};
  scenarios::Rng a(5);
  std::size_t mapped_calls = 0;
  const PsoResult mapped = MinimizePso(Rosenbrock, lower, upper, o, [&a] { return a.Uniform01(); }, {}, initial,
                                       [&](std::size_t n, const std::function<void(std::size_t)>& fn) {
                                         ++mapped_calls;
                                         for (std::size_t i = n; i-- > 0;) fn(i);  // any order
                                       });
  scenarios::Rng b(5);
  std::size_t swarm_calls = 0;
  const PsoResult swarm = MinimizePsoSwarm(
      [&](const std::vector<Eigen::VectorXd>& xs) {
        ++swarm_calls;
        std::vector<double> values(xs.size());
        std::transform(xs.begin(), xs.end(), values.begin(), Rosenbrock);
        return values;
      },
      lower, upper, o, [&b] { return b.Uniform01(); }, {}, initial);
  CHECK(swarm_calls == 21);  // the initial swarm and one per iteration
  CHECK(mapped_calls == swarm_calls);
  CHECK(swarm.best == mapped.best);
  CHECK(swarm.best_value == mapped.best_value);
  CHECK(swarm.evaluations == std::int64_t{6} * 21);
  // a swarm objective must give one value per position
  scenarios::Rng c(5);
  CHECK_THROWS_WITH(MinimizePsoSwarm([](const std::vector<Eigen::VectorXd>&) { return std::vector<double>{1.0}; },
                                     lower, upper, o, [&c] { return c.Uniform01(); }),
                    Contains("one value per position"));
}

TEST_CASE("PSO rejects unusable bounds and options", "[damper][pso]") {
  scenarios::Rng rng(1);
  const auto u = [&rng] { return rng.Uniform01(); };
  const auto f = [](const Eigen::VectorXd& x) { return x.squaredNorm(); };
  CHECK_THROWS_WITH(MinimizePso(f, Eigen::Vector2d(0, 1), Eigen::Vector2d(1, 0), {}, u),
                    Contains("bound 1"));
  CHECK_THROWS_WITH(MinimizePso(f, Eigen::Vector2d(0, 0), Eigen::Vector3d(1, 1, 1), {}, u),
                    Contains("equal size"));
  PsoOptions bad;
  bad.swarm_size = 1;
  CHECK_THROWS_WITH(MinimizePso(f, Eigen::Vector2d(0, 0), Eigen::Vector2d(1, 1), bad, u),
                    Contains("pso.swarm_size"));
}

}  // namespace
}  // namespace seatbench::damper
