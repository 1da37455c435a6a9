// The one actuation path (docs/model.md §6) and the semi-active gate (eq. 22).
#include "controllers/actuation.hpp"

#include <catch2/catch.hpp>
#include <cmath>

namespace seatbench::controllers {
namespace {

using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;

const damper::MrTanhDamper& Damper() {
  static const damper::MrTanhDamper d{damper::MrDamperParams{}};
  return d;
}

// seat velocity ż_s, body velocity ż_v; stroke x = z_s − z_v = 0.01 m
Observation WithVelocities(double seat, double body) {
  Observation o;
  o.plant << 0.02, seat, 0.01, body, 0.0, 0.0;
  o.stroke_accel_m_per_s2 = 2.0;
  return o;
}

Command Force(double f) {
  Command c;
  c.force_n = f;
  return c;
}

Actuator Make(ActuationLayer layer, bool gate) {
  ActuationParams p;
  p.layer = layer;
  p.semi_active_gate = gate;
  return Actuator(p, Damper());
}

TEST_CASE("semi-active gate (eq. 22): pass F_d only when zs_dot (zs_dot - zv_dot) >= 0",
          "[actuation]") {
  const auto layer = GENERATE(ActuationLayer::kIdealActive, ActuationLayer::kIdealSemiactive);
  Actuator on = Make(layer, true);
  Actuator off = Make(layer, false);
  // ż_s (ż_s − ż_v) = 0.1·(0.1 − 0.3) < 0: gated to zero
  const Observation against = WithVelocities(0.1, 0.3);
  CHECK(on.Apply(Force(250.0), against).force_n == 0.0);
  CHECK(on.Apply(Force(250.0), against).demanded_force_n == 0.0);
  CHECK(off.Apply(Force(250.0), against).force_n == 250.0);
  CHECK(off.Apply(Force(250.0), against).demanded_force_n == 250.0);
  // 0.1·(0.1 + 0.1) > 0 and −0.2·(−0.2 − 0.1) > 0: passed
  CHECK(on.Apply(Force(250.0), WithVelocities(0.1, -0.1)).force_n == 250.0);
  CHECK(on.Apply(Force(-40.0), WithVelocities(-0.2, 0.1)).force_n == -40.0);
  // the boundary (ż_s = 0, or ż_s = ż_v) passes: the condition is ≥ 0
  CHECK(on.Apply(Force(250.0), WithVelocities(0.0, 0.3)).force_n == 250.0);
  CHECK(on.Apply(Force(250.0), WithVelocities(0.3, 0.3)).force_n == 250.0);
  // the ideal layers apply a force, not the damper
  CHECK_FALSE(on.Apply(Force(250.0), against).drives_damper);
}

TEST_CASE("ideal_active applies the force as is, ideal_semiactive only while dissipative",
          "[actuation]") {
  const damper::TanhCoefficients coeffs = Damper().At(0.0);
  SECTION("ideal_active") {
    Actuator a = Make(ActuationLayer::kIdealActive, false);
    const Actuation act = a.Apply(Force(300.0), WithVelocities(0.1, 0.3));
    for (const double xd : {-0.2, 0.0, 0.2}) {
      const plant::AppliedForces f = a.StrokeForces(act, coeffs, 0.01, xd, 1.0);
      CHECK(f.stroke_force_n == 300.0);
      CHECK(f.stroke_inertia_kg == 0.0);
      CHECK(f.seat_force_n == 0.0);
    }
  }
  SECTION("ideal_semiactive: 0 when F xdot < 0") {
    Actuator a = Make(ActuationLayer::kIdealSemiactive, false);
    const Actuation pushing = a.Apply(Force(300.0), WithVelocities(0.1, 0.3));
    CHECK(pushing.clip_when_active);
    CHECK(a.StrokeForces(pushing, coeffs, 0.01, -0.2, 1.0).stroke_force_n == 0.0);
    CHECK(a.StrokeForces(pushing, coeffs, 0.01, 0.2, 1.0).stroke_force_n == 300.0);
    CHECK(a.StrokeForces(pushing, coeffs, 0.01, 0.0, 1.0).stroke_force_n == 300.0);
    const Actuation pulling = a.Apply(Force(-300.0), WithVelocities(0.1, 0.3));
    CHECK(a.StrokeForces(pulling, coeffs, 0.01, 0.2, 1.0).stroke_force_n == 0.0);
    CHECK(a.StrokeForces(pulling, coeffs, 0.01, -0.2, 1.0).stroke_force_n == -300.0);
    CHECK(a.StrokeForces(pulling, coeffs, 0.01, -0.2, 1.0).stroke_inertia_kg == 0.0);
  }
}

TEST_CASE("mr layer: a voltage in [0, phi_max] whose force tracks the demand where reachable",
          "[actuation]") {
  Actuator a = Make(ActuationLayer::kMr, false);
  const double phi_max = Damper().phi_max_v();
  int reachable = 0;
  for (const double xd : {-0.5, -0.05, 0.0, 0.05, 0.5}) {
    for (const double f_des : {-3000.0, -500.0, -50.0, 0.0, 50.0, 500.0, 3000.0}) {
      INFO("stroke rate " << xd << ", F_des " << f_des);
      Observation o = WithVelocities(0.2 + xd, 0.2);  // gate off anyway; ẋ = xd
      const Actuation act = a.Apply(Force(f_des), o);
      CHECK(act.drives_damper);
      CHECK(act.demanded_force_n == f_des);
      REQUIRE(act.voltage_v >= 0.0);
      REQUIRE(act.voltage_v <= phi_max);
      // inside the damper's force range at this state the exact inverse meets the demand
      const double x = plant::Stroke(o.plant);
      const double ends[2] = {Damper().Force(0.0, x, xd, o.stroke_accel_m_per_s2),
                              Damper().Force(phi_max, x, xd, o.stroke_accel_m_per_s2)};
      const double produced = Damper().Force(act.voltage_v, x, xd, o.stroke_accel_m_per_s2);
      if (f_des > std::min(ends[0], ends[1]) && f_des < std::max(ends[0], ends[1])) {
        ++reachable;
        CHECK_THAT(produced, WithinAbs(f_des, 1e-3));
      }
      // never worse than either end of the voltage range
      CHECK(std::abs(produced - f_des) <=
            std::min(std::abs(ends[0] - f_des), std::abs(ends[1] - f_des)) + 1e-3);
    }
  }
  CHECK(reachable > 0);
  // the held actuation drives the damper model at that voltage
  const Actuation act = a.Apply(Force(500.0), WithVelocities(0.4, 0.2));
  const damper::TanhCoefficients c = Damper().At(act.voltage_v);
  const plant::AppliedForces f = a.StrokeForces(act, c, 0.01, 0.2, 1.0);
  CHECK_THAT(f.stroke_force_n, WithinRel(Damper().ForceWithoutInertia(c, 0.01, 0.2, 1.0), 1e-15));
  CHECK(f.stroke_inertia_kg == c.m_f_kg);
}

TEST_CASE("a voltage command (passive) drives the damper directly, ungated", "[actuation]") {
  const auto layer =
      GENERATE(ActuationLayer::kIdealActive, ActuationLayer::kIdealSemiactive, ActuationLayer::kMr);
  Actuator a = Make(layer, true);
  Command v;
  v.force_based = false;
  v.voltage_v = 1.2;
  // against the gate's condition: a voltage command is not gated
  const Actuation act = a.Apply(v, WithVelocities(0.1, 0.3));
  CHECK(act.drives_damper);
  CHECK(act.voltage_v == 1.2);
  CHECK(std::isnan(act.demanded_force_n));
  const damper::TanhCoefficients c = Damper().At(1.2);
  const plant::AppliedForces f = a.StrokeForces(act, c, 0.01, -0.2, -1.0);
  CHECK_THAT(f.stroke_force_n, WithinRel(Damper().ForceWithoutInertia(c, 0.01, -0.2, -1.0), 1e-15));
  CHECK(f.stroke_inertia_kg == c.m_f_kg);
  // saturated to [0, φ_max]
  v.voltage_v = 10.0;
  CHECK(a.Apply(v, WithVelocities(0.1, 0.3)).voltage_v == Damper().phi_max_v());
  v.voltage_v = -1.0;
  CHECK(a.Apply(v, WithVelocities(0.1, 0.3)).voltage_v == 0.0);
}

}  // namespace
}  // namespace seatbench::controllers
