#include "plant/half_vehicle.hpp"

#include <catch2/catch.hpp>
#include <stdexcept>

namespace seatbench::plant {
namespace {

using Catch::Matchers::Contains;
using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;

// eq. 1–3: the three point masses keep the body's mass, centre of mass and pitch inertia
TEST_CASE("DistributeMass keeps mass and centre of mass and pitch inertia (eq. 1-3)",
          "[plant][half_vehicle]") {
  // asymmetric axles, so a swap of l1 and l2 shows up
  const HalfVehicleParams cases[] = {
      {1200.0, 1.2, 1.2, 1.2},  // ε = 1
      {1500.0, 1.25, 1.1, 1.6},
      {900.0, 1.0, 0.9, 1.4},
      {2000.0, 1.5, 1.3, 1.5},  // ε > 1: negative contact mass
  };
  for (const auto& hv : cases) {
    const MassDistribution d = DistributeMass(hv);
    INFO("m = " << hv.m_kg << ", rho_y = " << hv.rho_y_m << ", l1 = " << hv.l1_m
                << ", l2 = " << hv.l2_m << " -> m_q = " << d.m_q_kg << ", m_h = " << d.m_h_kg
                << ", m_c = " << d.m_c_kg);
    // eq. 1
    CHECK_THAT(d.m_q_kg + d.m_h_kg + d.m_c_kg, WithinRel(hv.m_kg, 1e-12));
    // eq. 2: front and rear moments about the centre of mass balance
    CHECK_THAT(d.m_q_kg * hv.l1_m, WithinRel(d.m_h_kg * hv.l2_m, 1e-12));
    // eq. 3: pitch inertia
    CHECK_THAT(d.m_q_kg * hv.l1_m * hv.l1_m + d.m_h_kg * hv.l2_m * hv.l2_m,
               WithinRel(hv.m_kg * hv.rho_y_m * hv.rho_y_m, 1e-12));
    CHECK_THAT(d.epsilon, WithinRel(hv.rho_y_m * hv.rho_y_m / (hv.l1_m * hv.l2_m), 1e-14));
  }
}

TEST_CASE("DistributeMass: the front axle (l1) carries more when it is closer",
          "[plant][half_vehicle]") {
  // l1 = 1.0 m to the front, l2 = 1.5 m to the rear: 60 % of the axle mass sits at the front
  const MassDistribution d = DistributeMass({1000.0, 1.2247448713915890, 1.0, 1.5});  // ε = 1
  CHECK_THAT(d.epsilon, WithinRel(1.0, 1e-12));
  CHECK_THAT(d.m_q_kg, WithinRel(600.0, 1e-12));
  CHECK_THAT(d.m_h_kg, WithinRel(400.0, 1e-12));
  CHECK_THAT(d.m_c_kg, WithinAbs(0.0, 1e-9));
}

TEST_CASE("epsilon = 1 gives m_c = 0 and decoupled quarter models", "[plant][half_vehicle]") {
  const MassDistribution d = DistributeMass({1200.0, 1.2, 1.2, 1.2});
  CHECK_THAT(d.epsilon, WithinRel(1.0, 1e-15));
  CHECK_THAT(d.m_c_kg, WithinAbs(0.0, 1e-12));
  CHECK_THAT(d.m_q_kg, WithinRel(600.0, 1e-14));
  CHECK_THAT(d.m_h_kg, WithinRel(600.0, 1e-14));
  // ε < 1 gives a positive contact mass, ε > 1 a negative one
  CHECK(DistributeMass({1200.0, 1.0, 1.2, 1.2}).m_c_kg > 0.0);
  CHECK(DistributeMass({1200.0, 1.4, 1.2, 1.2}).m_c_kg < 0.0);
}

TEST_CASE("HalfVehicleParams validation names the field", "[plant][half_vehicle][params]") {
  CHECK_THROWS_AS(DistributeMass({0.0, 1.2, 1.2, 1.2}), std::invalid_argument);
  CHECK_THROWS_WITH(DistributeMass({-5.0, 1.2, 1.2, 1.2}),
                    Contains("half_vehicle.m_kg") && Contains("(0, inf)"));
  CHECK_THROWS_WITH(DistributeMass({1200.0, 0.0, 1.2, 1.2}), Contains("rho_y_m"));
  CHECK_THROWS_WITH(DistributeMass({1200.0, 1.2, -1.0, 1.2}), Contains("l1_m"));
  CHECK_THROWS_WITH(DistributeMass({1200.0, 1.2, 1.2, 0.0}), Contains("l2_m"));
}

}  // namespace
}  // namespace seatbench::plant
