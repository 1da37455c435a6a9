// The emulated HIL bench (SPEC §7.3): with every element off it is the mr layer; with
// the default elements it is deterministic for a seed and differs across seeds.
#include <catch2/catch.hpp>

#include "bench/studies/matrix.hpp"
#include "controllers/registry.hpp"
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
