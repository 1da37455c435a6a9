// docs/model.md §5 force laws on one hand-built observation, the expected forces worked out by hand.
#include <catch2/catch.hpp>
#include <cmath>

#include "controllers/backstepping_smc.hpp"
#include "controllers/fuzzy_smc.hpp"
#include "controllers/passive.hpp"
#include "controllers/registry.hpp"
#include "controllers/skyhook_backstepping.hpp"
#include "controllers/smc.hpp"
#include "controllers/tracking.hpp"
#include "tests/controllers/closed_loop.hpp"

namespace seatbench::controllers {
namespace {

using testing::Make;

using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;

// Z = [z_s, ż_s, z_v, ż_v, z_t, ż_t], reference likewise; default plant (m_s 80, k_s 1e4,
// c_s 500). By hand:
//   e1 = 3e-4, e2 = 0.012 − 0.010 = 0.002, e3 = 0.30 − 0.25 = 0.05,
//   Δz_v = 0.004 − 0.005 = −0.001, Δż_v = −0.10 − (−0.05) = −0.05, c_sh ż_rs = 2000·0.25 = 500,
//   N = −1e4·0.002 − 500·0.05 + 1e4·(−0.001) + 500·(−0.05) + 500 = −20 − 25 − 10 − 25 + 500 = 420 N
Observation HandObservation() {
  Observation o;
  o.time_s = 0.0;
  o.dt_s = 1e-3;
  o.plant << 0.012, 0.30, 0.004, -0.10, 0.001, 0.2;
  o.reference << 0.010, 0.25, 0.005, -0.05, 0.0, 0.0;
  o.c_sh_n_s_per_m = 2000.0;
  o.e1_m_s = 3e-4;
  o.stroke_accel_m_per_s2 = 1.0;
  return o;
}


TEST_CASE("tracking terms: e1, e2, e3 and N of eq. 11-13", "[force_law]") {
  const TrackingTerms t = ComputeTracking(HandObservation(), plant::PlantParams{});
  CHECK_THAT(t.e1_m_s, WithinRel(3e-4, 1e-12));
  CHECK_THAT(t.e2_m, WithinRel(0.002, 1e-9));
  CHECK_THAT(t.e3_m_per_s, WithinRel(0.05, 1e-12));
  CHECK_THAT(t.n_n, WithinRel(420.0, 1e-12));
}

TEST_CASE("smc force: N + m_s(c1 e2 + c2 e3) + eps m_s sgn(s)", "[force_law]") {
  // s = 25·3e-4 + 10·0.002 + 0.05 = 0.0775 > 0
  // F = 420 + 80 (25·0.002 + 10·0.05) + 3·80 = 420 + 44 + 240 = 704 N
  const Command c = Make("smc")->Step(HandObservation());
  CHECK(c.force_based);
  CHECK_THAT(c.sliding_surface, WithinRel(0.0775, 1e-12));
  CHECK_THAT(c.force_n, WithinRel(704.0, 1e-12));
  // sat(s/Φ) with Φ = 0.1: 0.775, F = 420 + 44 + 3·80·0.775 = 650 N
  const Command b =
      Make("smc", {{"switching", "sat"}, {"boundary_layer", 0.1}})->Step(HandObservation());
  CHECK_THAT(b.force_n, WithinRel(650.0, 1e-12));
}

TEST_CASE("fuzzy_smc force: smc with eps from the fuzzy system", "[force_law]") {
  // first sample: ṡ = 0 (no previous s); s/s_scale = 0.0775/0.05 > 1 saturates to PB, ṡ is ZE:
  // the rule (PB, ZE) fires alone with strength 1 on output level 2 (M, peak ε_max/2 = 3),
  // whose centroid is its peak, so ε = 3 and the force is the smc one, 704 N
  const auto c = Make("fuzzy_smc");
  const Command first = c->Step(HandObservation());
  CHECK_THAT(first.sliding_surface, WithinRel(0.0775, 1e-12));
  CHECK_THAT(first.force_n, WithinRel(704.0, 1e-12));
  // the same observation again: ṡ = 0 from the backward difference, same force
  CHECK_THAT(c->Step(HandObservation()).force_n, WithinRel(704.0, 1e-12));
}

TEST_CASE("skyhook_backstepping force: N + 3 z3 m_s - 2 z1 m_s - z2 m_s", "[force_law]") {
  // z1 = 3e-4, z2 = 0.002 + 3e-4 = 0.0023, z3 = 0.05 + 2·0.0023 = 0.0546
  // F = 420 + 3·0.0546·80 − 2·3e-4·80 − 0.0023·80 = 420 + 13.104 − 0.048 − 0.184 = 432.872 N
  const Command c = Make("skyhook_backstepping")->Step(HandObservation());
  CHECK(c.force_based);
  CHECK(std::isnan(c.sliding_surface));
  CHECK_THAT(c.force_n, WithinRel(432.872, 1e-12));
}

TEST_CASE("backstepping_smc force: eq. 19", "[force_law]") {
  // z1 = 3e-4, z2 = 0.0023, s = e3 + e2 + c1 z2 + z1 = 0.05 + 0.002 + 0.023 + 0.0003 = 0.0753
  // F = N + (c1+1)(e3+e2) m_s + η m_s sgn(s) + z2 m_s = 420 + 11·0.052·80 + 240 + 0.184
  //   = 420 + 45.76 + 240 + 0.184 = 705.944 N
  const Command c = Make("backstepping_smc")->Step(HandObservation());
  CHECK_THAT(c.sliding_surface, WithinRel(0.0753, 1e-12));
  CHECK_THAT(c.force_n, WithinRel(705.944, 1e-12));
  // sat with Φ = 0.1: sat = 0.753, η m_s sat = 180.72 → 646.664 N
  const Command b = Make("backstepping_smc", {{"switching", "sat"}, {"boundary_layer", 0.1}})
                        ->Step(HandObservation());
  CHECK_THAT(b.force_n, WithinRel(646.664, 1e-12));
  // plant and reference swapped, e1 negated: every error flips sign, s → −0.0753, and
  // N' = 20 + 25 + 10 + 25 + 2000·0.30 = 680 N (ż_rs is now 0.30)
  Observation m = HandObservation();
  std::swap(m.plant, m.reference);
  m.e1_m_s = -m.e1_m_s;
  const Command mirrored = Make("backstepping_smc")->Step(m);
  CHECK_THAT(mirrored.sliding_surface, WithinRel(-0.0753, 1e-12));
  // F' = 680 − 45.76 − 240 − 0.184 = 394.056 N
  CHECK_THAT(mirrored.force_n, WithinRel(394.056, 1e-12));
}

TEST_CASE("passive: a constant voltage command", "[force_law]") {
  const Command c = Make("passive")->Step(HandObservation());
  CHECK_FALSE(c.force_based);
  CHECK(c.voltage_v == 0.0);
  CHECK(std::isnan(c.sliding_surface));
  CHECK(Make("passive", {{"voltage_v", 1.5}})->Step(HandObservation()).voltage_v == 1.5);
}

TEST_CASE("every law: a non-finite observation gives the zero-force command", "[force_law]") {
  const auto& entry = Registry()[GENERATE(range(std::size_t{0}, Registry().size()))];
  INFO(entry.name);
  Observation o = HandObservation();
  o.plant[1] = std::numeric_limits<double>::quiet_NaN();
  const Command c = Make(entry.name)->Step(o);
  CHECK(c.force_based);
  CHECK(c.force_n == 0.0);
  Observation d = HandObservation();
  d.dt_s = 0.0;
  CHECK(Make(entry.name)->Step(d).force_n == 0.0);
}

}  // namespace
}  // namespace seatbench::controllers
