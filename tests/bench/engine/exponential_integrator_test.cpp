// simulation.integrator = exponential (plant/exponential_step.hpp, docs/model.md §1 "Integrators"):
// on every built-in scenario × layer it takes (mr, ideal_active), at its default step of 1 ms, the
// stroke r.m.s. and a_w are within 0.1 % (docs/model.md §1's criterion) of RK4 at a quarter of
// dt_plant on the same input (the road refined linearly: the continuous input both integrators
// see); hil and ideal_semiactive are refused with an error naming the parameter. The linear
// plant's step is checked against fine RK4 on its own.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "bench/engine/config.hpp"
#include "bench/engine/metrics.hpp"
#include "bench/engine/scenario_catalog.hpp"
#include "damper/damper_model_params.hpp"
#include "plant/exponential_step.hpp"
#include "plant/quarter_seat_model.hpp"
#include "plant/rk4.hpp"
#include "tests/bench/engine/soft_seat.hpp"

namespace seatbench::bench {
namespace {

using Catch::Matchers::Contains;
using controllers::ActuationLayer;

constexpr double kDurationS = 4.0;
constexpr double kSettleS = 1.0;
constexpr int kRefine = 4;

// the road sampled `factor` times as finely, linear between the samples (the same input)
scenarios::RoadProfile Refined(const scenarios::RoadProfile& road, int factor) {
  scenarios::RoadProfile out = road;
  out.dt_s = road.dt_s / factor;
  out.z0_m.clear();
  for (std::size_t i = 0; i + 1 < road.z0_m.size(); ++i) {
    for (int k = 0; k < factor; ++k) {
      out.z0_m.push_back(road.z0_m[i] + (road.z0_m[i + 1] - road.z0_m[i]) * (static_cast<double>(k) / factor));
    }
  }
  out.z0_m.push_back(road.z0_m.back());
  return out;
}

double RelPct(double a, double b) { return 100.0 * std::abs(a - b) / std::abs(b); }

struct Compared {
  double stroke_rms_pct, a_w_pct;  // against RK4 at dt_plant / kRefine, in %
};

// the stroke r.m.s. and a_w of one run against the fine run's
Compared Against(const RunOutput& out, const RunOutput& truth, const ScenarioRun& run, const Config& config) {
  REQUIRE(out.status == RunStatus::kOk);
  const double phi_max = run.spec.damper.phi_max_v;
  const Metrics a = ComputeRunMetrics(out, run.spec.sim, phi_max, config.analysis, run.spec.end_stops);
  const Metrics b = ComputeRunMetrics(truth, run.spec.sim, phi_max, config.analysis, run.spec.end_stops);
  return {RelPct(a.at("stroke_rms_m"), b.at("stroke_rms_m")), RelPct(a.at("seat_a_w_m_per_s2"), b.at("seat_a_w_m_per_s2"))};
}

struct Comparison {
  Compared exponential;  // simulation.integrator = exponential at its default step
  Compared rk4;          // RK4 at dt_plant (the default run)
  double impacts;        // end-stop impacts of the exponential run (0 without stops)
};

// one scenario × layer × law: the exponential integrator and RK4 at dt_plant against RK4 at
// dt_plant / kRefine on the same input
Comparison Compare(const Config& config, const std::string& scenario, ActuationLayer layer, const std::string& law) {
  const ScenarioRun run = MakeScenarioRun(config, scenario, layer);
  auto controller = config.MakeController(law);
  RunSpec fine = run.spec;
  fine.sim.dt_plant_s = run.spec.sim.dt_plant_s / kRefine;
  const RunOutput truth = Simulate(fine, *controller, Refined(run.road, kRefine), SeriesLog::kMetrics);
  REQUIRE(truth.status == RunStatus::kOk);
  RunSpec exponential = run.spec;
  exponential.sim.integrator = Integrator::kExponential;
  const RunOutput out = Simulate(exponential, *controller, run.road, SeriesLog::kMetrics);
  const RunOutput rk4 = Simulate(run.spec, *controller, run.road, SeriesLog::kMetrics);
  const Metrics m = ComputeRunMetrics(out, run.spec.sim, run.spec.damper.phi_max_v, config.analysis, run.spec.end_stops);
  const auto impacts = m.find("end_stop_impact_count");
  return {Against(out, truth, run, config), Against(rk4, truth, run, config), impacts == m.end() ? 0.0 : impacts->second};
}

Config IntegratorConfig() {
  Config config;
  config.spec.sim.duration_s = kDurationS;
  config.spec.sim.settle_s = kSettleS;
  return config;
}

// SEATBENCH_PRINT_ACCURACY=1: the table of docs/performance.md on standard output
void Print(const std::string& scenario, ActuationLayer layer, const std::string& law, const Comparison& c) {
  if (std::getenv("SEATBENCH_PRINT_ACCURACY") == nullptr) return;
  std::printf("| %s | %s | %s | %.4f | %.4f | %.4f | %.4f |\n", scenario.c_str(),
              std::string(plant::EnumToString(layer)).c_str(), law.c_str(), c.exponential.stroke_rms_pct,
              c.exponential.a_w_pct, c.rk4.stroke_rms_pct, c.rk4.a_w_pct);
}

// mr: a voltage law (on/off between 0 V and φ_max), a continuous tracking law, two switching ones
// and the acceleration-driven damper (whose runs swing the tanh through stroke-rate reversals
// fastest: the step's check point sends those steps to RK4). ideal_active: the continuous tracking
// law (voltage laws drive the damper on every layer).
TEST_CASE("exponential integrator: stroke rms and a_w within 0.1 % of RK4 at dt/4 on every scenario and layer",
          "[integrator][exponential][accuracy]") {
  const Config config = IntegratorConfig();
  struct IntegratorCase {
    ActuationLayer layer;
    const char* law;
  };
  const IntegratorCase c = GENERATE(IntegratorCase{ActuationLayer::kMr, "skyhook_onoff"}, IntegratorCase{ActuationLayer::kMr, "skyhook_backstepping"},
                          IntegratorCase{ActuationLayer::kMr, "backstepping_smc"}, IntegratorCase{ActuationLayer::kMr, "fuzzy_smc"},
                          IntegratorCase{ActuationLayer::kMr, "add"},
                          IntegratorCase{ActuationLayer::kIdealActive, "skyhook_backstepping"});
  for (const ScenarioDef& def : BuiltinScenarios()) {
    const Comparison r = Compare(config, def.name, c.layer, c.law);
    Print(def.name, c.layer, c.law, r);
    INFO(def.name << " " << plant::EnumToString(c.layer) << " " << c.law << ": stroke rms " << r.exponential.stroke_rms_pct
                  << " %, a_w " << r.exponential.a_w_pct << " %");
    CHECK(r.exponential.stroke_rms_pct < 0.1);
    CHECK(r.exponential.a_w_pct < 0.1);
  }
}

// end stops: the soft seat (tests/bench/engine/soft_seat.hpp) with a 10 mm free stroke, which the
// HIL sine and the EM platforms drive into its stops
TEST_CASE("exponential integrator: with end stops, within 0.1 % of RK4 at dt/4 on every scenario",
          "[integrator][exponential][end_stop][accuracy]") {
  Config config = bench::SoftSeat(true, kDurationS);
  config.spec.sim.settle_s = kSettleS;
  const std::string law = GENERATE(as<std::string>{}, "skyhook_onoff", "backstepping_smc");
  int in_contact = 0;
  for (const ScenarioDef& def : BuiltinScenarios()) {
    const Comparison r = Compare(config, def.name, ActuationLayer::kMr, law);
    Print(def.name + " (soft seat, end stops)", ActuationLayer::kMr, law, r);
    INFO(def.name << " " << law << ": stroke rms " << r.exponential.stroke_rms_pct << " %, a_w " << r.exponential.a_w_pct
                  << " %");
    CHECK(r.exponential.stroke_rms_pct < 0.1);
    CHECK(r.exponential.a_w_pct < 0.1);
    in_contact += r.impacts > 0.0 ? 1 : 0;
  }
  // the stops are hit, on several inputs
  CHECK(in_contact >= 3);
}

// backstepping_smc's sgn(s) on an exactly linear plant (ideal_active): at a few inputs its
// switching sequence, and with it the r.m.s., differs between any step and a quarter of it — RK4
// at dt_plant misses docs/model.md §1's 0.1 % there as much as the exponential step does (em1: 0.11 and
// 0.18 %, bump: 0.23 and 0.59 %). The exponential integrator is held to RK4's own difference.
TEST_CASE("exponential integrator: backstepping_smc on ideal_active within 0.1 % of RK4 at dt/4 or as close as RK4 at dt",
          "[integrator][exponential][accuracy]") {
  const Config config = IntegratorConfig();
  for (const ScenarioDef& def : BuiltinScenarios()) {
    const Comparison r = Compare(config, def.name, ActuationLayer::kIdealActive, "backstepping_smc");
    Print(def.name, ActuationLayer::kIdealActive, "backstepping_smc", r);
    INFO(def.name << ": exponential " << r.exponential.stroke_rms_pct << " % / " << r.exponential.a_w_pct << " %, rk4 "
                  << r.rk4.stroke_rms_pct << " % / " << r.rk4.a_w_pct << " %");
    CHECK(r.exponential.stroke_rms_pct < std::max(0.1, r.rk4.stroke_rms_pct + 0.01));
    CHECK(r.exponential.a_w_pct < std::max(0.1, r.rk4.a_w_pct + 0.01));
  }
}

// the loop under the exponential integrator on short records (the one test of it the sanitizer
// suite runs, the [accuracy] tests aside): the soft seat in its end stops and the paper's seat,
// a voltage law and the acceleration-driven damper on mr (whose stroke-rate reversals send steps
// to RK4), a tracking law on ideal_active; each run ends ok, takes fewer plant steps than RK4 and
// agrees with it to within 1 %
TEST_CASE("exponential integrator: short runs through the loop, end stops and RK4 fallback included",
          "[integrator][exponential]") {
  struct ShortCase {
    bool soft_seat;
    const char* scenario;
    ActuationLayer layer;
    const char* law;
  };
  const ShortCase c = GENERATE(ShortCase{true, "em3", ActuationLayer::kMr, "skyhook_onoff"},
                               ShortCase{true, "hil_sine", ActuationLayer::kMr, "add"},
                               ShortCase{false, "paper_road", ActuationLayer::kMr, "add"},
                               ShortCase{false, "bump", ActuationLayer::kIdealActive, "skyhook_backstepping"});
  Config config = c.soft_seat ? bench::SoftSeat(true, 1.5) : IntegratorConfig();
  config.spec.sim.duration_s = 1.5;
  config.spec.sim.settle_s = 0.5;
  const ScenarioRun run = MakeScenarioRun(config, c.scenario, c.layer);
  auto controller = config.MakeController(c.law);
  RunSpec exponential = run.spec;
  exponential.sim.integrator = Integrator::kExponential;
  const RunOutput out = Simulate(exponential, *controller, run.road, SeriesLog::kMetrics);
  const RunOutput rk4 = Simulate(run.spec, *controller, run.road, SeriesLog::kMetrics);
  INFO(c.scenario << " " << plant::EnumToString(c.layer) << " " << c.law);
  REQUIRE(out.status == RunStatus::kOk);
  CHECK(out.rk4_steps < rk4.rk4_steps);
  const Compared d = Against(out, rk4, run, config);
  CHECK(d.stroke_rms_pct < 1.0);
  CHECK(d.a_w_pct < 1.0);
}

TEST_CASE("exponential integrator: the runs it does not take are refused naming simulation.integrator",
          "[integrator][exponential]") {
  Config config = IntegratorConfig();
  config.spec.sim.integrator = Integrator::kExponential;
  RunSpec spec = config.spec;
  SECTION("hil") { spec.actuation.layer = ActuationLayer::kHil; }
  SECTION("ideal_semiactive") { spec.actuation.layer = ActuationLayer::kIdealSemiactive; }
  SECTION("a Bouc-Wen plant damper") { spec.plant_damper = damper::BoucWenParams{}; }
  SECTION("a Bingham plant damper") { spec.plant_damper = damper::BinghamParams{}; }
  SECTION("a command filter") {
    damper::MrDamperParams p = spec.damper;
    p.eta_per_s = 190.0;
    spec.plant_damper = p;
  }
  CHECK_THROWS_AS(spec.Validate(), std::invalid_argument);
  CHECK_THROWS_WITH(spec.Validate(), Contains("simulation.integrator = exponential"));
  CHECK_FALSE(Batchable(config.spec));
}

TEST_CASE("exponential integrator: a step that is not an even multiple of dt_plant or does not divide dt_ctrl is refused",
          "[integrator][exponential]") {
  SimulationParams sim;
  sim.integrator = Integrator::kExponential;
  sim.exponential_step_s = GENERATE(5e-4, 3e-4, 2e-3);
  CHECK_THROWS_WITH(sim.Validate(), Contains("simulation.exponential_step_s"));
  sim.integrator = Integrator::kRk4;
  CHECK_NOTHROW(sim.Validate());
}

// with a linear damper force (a constant force command) the plant is linear and the step exact:
// against RK4 at a hundredth of it, from a state off rest, on a rising and falling input
TEST_CASE("exponential step: exact for a linear plant with a constant stroke force", "[integrator][exponential]") {
  const plant::QuarterSeatModel model(plant::PlantParams{});
  const double dt = 1e-4;
  const plant::ExponentialStep step(model.A(), model.B().col(0), model.B().col(1), dt, 10);
  const double u[11] = {0.0, 1e-3, 3e-3, 2e-3, 2e-3, -1e-3, 0.0, 4e-3, 1e-3, 0.0, 5e-4};
  plant::State z;
  z << 0.01, -0.1, 0.005, 0.2, 0.001, -0.3;
  const auto force = [](double, double) { return plant::StrokeForceSlope{150.0, 0.0, 0.0}; };
  double load = step.Load(z, u[0], 0.0, force(0.0, 0.0));
  double misfit = -1.0;
  const plant::State exact = step.Step(z, u, 0.0, force, load, misfit);
  CHECK(misfit < 1e-9);
  plant::State rk4 = z;
  constexpr int kParts = 100;
  for (int j = 0; j < 10; ++j) {
    for (int r = 0; r < kParts; ++r) {
      rk4 = plant::Rk4Step<6>(rk4, dt / kParts, [&](const plant::State& s, double tau) {
        const double t = (r + tau / (dt / kParts)) / kParts;
        return model.Derivative(s, u[j] + (u[j + 1] - u[j]) * t, plant::AppliedForces{150.0, 0.0, 0.0});
      });
    }
  }
  for (int i = 0; i < 6; ++i) CHECK_THAT(exact[i], Catch::Matchers::WithinAbs(rk4[i], 1e-12 * (1.0 + std::abs(rk4[i]))));
  CHECK(load == 150.0);
}

}  // namespace
}  // namespace seatbench::bench
