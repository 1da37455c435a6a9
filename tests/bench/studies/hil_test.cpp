// The emulated HIL bench (docs/model.md §7.3): with every element off it is the mr layer; with
// the default elements it is deterministic for a seed and differs across seeds; the bench
// damper's command filter (eta_per_s) follows the current lag in closed form.
#include <catch2/catch.hpp>
#include <Eigen/Core>
#include <cmath>

#include "bench/studies/matrix.hpp"
#include "controllers/registry.hpp"
#include "plant/rk4.hpp"
#include "scenarios/hil_bench.hpp"

using namespace seatbench;
using namespace seatbench::bench;
using Catch::Matchers::WithinRel;

namespace {

RunOutput RunOnce(RunSpec spec, controllers::ActuationLayer layer, const std::string& controller) {
  spec.sim.duration_s = 5.0;
  spec.actuation.layer = layer;
  const Config config;
  auto c = config.MakeController(controller);
  const auto road = scenarios::GenerateSineRoad(scenarios::SineRoadParams{}, spec.sim.duration_s,
                                                spec.sim.dt_plant_s);
  return Simulate(spec, *c, road);
}

}  // namespace

TEST_CASE("hil with every element off reproduces the mr layer", "[hil]") {
  RunSpec spec;
  spec.hil = scenarios::HilParams::AllOff();
  for (const char* controller : {"passive", "backstepping_smc", "smc"}) {
    INFO(controller);
    const RunOutput mr = RunOnce(spec, controllers::ActuationLayer::kMr, controller);
    const RunOutput hil = RunOnce(spec, controllers::ActuationLayer::kHil, controller);
    const Metrics a = ComputeRunMetrics(mr, spec.sim, spec.damper.phi_max_v, {});
    const Metrics b = ComputeRunMetrics(hil, spec.sim, spec.damper.phi_max_v, {});
    for (const char* key : {"seat_accel_rms_m_per_s2", "seat_vel_rms_m_per_s", "seat_disp_rms_m",
                            "damper_force_rms_n", "stroke_rms_m"}) {
      INFO(key);
      CHECK_THAT(b.at(key), WithinRel(a.at(key), 0.005));
    }
    // the cylinder is off, so the bench follows the stroke exactly
    CHECK(b.at("cylinder_stroke_diff_rms_m") == 0.0);
  }
}

TEST_CASE("each hil element changes the result", "[hil]") {
  RunSpec base;
  base.hil = scenarios::HilParams::AllOff();
  const double off = RunOnce(base, controllers::ActuationLayer::kHil, "backstepping_smc")
                         .series.seat_accel_m_per_s2.back();
  auto with = [&](auto change) {
    RunSpec s = base;
    change(s.hil);
    return RunOnce(s, controllers::ActuationLayer::kHil, "backstepping_smc").series.seat_accel_m_per_s2.back();
  };
  CHECK(with([](scenarios::HilParams& h) { h.cylinder_enabled = true; }) != off);
  CHECK(with([](scenarios::HilParams& h) { h.damper_mismatch_fraction = 0.1; }) != off);
  CHECK(with([](scenarios::HilParams& h) { h.current_lag_s = 0.01; }) != off);
  CHECK(with([](scenarios::HilParams& h) { h.computation_delay_samples = 1; }) != off);
  CHECK(with([](scenarios::HilParams& h) { h.sampled_force_feedback = true; }) != off);
  CHECK(with([](scenarios::HilParams& h) {
          h.sampled_force_feedback = true;
          h.force_noise_rms_n = 5.0;
        }) != with([](scenarios::HilParams& h) { h.sampled_force_feedback = true; }));
}

TEST_CASE("hil runs are deterministic for a seed and differ across seeds", "[hil][determinism]") {
  RunSpec spec;  // default elements on
  const auto a = RunOnce(spec, controllers::ActuationLayer::kHil, "backstepping_smc");
  const auto b = RunOnce(spec, controllers::ActuationLayer::kHil, "backstepping_smc");
  CHECK(a.series.seat_accel_m_per_s2 == b.series.seat_accel_m_per_s2);
  RunSpec other = spec;
  other.sensor_seed = 99;
  other.hil_damper_seed = 98;
  const auto c = RunOnce(other, controllers::ActuationLayer::kHil, "backstepping_smc");
  CHECK(a.series.seat_accel_m_per_s2 != c.series.seat_accel_m_per_s2);
}

TEST_CASE("the force sensor quantises to its ADC step and clips at full scale", "[hil]") {
  scenarios::HilParams p;
  p.force_noise_rms_n = 0.0;
  p.force_adc_bits = 8;
  p.force_range_n = 1280.0;  // LSB = 2560 / 256 = 10 N
  scenarios::ForceSensor sensor(p, 1);
  CHECK(sensor.Measure(123.4) == 120.0);
  CHECK(sensor.Measure(-5000.0) == -1280.0);
  CHECK(scenarios::LaggedVoltage(0.01, 0.0, 2.0, 0.01) == Approx(2.0 * (1.0 - std::exp(-1.0))));
  CHECK(scenarios::LaggedVoltage(0.0, 0.0, 2.0, 0.0) == 2.0);
}

TEST_CASE("the bench damper's mismatch is seeded and bounded", "[hil]") {
  const damper::MrDamperParams nominal;
  const auto a = scenarios::MismatchedDamper(nominal, 0.1, 5);
  const auto b = scenarios::MismatchedDamper(nominal, 0.1, 5);
  const auto c = scenarios::MismatchedDamper(nominal, 0.1, 6);
  CHECK(a.kd0_n_per_m == b.kd0_n_per_m);
  CHECK(a.kd0_n_per_m != c.kd0_n_per_m);
  CHECK(std::abs(a.fy1_n_per_v / nominal.fy1_n_per_v - 1.0) <= 0.1);
  CHECK(scenarios::MismatchedDamper(nominal, 0.0, 5).cpo0_n_s_per_m == nominal.cpo0_n_s_per_m);
}

TEST_CASE("the bench damper's command filter behind the current lag is the closed form of the cascade", "[hil]") {
  using scenarios::FilteredVoltage;
  // η = 0: no filter, the lagged voltage itself
  CHECK(FilteredVoltage(0.0, 0.01, 0.7, 0.3, 2.0, 0.004) == scenarios::LaggedVoltage(0.01, 0.3, 2.0, 0.004));
  // no current lag: the filter alone
  CHECK_THAT(FilteredVoltage(190.0, 0.0, 0.5, 0.0, 2.0, 0.01), WithinRel(2.0 - 1.5 * std::exp(-1.9), 1e-15));
  // the cascade φ̇_eff = (φ − φ_eff)/τ, u̇ = −η (u − φ_eff) by fine RK4, and at η τ = 1 and near it
  for (const double eta : {190.0, 100.0, 100.0 * (1.0 + 1e-9), 30.0}) {
    INFO("eta " << eta);
    constexpr double kTau = 0.01, kPhi = 2.0, kT = 0.02;
    Eigen::Vector2d q(0.3, 0.7);  // φ_eff, u at t = 0
    constexpr int kSteps = 20000;
    const double h = kT / kSteps;
    for (int i = 0; i < kSteps; ++i) {
      q = plant::Rk4Step<2>(q, h, [&](const Eigen::Vector2d& v, double) {
        return Eigen::Vector2d((kPhi - v[0]) / kTau, -eta * (v[1] - v[0]));
      });
    }
    CHECK_THAT(FilteredVoltage(eta, kTau, 0.7, 0.3, kPhi, kT), WithinRel(q[1], 1e-10));
  }
}

TEST_CASE("hil with every element off and a command filter on the damper reproduces the mr layer's filter", "[hil]") {
  RunSpec spec;
  spec.hil = scenarios::HilParams::AllOff();
  spec.damper.eta_per_s = 100.0;
  for (const char* controller : {"backstepping_smc", "skyhook_onoff"}) {
    INFO(controller);
    const RunOutput mr = RunOnce(spec, controllers::ActuationLayer::kMr, controller);
    const RunOutput hil = RunOnce(spec, controllers::ActuationLayer::kHil, controller);
    RunSpec no_lag = spec;
    no_lag.damper.eta_per_s = 0.0;
    const RunOutput hil_no_lag = RunOnce(no_lag, controllers::ActuationLayer::kHil, controller);
    const Metrics a = ComputeRunMetrics(mr, spec.sim, spec.damper.phi_max_v, {});
    const Metrics b = ComputeRunMetrics(hil, spec.sim, spec.damper.phi_max_v, {});
    const Metrics n = ComputeRunMetrics(hil_no_lag, spec.sim, spec.damper.phi_max_v, {});
    for (const char* key : {"seat_accel_rms_m_per_s2", "damper_force_rms_n", "stroke_rms_m"}) {
      INFO(key << ": mr " << a.at(key) << ", hil " << b.at(key) << ", hil without the filter " << n.at(key));
      CHECK_THAT(b.at(key), WithinRel(a.at(key), 0.005));
    }
    CHECK(b.at("damper_force_rms_n") != n.at("damper_force_rms_n"));
  }
}
