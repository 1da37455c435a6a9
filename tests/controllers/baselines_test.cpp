// The extra baselines of docs/model.md §5 (beyond the paper): each law against its defining condition
// or force, written out here from the literature, on a deterministic spread of observations.
#include <Eigen/Dense>
#include <Eigen/Eigenvalues>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <vector>

#include "controllers/actuation.hpp"
#include "controllers/lqr_clipped.hpp"
#include "controllers/registry.hpp"
#include "plant/quarter_seat_model.hpp"
#include "scenarios/rng.hpp"
#include "tests/controllers/closed_loop.hpp"

namespace seatbench::controllers {
namespace {

using testing::Make;

using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;
using plant::kVs;
using plant::kVv;

// velocities to ±0.5 m/s, seat accelerations to ±10 m/s², plus the boundaries the
// switching conditions meet: ż_s = 0, ż_v = 0, ẋ = 0, z̈_s = 0
std::vector<Observation> BaselineObservations(std::uint64_t seed, int count) {
  scenarios::Rng rng(seed);
  std::vector<Observation> out;
  for (int k = 0; k < count; ++k) {
    Observation o;
    for (int i = 0; i < 6; ++i) o.plant[i] = rng.Uniform(-1.0, 1.0) * (i % 2 == 0 ? 0.03 : 0.5);
    o.seat_accel_m_per_s2 = rng.Uniform(-10.0, 10.0);
    o.stroke_accel_m_per_s2 = rng.Uniform(-10.0, 10.0);
    out.push_back(o);
  }
  Observation o = out.front();
  o.plant[kVs] = 0.0;
  out.push_back(o);
  o = out.front();
  o.plant[kVv] = 0.0;
  out.push_back(o);
  o = out.front();
  o.plant[kVv] = o.plant[kVs];  // ẋ = 0
  out.push_back(o);
  o = out.front();
  o.seat_accel_m_per_s2 = 0.0;
  out.push_back(o);
  return out;
}


double StrokeRate(const Observation& o) { return o.plant[kVs] - o.plant[kVv]; }

TEST_CASE("skyhook_onoff: on exactly when zs_dot * x_dot > 0", "[baselines]") {
  const auto law = Make("skyhook_onoff", {{"on_voltage_v", 2.0}, {"off_voltage_v", 0.5}});
  int on = 0, off = 0;
  for (const Observation& o : BaselineObservations(11, 400)) {
    const Command c = law->Step(o);
    REQUIRE_FALSE(c.force_based);
    const bool condition = o.plant[kVs] * StrokeRate(o) > 0.0;
    CHECK(c.voltage_v == (condition ? 2.0 : 0.5));
    (condition ? on : off) += 1;
  }
  // both states are visited, the boundaries (product 0) are off
  CHECK(on > 100);
  CHECK(off > 100);
}

TEST_CASE("add: on exactly when zs_ddot * x_dot > 0, with the sampled seat acceleration",
          "[baselines]") {
  const auto law = Make("add");
  int on = 0;
  for (const Observation& o : BaselineObservations(12, 400)) {
    const Command c = law->Step(o);
    REQUIRE_FALSE(c.force_based);
    const bool condition = o.seat_accel_m_per_s2 * StrokeRate(o) > 0.0;
    CHECK(c.voltage_v == (condition ? 2.5 : 0.0));
    on += condition ? 1 : 0;
  }
  CHECK(on > 100);
  // the seat acceleration decides, not the seat velocity: flip only z̈_s
  Observation o;
  o.plant << 0.0, 0.2, 0.0, -0.1, 0.0, 0.0;  // ẋ = 0.3, ż_s·ẋ > 0
  o.seat_accel_m_per_s2 = -1.0;
  CHECK(law->Step(o).voltage_v == 0.0);
  o.seat_accel_m_per_s2 = 1.0;
  CHECK(law->Step(o).voltage_v == 2.5);
}

TEST_CASE("sh_add: skyhook's condition where |zs_ddot| <= alpha |zs_dot|, ADD's beyond",
          "[baselines]") {
  const auto sh = Make("skyhook_onoff");
  const auto add = Make("add");
  // α = 2π·1e6 rad/s: the skyhook band covers every sample with ż_s ≠ 0
  const auto slow = Make("sh_add", {{"crossover_hz", 1e6}});
  // α = 2π·1e-9 rad/s: the ADD band covers every sample with z̈_s ≠ 0
  const auto fast = Make("sh_add", {{"crossover_hz", 1e-9}});
  const auto mixed = Make("sh_add");  // 2.5 Hz
  const double alpha = 2.0 * std::numbers::pi * 2.5;
  int skyhook_band = 0, add_band = 0;
  for (const Observation& o : BaselineObservations(13, 400)) {
    if (o.plant[kVs] != 0.0) CHECK(slow->Step(o).voltage_v == sh->Step(o).voltage_v);
    if (o.seat_accel_m_per_s2 != 0.0) CHECK(fast->Step(o).voltage_v == add->Step(o).voltage_v);
    const double a = o.seat_accel_m_per_s2;
    const double v = alpha * o.plant[kVs];
    const bool in_skyhook_band = a * a <= v * v;
    const Command expected = in_skyhook_band ? sh->Step(o) : add->Step(o);
    CHECK(mixed->Step(o).voltage_v == expected.voltage_v);
    (in_skyhook_band ? skyhook_band : add_band) += 1;
  }
  CHECK(skyhook_band > 50);
  CHECK(add_band > 50);
}

TEST_CASE("skyhook_continuous: F = c_sky zs_dot clipped to the dissipative side",
          "[baselines]") {
  const auto law = Make("skyhook_continuous", {{"c_sky_n_s_per_m", 1500.0}});
  for (const Observation& o : BaselineObservations(14, 400)) {
    const Command c = law->Step(o);
    REQUIRE(c.force_based);
    CHECK_FALSE(c.eq22_gate);
    const double wanted = 1500.0 * o.plant[kVs];
    CHECK(c.force_n == (wanted * StrokeRate(o) > 0.0 ? wanted : 0.0));
    CHECK(c.force_n * StrokeRate(o) >= 0.0);
  }
}

TEST_CASE("groundhook: F = -c_gnd zv_dot clipped to the dissipative side", "[baselines]") {
  const auto law = Make("groundhook", {{"c_gnd_n_s_per_m", 1200.0}});
  int passed_where_eq22_cuts = 0;
  for (const Observation& o : BaselineObservations(15, 400)) {
    const Command c = law->Step(o);
    REQUIRE(c.force_based);
    CHECK_FALSE(c.eq22_gate);
    const double wanted = -1200.0 * o.plant[kVv];
    CHECK(c.force_n == (wanted * StrokeRate(o) > 0.0 ? wanted : 0.0));
    CHECK(c.force_n * StrokeRate(o) >= 0.0);
    if (c.force_n != 0.0 && o.plant[kVs] * StrokeRate(o) < 0.0) ++passed_where_eq22_cuts;
  }
  // groundhook's dissipative side differs from eq. 22's skyhook condition
  CHECK(passed_where_eq22_cuts > 20);
}

TEST_CASE("hybrid_skyhook_groundhook: alpha = 1 is skyhook, 0 is groundhook, between mixes",
          "[baselines]") {
  const double g = 1800.0;
  const auto sky = Make("skyhook_continuous", {{"c_sky_n_s_per_m", g}});
  const auto gnd = Make("groundhook", {{"c_gnd_n_s_per_m", g}});
  const auto one = Make("hybrid_skyhook_groundhook", {{"gain_n_s_per_m", g}, {"alpha", 1.0}});
  const auto zero = Make("hybrid_skyhook_groundhook", {{"gain_n_s_per_m", g}, {"alpha", 0.0}});
  const auto mix = Make("hybrid_skyhook_groundhook", {{"gain_n_s_per_m", g}, {"alpha", 0.3}});
  for (const Observation& o : BaselineObservations(16, 400)) {
    const double fs = sky->Step(o).force_n;
    const double fg = gnd->Step(o).force_n;
    CHECK(one->Step(o).force_n == fs);
    CHECK(zero->Step(o).force_n == fg);
    const Command m = mix->Step(o);
    CHECK_FALSE(m.eq22_gate);
    CHECK_THAT(m.force_n, WithinAbs(0.3 * fs + 0.7 * fg, 1e-12 * (std::abs(fs) + std::abs(fg))));
    CHECK(m.force_n * StrokeRate(o) >= 0.0);
  }
  CHECK_THROWS_WITH(Make("hybrid_skyhook_groundhook", {{"alpha", 1.5}}),
                    Catch::Matchers::Contains("$.controller.alpha"));
}

TEST_CASE("on-off laws: the off state may not exceed the on state", "[baselines]") {
  for (const char* name : {"skyhook_onoff", "add", "sh_add"}) {
    INFO(name);
    CHECK_THROWS_WITH(Make(name, {{"on_voltage_v", 1.0}, {"off_voltage_v", 2.0}}),
                      Catch::Matchers::Contains("off_voltage_v") &&
                          Catch::Matchers::Contains("on_voltage_v"));
    CHECK_NOTHROW(Make(name, {{"on_voltage_v", 1.0}, {"off_voltage_v", 1.0}}));
  }
}

TEST_CASE("self-clipped force laws bypass eq. 22's gate, the tracking laws do not",
          "[baselines][actuation]") {
  static const damper::MrTanhDamper damper{damper::MrDamperParams{}};
  ActuationParams p;
  p.layer = ActuationLayer::kIdealActive;
  p.semi_active_gate = true;
  Actuator actuator(p, damper);
  // ż_s = 0.1, ż_v = 0.3: ẋ = −0.2, ż_s·ẋ < 0 (eq. 22 cuts); groundhook: −ż_v·ẋ > 0
  Observation o;
  o.plant << 0.0, 0.1, 0.0, 0.3, 0.0, 0.0;
  const Command gnd = Make("groundhook")->Step(o);
  REQUIRE_THAT(gnd.force_n, WithinRel(-2000.0 * 0.3, 1e-12));
  CHECK(actuator.Apply(gnd, o).force_n == gnd.force_n);
  Command paper;
  paper.force_n = gnd.force_n;
  CHECK(actuator.Apply(paper, o).force_n == 0.0);
}

TEST_CASE("SolveCare: the scalar closed form", "[baselines][lqr]") {
  // ẋ = a x + b u, J = ∫ q x² + r u²: P = r (a + √(a² + b² q / r)) / b²
  for (const double a : {-3.0, 0.5, 2.0}) {
    const double b = 0.7, q = 4.0, r = 0.25;
    const Eigen::MatrixXd p = SolveCare(Eigen::MatrixXd::Constant(1, 1, a),
                                        Eigen::MatrixXd::Constant(1, 1, b),
                                        Eigen::MatrixXd::Constant(1, 1, q),
                                        Eigen::MatrixXd::Constant(1, 1, r));
    CHECK_THAT(p(0, 0), WithinRel(r * (a + std::sqrt(a * a + b * b * q / r)) / (b * b), 1e-12));
  }
  // an unstable mode the input cannot reach (b = 0) has no stabilising solution: refused
  const Eigen::MatrixXd one = Eigen::MatrixXd::Identity(1, 1);
  CHECK_THROWS_AS(SolveCare(one, Eigen::MatrixXd::Zero(1, 1), one, one), std::invalid_argument);
}

TEST_CASE("lqr_clipped: the gain solves the CARE on eq. 6 and stabilises the loop",
          "[baselines][lqr]") {
  const plant::PlantParams model;
  const LqrDesign d = DesignLqr(model, LqrClippedParams{});
  // Riccati residual, relative to the size of its terms
  const Eigen::Matrix<double, 6, 6> pb = d.p * d.b * d.b.transpose() * d.p / d.r;
  const Eigen::Matrix<double, 6, 6> res =
      d.a_tilde.transpose() * d.p + d.p * d.a_tilde - pb + d.q_tilde;
  const double scale = (d.a_tilde.transpose() * d.p).cwiseAbs().maxCoeff() +
                       pb.cwiseAbs().maxCoeff() + d.q_tilde.cwiseAbs().maxCoeff();
  INFO("residual " << res.cwiseAbs().maxCoeff() << " of scale " << scale);
  CHECK(res.cwiseAbs().maxCoeff() <= 1e-9 * scale);
  // P symmetric positive semi-definite
  CHECK((d.p - d.p.transpose()).cwiseAbs().maxCoeff() == 0.0);
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 6, 6>> pe(d.p);
  CHECK(pe.eigenvalues().minCoeff() >= -1e-9 * pe.eigenvalues().maxCoeff());
  // the closed loop A − B K of eq. 6 is stable
  const plant::QuarterSeatModel m(model);
  const Eigen::Matrix<double, 6, 6> closed = m.A() - m.B().col(0) * d.k;
  const Eigen::EigenSolver<Eigen::Matrix<double, 6, 6>> ce(closed);
  for (int i = 0; i < 6; ++i) CHECK(ce.eigenvalues()[i].real() < 0.0);
  // the law: F = −K Z where dissipative, else 0
  const auto law = Make("lqr_clipped");
  int active = 0;
  for (const Observation& o : BaselineObservations(17, 400)) {
    const Command c = law->Step(o);
    CHECK_FALSE(c.eq22_gate);
    const double f = -(d.k * o.plant)(0);
    CHECK(c.force_n == (f * StrokeRate(o) > 0.0 ? f : 0.0));
    active += c.force_n != 0.0 ? 1 : 0;
  }
  CHECK(active > 100);
}

TEST_CASE("lqr_clipped: a heavier force weight gives a smaller gain", "[baselines][lqr]") {
  const plant::PlantParams model;
  LqrClippedParams cheap, dear;
  cheap.force_scale_n = 5000.0;
  dear.force_scale_n = 200.0;
  CHECK(DesignLqr(model, dear).k.norm() < DesignLqr(model, cheap).k.norm());
}

TEST_CASE("the loop passes the previous sample's seat acceleration to the controller",
          "[baselines][simulation]") {
  const testing::ClosedLoopRun run = testing::RunIdealActive("add", Json::object(), 0.2, 0.0);
  REQUIRE(run.obs.size() > 10);
  CHECK(run.obs[0].seat_accel_m_per_s2 == 0.0);
  for (std::size_t k = 1; k < run.obs.size(); ++k) {
    INFO("sample " << k);
    CHECK(run.obs[k].seat_accel_m_per_s2 == run.out.series.seat_accel_m_per_s2[k - 1]);
  }
}

}  // namespace
}  // namespace seatbench::controllers
