#include "plant/reference_model.hpp"

#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "scenarios/rng.hpp"
#include "tests/plant/random_state.hpp"

namespace seatbench::plant {
namespace {

using Catch::Matchers::Contains;
using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;

using testing::RandomState;

TEST_CASE("Reference model with c_sky = 0 is the plant without a damper", "[plant][reference]") {
  const PlantParams p;
  const QuarterSeatModel plant(p);
  const ReferenceModel reference(p, ReferenceParams{0.0});
  scenarios::Rng rng(21);
  for (int trial = 0; trial < 200; ++trial) {
    const State z = RandomState(rng);
    const double z0 = rng.Uniform(-0.05, 0.05);
    CHECK(reference.SkyhookCoefficient(z) * z[kVs] == 0.0);
    const State dr = reference.Derivative(z, z0);
    const State dp = plant.Derivative(z, z0, AppliedForces{});
    CHECK((dr - dp).cwiseAbs().maxCoeff() == 0.0);
  }
}

TEST_CASE("Skyhook coefficient switches on zs_dot (zs_dot - zv_dot) >= 0 (eq. 9)",
          "[plant][reference]") {
  const PlantParams p;
  const double c_sky = 2000.0;
  const ReferenceModel reference(p, ReferenceParams{c_sky});
  auto state = [](double vs, double vv) {
    State z = State::Zero();
    z[kVs] = vs;
    z[kVv] = vv;
    return z;
  };
  // product > 0: seat moving up faster than the body, or down faster
  CHECK(reference.SkyhookCoefficient(state(0.2, 0.1)) == c_sky);
  CHECK(reference.SkyhookCoefficient(state(-0.2, -0.1)) == c_sky);
  CHECK(reference.SkyhookCoefficient(state(0.2, -0.3)) == c_sky);
  // product < 0: the stroke opposes the seat velocity
  CHECK(reference.SkyhookCoefficient(state(0.1, 0.2)) == 0.0);
  CHECK(reference.SkyhookCoefficient(state(-0.1, -0.2)) == 0.0);
  // product = 0 counts as on (≥)
  CHECK(reference.SkyhookCoefficient(state(0.0, 0.3)) == c_sky);
  CHECK(reference.SkyhookCoefficient(state(0.15, 0.15)) == c_sky);
  // just across the boundary
  CHECK(reference.SkyhookCoefficient(state(0.15, std::nextafter(0.15, 1.0))) == 0.0);
  CHECK(reference.SkyhookCoefficient(state(0.15, std::nextafter(0.15, 0.0))) == c_sky);
}

TEST_CASE("Reference derivative adds the skyhook force on the seat only", "[plant][reference]") {
  const PlantParams p;
  const double c_sky = 2000.0;
  const QuarterSeatModel plant(p);
  const ReferenceModel reference(p, ReferenceParams{c_sky});
  scenarios::Rng rng(22);
  int on = 0;
  int off = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const State z = RandomState(rng);
    const double z0 = rng.Uniform(-0.05, 0.05);
    const State dr = reference.Derivative(z, z0);
    const State dp = plant.Derivative(z, z0, AppliedForces{});
    const bool active = z[kVs] * (z[kVs] - z[kVv]) >= 0.0;
    (active ? on : off) += 1;
    // eq. 8 row 1: m_s z̈_rs = … − c_sh ż_rs
    const double expected = active ? -c_sky * z[kVs] / p.m_s_kg : 0.0;
    CHECK_THAT(dr[kVs] - dp[kVs], WithinAbs(expected, 1e-12));
    // rows 2–3 and the kinematics are the plant's with F_d = 0
    for (const int i : {kZs, kZv, kVv, kZt, kVt}) CHECK(dr[i] == dp[i]);
  }
  CHECK(on > 50);
  CHECK(off > 50);
}

TEST_CASE("Reference Step is one RK4 step with the road interpolated", "[plant][reference]") {
  const PlantParams p;
  const ReferenceModel reference(p, ReferenceParams{});
  scenarios::Rng rng(23);
  const State z = RandomState(rng);
  const double za = 0.01;
  const double zb = 0.012;
  const double dt = 1e-4;
  const double c_sh = reference.params().c_sky_n_s_per_m;
  const State expected = Rk4Step<6>(z, dt, [&](const State& s, double tau) {
    return reference.Derivative(s, za + (zb - za) * tau / dt, c_sh);
  });
  const State got = reference.Step(z, za, zb, dt, c_sh);
  CHECK((got - expected).cwiseAbs().maxCoeff() <= 1e-15);
  // the state-switched derivative uses eq. 9's coefficient
  CHECK(reference.Derivative(z, za) == reference.Derivative(z, za, reference.SkyhookCoefficient(z)));
}

TEST_CASE("ReferenceStepper is the exact step: RK4 refined 64 times agrees", "[plant][reference]") {
  const PlantParams p;
  const ReferenceModel reference(p, ReferenceParams{});
  constexpr double kH = 1e-4;
  const ReferenceStepper stepper(reference, kH);
  scenarios::Rng rng(24);
  for (const double c_sh : {0.0, reference.params().c_sky_n_s_per_m}) {
    for (int trial = 0; trial < 50; ++trial) {
      const State z = RandomState(rng);
      const double za = rng.Uniform(-0.05, 0.05);
      const double zb = za + rng.Uniform(-1e-3, 1e-3);
      // the road linear over the step, as Step() interpolates it
      constexpr int kFine = 64;
      State fine = z;
      for (int i = 0; i < kFine; ++i) {
        const double a = za + (zb - za) * i / kFine;
        const double b = za + (zb - za) * (i + 1) / kFine;
        fine = reference.Step(fine, a, b, kH / kFine, c_sh);
      }
      const State exact = stepper.Step(z, za, zb, c_sh);
      INFO("c_sh = " << c_sh << ", trial " << trial);
      for (int i = 0; i < 6; ++i) CHECK_THAT(exact[i], WithinAbs(fine[i], 1e-12 * (1.0 + std::abs(fine[i]))));
      // one plain RK4 step is close too (its error is O(h^5)), but not the same
      CHECK((exact - reference.Step(z, za, zb, kH, c_sh)).cwiseAbs().maxCoeff() <= 1e-9);
    }
  }
}

TEST_CASE("ReferenceStepper takes an RK4 step for a c_sh it has no exponential for",
          "[plant][reference]") {
  const PlantParams p;
  const ReferenceModel reference(p, ReferenceParams{});
  const ReferenceStepper stepper(reference, 1e-4);
  scenarios::Rng rng(25);
  const State z = RandomState(rng);
  CHECK(stepper.Step(z, 0.01, 0.011, 500.0) == reference.Step(z, 0.01, 0.011, 1e-4, 500.0));
  CHECK(stepper.Step(z, 0.01, 0.011, 0.0) != reference.Step(z, 0.01, 0.011, 1e-4, 0.0));
}

TEST_CASE("Skyhook reference dissipates: free response decays", "[plant][reference]") {
  // from an initial seat offset on a level road the total energy never increases
  const PlantParams p;
  const ReferenceModel reference(p, ReferenceParams{});
  auto energy = [&](const State& z) {
    return 0.5 * (p.m_s_kg * z[kVs] * z[kVs] + p.m_v_kg * z[kVv] * z[kVv] +
                  p.m_t_kg * z[kVt] * z[kVt] +
                  p.k_s_n_per_m * (z[kZs] - z[kZv]) * (z[kZs] - z[kZv]) +
                  p.k_v_n_per_m * (z[kZv] - z[kZt]) * (z[kZv] - z[kZt]) +
                  p.k_t_n_per_m * z[kZt] * z[kZt]);
  };
  State z = State::Zero();
  z[kZs] = 0.05;
  double e = energy(z);
  const double e_start = e;
  double worst_growth = 0.0;
  for (int k = 0; k < 50000; ++k) {
    z = reference.Step(z, 0.0, 0.0, 1e-4, reference.SkyhookCoefficient(z));
    const double e_next = energy(z);
    worst_growth = std::max(worst_growth, e_next / e - 1.0);
    e = e_next;
  }
  INFO("largest energy growth in one step " << worst_growth << ", E(5 s)/E(0) = " << e / e_start);
  CHECK(worst_growth <= 1e-9);
  CHECK(e < 1e-2 * e_start);
}

TEST_CASE("ReferenceModel validates its parameters", "[plant][reference][params]") {
  PlantParams p;
  CHECK_THROWS_WITH(ReferenceModel(p, ReferenceParams{-1.0}), Contains("c_sky_n_s_per_m"));
  p.m_s_kg = 0.0;
  CHECK_THROWS_WITH(ReferenceModel(p, ReferenceParams{}), Contains("m_s_kg"));
}

}  // namespace
}  // namespace seatbench::plant
