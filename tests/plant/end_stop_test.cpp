// End stops (docs/model.md §12.1): zero in the free stroke, continuous at contact, pushing only,
// and a drop onto a stop gives back its energy less the contact damping's work.
#include "plant/end_stop.hpp"

#include <catch2/catch.hpp>
#include <cmath>

#include "plant/quarter_seat_model.hpp"
#include "plant/rk4.hpp"

namespace seatbench::plant {
namespace {

using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;

EndStopParams Stops() {
  EndStopParams p;
  p.enabled = true;
  return p;
}

TEST_CASE("end stop: no force in the free stroke, pushes back beyond it on either side", "[end_stop]") {
  const EndStopParams p = Stops();
  for (double x : {-0.04, -0.02, 0.0, 0.01, 0.04}) {
    for (double v : {-2.0, 0.0, 2.0}) CHECK(EndStopForce(p, x, v) == 0.0);
  }
  // 5 mm in at rest: k δ + k3 δ³, resisting the stroke (positive for x > 0, as F_d)
  const double delta = 0.005;
  const double spring = p.k_n_per_m * delta + p.k3_n_per_m3 * delta * delta * delta;
  CHECK_THAT(EndStopForce(p, p.free_stroke_m + delta, 0.0), WithinRel(spring, 1e-12));
  CHECK_THAT(EndStopForce(p, -p.free_stroke_m - delta, 0.0), WithinRel(-spring, 1e-12));
}

TEST_CASE("end stop: the force is continuous at contact, at any entry speed", "[end_stop]") {
  const EndStopParams p = Stops();
  for (double v : {0.1, 1.0, 5.0}) {
    // δ into the stop the force is O(δ): (k + k3 δ²) δ plus the ramped damping c (δ/δ_r) v
    for (double eps : {1e-6, 1e-9, 1e-12}) {
      const double delta = EndStopPenetration(p, p.free_stroke_m + eps);  // eps as represented
      REQUIRE(delta > 0.0);
      REQUIRE(delta < 2.0 * eps);
      const double bound =
          (p.k_n_per_m + p.k3_n_per_m3 * delta * delta + p.c_n_s_per_m * v / p.damping_ramp_m) * delta * (1.0 + 1e-12);
      CHECK(std::abs(EndStopForce(p, p.free_stroke_m + eps, v)) <= bound);
      CHECK(std::abs(EndStopForce(p, -p.free_stroke_m - eps, -v)) <= bound);
    }
  }
  // with no ramp the literal form of docs/model.md §12.1 jumps to c·v at the first contact
  EndStopParams literal = p;
  literal.damping_ramp_m = 0.0;
  CHECK_THAT(EndStopForce(literal, p.free_stroke_m + 1e-12, 1.0), WithinRel(p.c_n_s_per_m, 1e-6));
}

TEST_CASE("end stop: it only pushes, never pulls the stroke into the stop", "[end_stop]") {
  const EndStopParams p = Stops();
  for (double delta = 1e-4; delta < 0.03; delta += 1e-3) {
    for (double v = -20.0; v <= 20.0; v += 0.5) {
      // leaving the stop fast, the damping would outweigh the spring: the force is then 0
      CHECK(EndStopForce(p, p.free_stroke_m + delta, v) >= 0.0);
      CHECK(EndStopForce(p, -p.free_stroke_m - delta, -v) <= 0.0);
    }
  }
  CHECK(EndStopForce(p, p.free_stroke_m + 0.01, -100.0) == 0.0);
}

// a mass moving at v0 towards a stop with no other force: RK4 through the contact and out
struct Drop {
  double exit_speed_m_per_s;
  double damping_work_j;
  double peak_penetration_m;
};

Drop DropOntoStop(const EndStopParams& p, double mass_kg, double v0) {
  using X = Eigen::Matrix<double, 3, 1>;  // x, ẋ, damping work so far
  X s(p.free_stroke_m - 1e-3, v0, 0.0);
  const double h = 1e-6;
  double peak = 0.0;
  const auto f = [&](const X& y, double) {
    const double force = EndStopForce(p, y[0], y[1]);
    // the damping's share of the force times the speed: the power it takes out
    const double delta = EndStopPenetration(p, y[0]);
    const double spring = delta > 0.0 ? p.k_n_per_m * delta + p.k3_n_per_m3 * delta * delta * delta : 0.0;
    const double damping = force - spring;
    X d;
    d << y[1], -force / mass_kg, damping * y[1];
    return d;
  };
  while (s[1] > 0.0 || EndStopPenetration(p, s[0]) > -1e-3) {
    s = Rk4Step<3>(s, h, f);
    peak = std::max(peak, EndStopPenetration(p, s[0]));
  }
  return {-s[1], s[2], peak};
}

TEST_CASE("end stop: a drop returns its energy less the contact damping's work", "[end_stop]") {
  const double m = 80.0;
  const double v0 = 0.8;
  const double e0 = 0.5 * m * v0 * v0;
  SECTION("undamped: the rebound speed equals the entry speed (elastic)") {
    EndStopParams p = Stops();
    p.c_n_s_per_m = 0.0;
    const Drop d = DropOntoStop(p, m, v0);
    CHECK_THAT(d.exit_speed_m_per_s, WithinRel(v0, 1e-9));
    CHECK(d.damping_work_j == 0.0);
    // the peak penetration solves ½ m v0² = ½ k δ² + ¼ k3 δ⁴ (closed form for δ²)
    const double k = p.k_n_per_m;
    const double k3 = p.k3_n_per_m3;
    const double delta2 = (-0.5 * k + std::sqrt(0.25 * k * k + k3 * e0)) / (0.5 * k3);
    CHECK_THAT(d.peak_penetration_m, WithinRel(std::sqrt(delta2), 1e-6));
  }
  SECTION("damped: ½ m v1² = ½ m v0² − ∫ F_damping ẋ dt") {
    const EndStopParams p = Stops();
    const Drop d = DropOntoStop(p, m, v0);
    CHECK(d.damping_work_j > 0.01 * e0);
    CHECK(d.exit_speed_m_per_s < v0);
    CHECK_THAT(0.5 * m * d.exit_speed_m_per_s * d.exit_speed_m_per_s, WithinRel(e0 - d.damping_work_j, 1e-8));
  }
}

TEST_CASE("end stop: the plant feels it on the stroke, and not at all when it is off", "[end_stop]") {
  const PlantParams params;
  const QuarterSeatModel free_model(params);
  const QuarterSeatModel stopped(params, Stops());
  State z = State::Zero();
  z[kZs] = 0.05;  // 10 mm into the stop, seat above the body
  z[kVs] = 0.3;
  const State a = free_model.Derivative(z, 0.0, {});
  const State b = stopped.Derivative(z, 0.0, {});
  const double f_es = EndStopForce(Stops(), Stroke(z), StrokeRate(z));
  CHECK(f_es > 0.0);
  CHECK_THAT(b[kVs], WithinRel(a[kVs] - f_es / params.m_s_kg, 1e-12));
  CHECK_THAT(b[kVv], WithinRel(a[kVv] + f_es / params.m_v_kg, 1e-12));
  // enabled = false: the same bits as a model built without end stops
  EndStopParams off = Stops();
  off.enabled = false;
  const State c = QuarterSeatModel(params, off).Derivative(z, 0.0, {});
  CHECK(c == a);
}

}  // namespace
}  // namespace seatbench::plant
