#pragma once
// Bounded, seeded particle swarm optimisation (Kennedy & Eberhart 1995; constriction
// coefficients of Clerc & Kennedy 2002). The paper fits its damper model with it (eq. 26);
// it is written for any bounded minimisation (the later plant calibration, docs/model.md §10).
//
// Global-best topology, asynchronous update (the swarm's best moves as soon as a particle
// improves on it). Per dimension d:
//   v ← w v + c1 r1 (p_best − x) + c2 r2 (g_best − x),  |v| ≤ v_max_fraction·(upper − lower)
//   x ← clamp(x + v, lower, upper); a clamped dimension's velocity is set to 0.
// Particles are evaluated in index order and r1, r2 drawn in a fixed order, so a given
// uniform stream gives a bitwise-identical run. A dimension with lower == upper is fixed.
//
// With a ParallelMapFn the update is synchronous instead: every particle of an iteration
// moves towards the swarm's best of the previous iteration, the moved swarm is evaluated as
// one batch (in parallel when the map runs on several threads) and the bests are updated in
// index order afterwards; the result is the same for any number of threads.
#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <vector>

#include "plant/parameter.hpp"

namespace seatbench::damper {

// uniform variates on [0, 1); bench and tests back it with scenarios::Rng::Uniform01
// (the damper library stays free of scenarios/, see DESIGN.md)
using Uniform01Fn = std::function<double()>;

// calls fn(i) for every i in [0, n), in any order and on any threads, and returns when all
// are done (bench backs it with ParallelFor; the damper library has no threads of its own)
using ParallelMapFn = std::function<void(std::size_t n, const std::function<void(std::size_t)>& fn)>;

// the objective of a whole swarm at once: value i is that of position i (a caller that can
// evaluate positions together, e.g. simulations in one batch)
using SwarmObjectiveFn = std::function<std::vector<double>(const std::vector<Eigen::VectorXd>& positions)>;

struct PsoOptions {
  int swarm_size = 40;
  int iterations = 300;
  double inertia = 0.7298;       // w (Clerc–Kennedy constriction χ)
  double cognitive = 1.49618;    // c1 = χ·2.05
  double social = 1.49618;       // c2 = χ·2.05
  double max_velocity_fraction = 0.2;
  // stop early once the best value has improved by less than stall_tolerance (relative)
  // over stall_iterations iterations; 0 runs every iteration
  int stall_iterations = 0;
  double stall_tolerance = 1e-9;

  template <class V>
  void VisitFields(V& v) {
    using plant::FieldMeta;
    constexpr auto A = plant::Provenance::kAssumed;
    v("swarm_size", swarm_size, FieldMeta{.unit = "", .provenance = A, .min = 2, .max = 100000, .doc = "particles"});
    v("iterations", iterations, FieldMeta{.unit = "", .provenance = A, .min = 0, .max = 10000000, .doc = "swarm updates"});
    v("inertia", inertia, FieldMeta{.unit = "", .provenance = A, .min = 0.0, .max = 1.0, .max_open = true, .doc = "inertia weight w"});
    v("cognitive", cognitive, FieldMeta{.unit = "", .provenance = A, .min = 0.0, .max = 4.0, .doc = "pull to own best c1"});
    v("social", social, FieldMeta{.unit = "", .provenance = A, .min = 0.0, .max = 4.0, .doc = "pull to swarm best c2"});
    v("max_velocity_fraction", max_velocity_fraction,
      FieldMeta{.unit = "", .provenance = A, .min = 0.0, .max = 1.0, .min_open = true, .doc = "velocity limit per step, fraction of bound width"});
    v("stall_iterations", stall_iterations,
      FieldMeta{.unit = "", .provenance = A, .min = 0, .max = 10000000, .doc = "early stop window (0: off)"});
    v("stall_tolerance", stall_tolerance,
      FieldMeta{.unit = "", .provenance = A, .min = 0.0, .max = 1.0, .doc = "relative improvement that resets the window"});
  }
  void Validate() const;
};

struct PsoProgress {
  int iteration;   // 0 after the initial swarm, then 1..iterations
  int iterations;  // the configured count
  double best_value;
  const Eigen::VectorXd& best;
  std::int64_t evaluations;
};
using PsoProgressFn = std::function<void(const PsoProgress&)>;

struct PsoResult {
  Eigen::VectorXd best;
  double best_value;
  int iterations;  // completed (fewer than configured after an early stop)
  std::int64_t evaluations;
};

// minimises `objective` over the box [lower, upper]; a non-finite objective value counts as
// +inf. `initial` positions (clamped into the box) replace the first random particles.
// With `map` the swarm is updated synchronously and evaluated through it (the objective must
// then be safe to call from several threads). Throws std::invalid_argument on bad bounds or
// options.
PsoResult MinimizePso(const std::function<double(const Eigen::VectorXd&)>& objective,
                      const Eigen::VectorXd& lower, const Eigen::VectorXd& upper,
                      const PsoOptions& options, const Uniform01Fn& uniform01,
                      const PsoProgressFn& progress = {},
                      const std::vector<Eigen::VectorXd>& initial = {},
                      const ParallelMapFn& map = {});

// the synchronous swarm with its objective evaluated a swarm at a time: the same search, and
// the same result, as MinimizePso with a map over the same objective
PsoResult MinimizePsoSwarm(const SwarmObjectiveFn& objective, const Eigen::VectorXd& lower,
                           const Eigen::VectorXd& upper, const PsoOptions& options,
                           const Uniform01Fn& uniform01, const PsoProgressFn& progress = {},
                           const std::vector<Eigen::VectorXd>& initial = {});

}  // namespace seatbench::damper
