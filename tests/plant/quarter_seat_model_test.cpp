#include "plant/quarter_seat_model.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <stdexcept>

#include "plant/plant_params.hpp"
#include "scenarios/rng.hpp"
#include "tests/plant/random_state.hpp"

namespace seatbench::plant {
namespace {

using Catch::Matchers::Contains;
using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;

constexpr int kTrials = 200;

using testing::RandomState;

// a plant that differs from the defaults in every field, so swapped entries show up
PlantParams OddPlant() {
  PlantParams p;
  p.m_s_kg = 77.0;
  p.k_s_n_per_m = 12345.0;
  p.c_s_n_s_per_m = 432.0;
  p.m_v_kg = 310.0;
  p.k_v_n_per_m = 17500.0;
  p.c_v_n_s_per_m = 1111.0;
  p.m_t_kg = 41.0;
  p.k_t_n_per_m = 190000.0;
  return p;
}

// |a − b| ≤ rel·scale per component, where scale is the sum of the magnitudes of the terms
// that make up the component (so cancellation does not defeat a relative check)
void CheckAgree(const State& a, const State& b, const State& scale, double rel) {
  for (int i = 0; i < 6; ++i) {
    INFO("component " << i << ": " << a[i] << " vs " << b[i]);
    CHECK(std::abs(a[i] - b[i]) <= rel * scale[i]);
  }
}

TEST_CASE("A and B reproduce Derivative with a linear damper force", "[plant][state_space]") {
  const QuarterSeatModel model(OddPlant());
  const auto a = model.A();
  const auto b = model.B();
  scenarios::Rng rng(11);
  for (int trial = 0; trial < kTrials; ++trial) {
    const State z = RandomState(rng);
    const Eigen::Vector2d u(rng.Uniform(-2000.0, 2000.0), rng.Uniform(-0.05, 0.05));
    AppliedForces f;
    f.stroke_force_n = u[0];
    const State lhs = a * z + b * u;
    const State rhs = model.Derivative(z, u[1], f);
    const State scale = a.cwiseAbs() * z.cwiseAbs() + b.cwiseAbs() * u.cwiseAbs();
    CheckAgree(lhs, rhs, scale, 1e-12);
  }
}

TEST_CASE("ALinearDamper folds F_d = k x + c xdot into A", "[plant][state_space]") {
  const QuarterSeatModel model(OddPlant());
  const double k_d = 8000.0;
  const double c_d = 1500.0;
  const auto a = model.ALinearDamper(k_d, c_d);
  const auto b = model.B();
  scenarios::Rng rng(12);
  for (int trial = 0; trial < kTrials; ++trial) {
    const State z = RandomState(rng);
    const double z0 = rng.Uniform(-0.05, 0.05);
    AppliedForces f;
    f.stroke_force_n = k_d * Stroke(z) + c_d * StrokeRate(z);
    const State lhs = a * z + b.col(1) * z0;
    const State rhs = model.Derivative(z, z0, f);
    const State scale = a.cwiseAbs() * z.cwiseAbs() + b.col(1).cwiseAbs() * std::abs(z0);
    CheckAgree(lhs, rhs, scale, 1e-12);
  }
  // no damper: ALinearDamper(0, 0) is A
  CHECK(model.ALinearDamper(0.0, 0.0) == model.A());
}

TEST_CASE("C and D give the outputs of eq. 6", "[plant][state_space]") {
  const QuarterSeatModel model(OddPlant());
  const auto c = model.C();
  const auto d = model.D();
  scenarios::Rng rng(13);
  for (int trial = 0; trial < kTrials; ++trial) {
    const State z = RandomState(rng);
    const Eigen::Vector2d u(rng.Uniform(-2000.0, 2000.0), rng.Uniform(-0.05, 0.05));
    AppliedForces f;
    f.stroke_force_n = u[0];
    const State dz = model.Derivative(z, u[1], f);
    const Eigen::Matrix<double, 5, 1> y = c * z + d * u;
    const Eigen::Matrix<double, 5, 1> scale = c.cwiseAbs() * z.cwiseAbs() + d.cwiseAbs() * u.cwiseAbs();
    // Y = [ż_s, z̈_s, ż_v, z_v − z_t, z_s]
    CHECK(y[0] == z[kVs]);
    CHECK(std::abs(y[1] - dz[kVs]) <= 1e-12 * scale[1]);
    CHECK(y[2] == z[kVv]);
    CHECK_THAT(y[3], WithinAbs(z[kZv] - z[kZt], 1e-15));
    CHECK(y[4] == z[kZs]);
  }
}

TEST_CASE("Fluid inertia enters the mass matrix exactly", "[plant][inertia]") {
  // with m_f > 0 the accelerations must satisfy eq. 5 rows 1–2 with F_d = F + m_f (z̈_s − z̈_v)
  const PlantParams p = OddPlant();
  const QuarterSeatModel model(p);
  scenarios::Rng rng(14);
  for (const double m_f : {0.05, 0.6638, 5.0, 50.0}) {
    for (int trial = 0; trial < kTrials; ++trial) {
      const State z = RandomState(rng);
      const double z0 = rng.Uniform(-0.05, 0.05);
      AppliedForces f;
      f.stroke_force_n = rng.Uniform(-2000.0, 2000.0);
      f.stroke_inertia_kg = m_f;
      f.seat_force_n = rng.Uniform(-200.0, 200.0);
      const State dz = model.Derivative(z, z0, f);
      const double xdd = dz[kVs] - dz[kVv];
      const double f_d = f.stroke_force_n + m_f * xdd;
      const double x = Stroke(z);
      const double xd = StrokeRate(z);
      const double link = p.c_s_n_s_per_m * xd + p.k_s_n_per_m * x;
      const double susp =
          p.c_v_n_s_per_m * (z[kVv] - z[kVt]) + p.k_v_n_per_m * (z[kZv] - z[kZt]);
      const double res_s = p.m_s_kg * dz[kVs] - (-link - f_d + f.seat_force_n);
      const double res_v = p.m_v_kg * dz[kVv] - (link + f_d - susp);
      const double scale = std::abs(link) + std::abs(f.stroke_force_n) + std::abs(m_f * xdd) +
                           std::abs(susp) + std::abs(f.seat_force_n) +
                           p.m_s_kg * std::abs(dz[kVs]) + p.m_v_kg * std::abs(dz[kVv]);
      INFO("m_f = " << m_f << ", residuals " << res_s << ", " << res_v);
      CHECK(std::abs(res_s) <= 1e-12 * scale);
      CHECK(std::abs(res_v) <= 1e-12 * scale);
      // the tyre row and the kinematic rows do not see the inertia
      AppliedForces no_inertia = f;
      no_inertia.stroke_inertia_kg = 0.0;
      const State dz0 = model.Derivative(z, z0, no_inertia);
      CHECK(dz[kZs] == dz0[kZs]);
      CHECK(dz[kZv] == dz0[kZv]);
      CHECK(dz[kZt] == dz0[kZt]);
      CHECK(dz[kVt] == dz0[kVt]);
    }
  }
}

TEST_CASE("Fluid inertia conserves momentum between seat and body", "[plant][inertia]") {
  // the inertia force is internal to the stroke: m_s z̈_s + m_v z̈_v does not depend on m_f
  const PlantParams p = OddPlant();
  const QuarterSeatModel model(p);
  scenarios::Rng rng(15);
  for (int trial = 0; trial < kTrials; ++trial) {
    const State z = RandomState(rng);
    AppliedForces f;
    f.stroke_force_n = rng.Uniform(-2000.0, 2000.0);
    const State d0 = model.Derivative(z, 0.0, f);
    f.stroke_inertia_kg = 3.0;
    const State d1 = model.Derivative(z, 0.0, f);
    const double m0 = p.m_s_kg * d0[kVs] + p.m_v_kg * d0[kVv];
    const double m1 = p.m_s_kg * d1[kVs] + p.m_v_kg * d1[kVv];
    CHECK_THAT(m1, WithinAbs(m0, 1e-9 * (std::abs(m0) + p.m_s_kg * std::abs(d0[kVs]))));
  }
}

TEST_CASE("Static equilibrium: a level road and zero state stay at rest", "[plant]") {
  const QuarterSeatModel model(PlantParams{});
  CHECK(model.Derivative(State::Zero(), 0.0, AppliedForces{}) == State::Zero());
  // a uniform lift of everything with the road is also an equilibrium
  State z = State::Zero();
  z[kZs] = z[kZv] = z[kZt] = 0.03;
  CHECK(model.Derivative(z, 0.03, AppliedForces{}).cwiseAbs().maxCoeff() < 1e-12);
}

TEST_CASE("PlantParams validation names the field and the range", "[plant][params]") {
  CHECK_NOTHROW(QuarterSeatModel(PlantParams{}));

  SECTION("negative seat mass") {
    PlantParams p;
    p.m_s_kg = -80.0;
    CHECK_THROWS_AS(QuarterSeatModel(p), std::invalid_argument);
    CHECK_THROWS_WITH(QuarterSeatModel(p),
                      Contains("m_s_kg") && Contains("-80") && Contains("(0, inf)"));
  }
  SECTION("zero masses") {
    for (const auto field : {&PlantParams::m_s_kg, &PlantParams::m_v_kg, &PlantParams::m_t_kg}) {
      PlantParams p;
      p.*field = 0.0;
      CHECK_THROWS_AS(QuarterSeatModel(p), std::invalid_argument);
    }
    PlantParams p;
    p.m_t_kg = 0.0;
    CHECK_THROWS_WITH(QuarterSeatModel(p), Contains("plant.m_t_kg") && Contains("= 0"));
  }
  SECTION("negative stiffness") {
    PlantParams p;
    p.k_s_n_per_m = -1.0;
    CHECK_THROWS_AS(QuarterSeatModel(p), std::invalid_argument);
    CHECK_THROWS_WITH(QuarterSeatModel(p), Contains("k_s_n_per_m") && Contains("[0, inf)"));
    p = PlantParams{};
    p.k_t_n_per_m = -2e5;
    CHECK_THROWS_WITH(QuarterSeatModel(p), Contains("k_t_n_per_m"));
    p = PlantParams{};
    p.k_v_n_per_m = -1.0;
    CHECK_THROWS_WITH(QuarterSeatModel(p), Contains("k_v_n_per_m"));
  }
  SECTION("negative damping") {
    PlantParams p;
    p.c_s_n_s_per_m = -1.0;
    CHECK_THROWS_WITH(QuarterSeatModel(p), Contains("c_s_n_s_per_m"));
    p = PlantParams{};
    p.c_v_n_s_per_m = -1.0;
    CHECK_THROWS_WITH(QuarterSeatModel(p), Contains("c_v_n_s_per_m"));
  }
  SECTION("non-finite values") {
    PlantParams p;
    p.m_v_kg = std::nan("");
    CHECK_THROWS_WITH(QuarterSeatModel(p), Contains("m_v_kg"));
    p = PlantParams{};
    p.k_s_n_per_m = kInf;
    CHECK_THROWS_WITH(QuarterSeatModel(p), Contains("k_s_n_per_m"));
  }
  SECTION("a seat without its own spring or damper is allowed") {
    PlantParams p;
    p.k_s_n_per_m = 0.0;
    p.c_s_n_s_per_m = 0.0;
    CHECK_NOTHROW(QuarterSeatModel(p));
  }
}

TEST_CASE("ReferenceParams validation names the field", "[plant][params]") {
  ReferenceParams r;
  r.c_sky_n_s_per_m = -1.0;
  CHECK_THROWS_AS(r.Validate(), std::invalid_argument);
  CHECK_THROWS_WITH(r.Validate(), Contains("reference.c_sky_n_s_per_m") && Contains("[0, inf)"));
}

}  // namespace
}  // namespace seatbench::plant
