// seatbench_micro: Google Benchmark suite of the hot path (issue 6).
// Every benchmark is registered at run time; the per-controller ones iterate over the
// controller registry, so a new controller is benchmarked without new code here.
//   build/bench/seatbench_micro --benchmark_out=results/out/micro.json --benchmark_out_format=json
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstddef>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "analysis/iso2631.hpp"
#include "analysis/welch_psd.hpp"
#include "bench/engine/config.hpp"
#include "bench/engine/memory.hpp"
#include "bench/engine/preset.hpp"
#include "bench/engine/scenario_catalog.hpp"
#include "bench/engine/simulation.hpp"
#include "controllers/actuation.hpp"
#include "controllers/plugin.hpp"
#include "controllers/registry.hpp"
#include "damper/inverse_model.hpp"
#include "damper/mr_tanh_damper.hpp"
#include "plant/quarter_seat_model.hpp"
#include "plant/reference_model.hpp"
#include "plant/rk4.hpp"
#include "scenarios/rng.hpp"

namespace {

using namespace seatbench;

constexpr double kObsDurationS = 5.0;  // length of the observation sequence
constexpr std::size_t kSignalSamples = 50000;

const bench::Config& DefaultConfig() {
  static const bench::Config config;
  return config;
}

scenarios::RoadProfile PaperRoad(double duration_s) {
  const bench::Config& config = DefaultConfig();
  const std::uint64_t seed = scenarios::DeriveSeed(config.seed, "paper_road", 0);
  return bench::MakeRoad(config.Scenario("paper_road"), duration_s, config.spec.sim.dt_plant_s, seed);
}

// a realistic observation sequence at the controller rate: the passive plant and the
// skyhook reference driven by the paper road (plant RK4 at dt_plant, as in Simulate)
const std::vector<controllers::Observation>& Observations() {
  static const std::vector<controllers::Observation> obs = [] {
    const bench::Config& config = DefaultConfig();
    const bench::SimulationParams& sim = config.spec.sim;
    const scenarios::RoadProfile road = PaperRoad(kObsDurationS);
    const plant::QuarterSeatModel model(config.spec.plant);
    const plant::ReferenceModel reference(config.spec.plant, config.spec.reference);
    const plant::ReferenceStepper reference_step(reference, sim.dt_plant_s);
    const int sub = sim.SubSteps();
    const double dt = sim.dt_plant_s;
    const auto steps = static_cast<std::size_t>(std::llround(kObsDurationS / sim.dt_ctrl_s));
    std::vector<controllers::Observation> out;
    out.reserve(steps);
    plant::State z = plant::State::Zero();
    plant::State zr = plant::State::Zero();
    double e1 = 0.0;
    double xdd = 0.0;
    const plant::AppliedForces passive{};
    for (std::size_t k = 0; k < steps; ++k) {
      controllers::Observation o;
      o.time_s = static_cast<double>(k) * sim.dt_ctrl_s;
      o.dt_s = sim.dt_ctrl_s;
      o.plant = z;
      o.reference = zr;
      o.c_sh_n_s_per_m = reference.SkyhookCoefficient(zr);
      o.e1_m_s = e1;
      o.stroke_accel_m_per_s2 = xdd;
      out.push_back(o);
      const std::size_t i0 = k * static_cast<std::size_t>(sub);
      for (int j = 0; j < sub; ++j) {
        const double za = road.z0_m[i0 + j];
        const double zb = road.z0_m[i0 + j + 1];
        z = plant::Rk4Step<6>(z, dt, [&](const plant::State& s, double tau) {
          return model.Derivative(s, za + (zb - za) * (tau / dt), passive);
        });
        zr = reference_step.Step(zr, za, zb, o.c_sh_n_s_per_m);
      }
      e1 += (z[plant::kZs] - zr[plant::kZs]) * sim.dt_ctrl_s;
      const plant::State d = model.Derivative(z, road.z0_m[i0 + sub], passive);
      xdd = d[plant::kVs] - d[plant::kVv];
    }
    return out;
  }();
  return obs;
}

// stroke states and desired forces for the damper benchmarks
struct DamperInput {
  double x, xd, xdd, f_des, phi;
};

const std::vector<DamperInput>& DamperInputs() {
  static const std::vector<DamperInput> in = [] {
    const auto& obs = Observations();
    const damper::MrTanhDamper damper(DefaultConfig().spec.damper);
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    std::vector<DamperInput> out;
    out.reserve(obs.size());
    for (const auto& o : obs) {
      DamperInput d{};
      d.x = plant::Stroke(o.plant);
      d.xd = plant::StrokeRate(o.plant);
      d.xdd = o.stroke_accel_m_per_s2;
      d.phi = u(rng) * damper.phi_max_v();
      // mostly reachable forces, some outside the range (the fallback path)
      const auto range = damper.ForceRangeAt(d.x, d.xd, d.xdd);
      d.f_des = range.min_n + (u(rng) * 1.2 - 0.1) * (range.max_n - range.min_n);
      out.push_back(d);
    }
    return out;
  }();
  return in;
}

std::vector<double> SeatAcceleration(std::size_t n) {
  const auto& obs = Observations();
  const plant::QuarterSeatModel model(DefaultConfig().spec.plant);
  std::vector<double> a(n);
  for (std::size_t i = 0; i < n; ++i) {
    const auto& o = obs[i % obs.size()];
    a[i] = model.Derivative(o.plant, 0.0, plant::AppliedForces{})[plant::kVs];
  }
  return a;
}

void BM_ControllerStep(benchmark::State& state, const std::string& name) {
  auto controller = DefaultConfig().MakeController(name);
  const auto& obs = Observations();
  controller->Reset();
  std::size_t i = 0;
  for (auto _ : state) {
    controllers::Command cmd = controller->Step(obs[i]);
    benchmark::DoNotOptimize(cmd);
    if (++i == obs.size()) i = 0;
  }
  state.SetItemsProcessed(state.iterations());
}

// observation → controller → gate and layer (incl. the inverse model) → command
void BM_ControlCycle(benchmark::State& state, const std::string& name, damper::InverseKind kind) {
  const bench::Config& config = DefaultConfig();
  auto controller = config.MakeController(name);
  controllers::ActuationParams params = config.spec.actuation;
  params.layer = controllers::ActuationLayer::kMr;
  params.inverse = kind;
  const damper::MrTanhDamper damper(config.spec.damper);
  controllers::Actuator actuator(params, damper);
  const auto& obs = Observations();
  controller->Reset();
  std::size_t i = 0;
  for (auto _ : state) {
    const controllers::Command cmd = controller->Step(obs[i]);
    controllers::Actuation act = actuator.Apply(cmd, obs[i]);
    benchmark::DoNotOptimize(act);
    if (++i == obs.size()) i = 0;
  }
  state.SetItemsProcessed(state.iterations());
}

void BM_DamperForward(benchmark::State& state) {
  const damper::MrTanhDamper damper(DefaultConfig().spec.damper);
  const auto& in = DamperInputs();
  std::size_t i = 0;
  for (auto _ : state) {
    const DamperInput& d = in[i];
    double f = damper.Force(d.phi, d.x, d.xd, d.xdd);
    benchmark::DoNotOptimize(f);
    if (++i == in.size()) i = 0;
  }
  state.SetItemsProcessed(state.iterations());
}

void BM_DamperInverse(benchmark::State& state, damper::InverseKind kind) {
  const damper::MrTanhDamper damper(DefaultConfig().spec.damper);
  damper::InverseModel inverse(damper, kind);
  const auto& in = DamperInputs();
  std::size_t i = 0;
  for (auto _ : state) {
    const DamperInput& d = in[i];
    double v = inverse.Voltage(d.f_des, d.x, d.xd, d.xdd);
    benchmark::DoNotOptimize(v);
    if (++i == in.size()) i = 0;
  }
  state.counters["fallback_share"] =
      static_cast<double>(inverse.fallback_count()) / static_cast<double>(std::max<std::int64_t>(1, inverse.call_count()));
  state.SetItemsProcessed(state.iterations());
}

void BM_PlantRk4Step(benchmark::State& state) {
  const bench::Config& config = DefaultConfig();
  const plant::QuarterSeatModel model(config.spec.plant);
  const damper::MrTanhDamper damper(config.spec.damper);
  const auto& obs = Observations();
  const double dt = config.spec.sim.dt_plant_s;
  std::size_t i = 0;
  // as in the mr layer's integration stages: the voltage (coefficients, mass inverse) held,
  // the damper force evaluated at every stage's stroke state
  const damper::TanhCoefficients c = damper.At(0.5 * damper.phi_max_v());
  const plant::QuarterSeatModel::MassInverse m_inv = model.InverseMass(c.m_f_kg);
  for (auto _ : state) {
    const controllers::Observation& o = obs[i];
    const double za = o.plant[plant::kZt] * 0.5;
    const double sign = damper::MrTanhDamper::Sign(o.stroke_accel_m_per_s2);
    plant::State next = plant::Rk4Step<6>(o.plant, dt, [&](const plant::State& s, double tau) {
      plant::AppliedForces f;
      f.stroke_force_n = damper.ForceWithoutInertia(c, plant::Stroke(s), plant::StrokeRate(s), sign);
      f.stroke_inertia_kg = c.m_f_kg;
      return model.Derivative(s, za + 1e-6 * tau, f, m_inv);
    });
    benchmark::DoNotOptimize(next);
    if (++i == obs.size()) i = 0;
  }
  state.SetItemsProcessed(state.iterations());
}

// the bare loop of a 50 s paper-road run: the plant's 500 000 RK4 steps at dt_plant, one after
// another, with the tanh damper's force at every stage at a held voltage (a new one per control
// period, as a law's command would be: a fixed sequence over [0, φ_max]), and the reference's
// exact step; no law, no inverse model, no logging. What a run costs against the plant alone.
void BM_BareRk4Loop(benchmark::State& state) {
  const bench::Config& config = DefaultConfig();
  const bench::SimulationParams& sim = config.spec.sim;
  const scenarios::RoadProfile road = PaperRoad(50.0);
  const plant::QuarterSeatModel model(config.spec.plant);
  const plant::ReferenceModel reference(config.spec.plant, config.spec.reference);
  const plant::ReferenceStepper reference_step(reference, sim.dt_plant_s);
  const damper::MrTanhDamper damper(config.spec.damper);
  const double dt = sim.dt_plant_s;
  const int sub = sim.SubSteps();
  const std::int64_t periods = std::llround(50.0 / sim.dt_ctrl_s);
  for (auto _ : state) {
    plant::State z = plant::State::Zero();
    plant::State zr = plant::State::Zero();
    double xdd = 0.0;
    for (std::int64_t k = 0; k < periods; ++k) {
      const double phi = damper.phi_max_v() * static_cast<double>(k % 11) / 10.0;
      const damper::TanhCoefficients c = damper.At(phi);
      const plant::QuarterSeatModel::MassInverse m_inv = model.InverseMass(c.m_f_kg);
      const double sign = damper::MrTanhDamper::Sign(xdd);
      const double c_sh = reference.SkyhookCoefficient(zr);
      const std::size_t i0 = static_cast<std::size_t>(k) * static_cast<std::size_t>(sub);
      for (int j = 0; j < sub; ++j) {
        const double za = road.z0_m[i0 + j];
        const double zb = road.z0_m[i0 + j + 1];
        z = plant::Rk4Step<6>(z, dt, [&](const plant::State& s, double tau) {
          plant::AppliedForces f;
          f.stroke_force_n = damper.ForceWithoutInertia(c, plant::Stroke(s), plant::StrokeRate(s), sign);
          f.stroke_inertia_kg = c.m_f_kg;
          return model.Derivative(s, za + (zb - za) * (tau / dt), f, m_inv);
        });
        zr = reference_step.Step(zr, za, zb, c_sh);
      }
      xdd = z[plant::kVs] - z[plant::kVv];
    }
    benchmark::DoNotOptimize(z);
    benchmark::DoNotOptimize(zr);
  }
  state.SetItemsProcessed(state.iterations() * periods * sub);
}

// one reference step: the exact step the simulation takes (exact = true) or one RK4 step
void BM_ReferenceStep(benchmark::State& state, bool exact) {
  const bench::Config& config = DefaultConfig();
  const plant::ReferenceModel reference(config.spec.plant, config.spec.reference);
  const double dt = config.spec.sim.dt_plant_s;
  const plant::ReferenceStepper stepper(reference, dt);
  const auto& obs = Observations();
  std::size_t i = 0;
  for (auto _ : state) {
    const controllers::Observation& o = obs[i];
    plant::State next = exact ? stepper.Step(o.reference, 1e-3, 1.1e-3, o.c_sh_n_s_per_m)
                              : reference.Step(o.reference, 1e-3, 1.1e-3, dt, o.c_sh_n_s_per_m);
    benchmark::DoNotOptimize(next);
    if (++i == obs.size()) i = 0;
  }
  state.SetItemsProcessed(state.iterations());
}

void BM_WelchPsd(benchmark::State& state) {
  const std::vector<double> a = SeatAcceleration(kSignalSamples);
  const analysis::WelchPsd welch(static_cast<std::size_t>(DefaultConfig().analysis.psd_segment_length));
  for (auto _ : state) {
    analysis::Psd psd = welch.Compute(a, 1000.0);
    benchmark::DoNotOptimize(psd.density.data());
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(a.size()));
}

void BM_IsoWkWeighting(benchmark::State& state) {
  const std::vector<double> a = SeatAcceleration(kSignalSamples);
  for (auto _ : state) {
    std::vector<double> w = analysis::ApplyWeighting(analysis::Weighting::kWk, a, 1000.0);
    benchmark::DoNotOptimize(w.data());
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(a.size()));
}

// 50 s paper-road runs (mr layer) of one spec; the road is generated once, outside the loop
void TimeRuns(benchmark::State& state, bench::RunSpec spec, const std::string& name) {
  spec.actuation.layer = controllers::ActuationLayer::kMr;
  spec.sim.duration_s = 50.0;
  const scenarios::RoadProfile road = PaperRoad(spec.sim.duration_s);
  auto controller = DefaultConfig().MakeController(name);
  double realtime = 0.0;
  for (auto _ : state) {
    bench::RunOutput out = bench::Simulate(spec, *controller, road);
    benchmark::DoNotOptimize(out.series.seat_accel_m_per_s2.data());
    realtime = out.timing.realtime_factor;
  }
  state.counters["realtime_factor"] = realtime;
}

// every registered law's 50 s paper-road run (mr layer), twice (or the first `count` of those
// runs), one after another through Simulate (batched = false) or in lockstep batches of up to
// batch::kLanes through SimulateBatch with the named kernel; runs_per_s counts runs per second
// of wall time (one thread)
void BM_PaperRoadAllLaws(benchmark::State& state, bool batched, const std::string& kernel, bench::SeriesLog log,
                         bool seat, std::size_t count) {
  // seat: the realistic seat's plant (preset seat: Bouc–Wen plant damper, end stops)
  bench::RunSpec spec = seat ? bench::ApplyPreset(bench::FindPreset("car_corner_seat"), bench::Config{}).spec : DefaultConfig().spec;
  spec.actuation.layer = controllers::ActuationLayer::kMr;
  spec.sim.duration_s = 50.0;
  const scenarios::RoadProfile road = PaperRoad(spec.sim.duration_s);
  std::vector<std::unique_ptr<controllers::Controller>> laws;
  std::vector<bench::BatchRun> runs;
  // every law twice: about the runs of one road instance in the default matrix (the laws
  // under three layers)
  for (int copy = 0; copy < 2; ++copy) {
    for (const auto& entry : controllers::Registry()) {
      laws.push_back(DefaultConfig().MakeController(entry.name));
      runs.push_back({&spec, laws.back().get(), &road, log});
    }
  }
  if (count > 0 && count < runs.size()) runs.resize(count);
  for (auto _ : state) {
    if (batched) {
      std::vector<bench::RunOutput> out = bench::SimulateBatch(runs, kernel);
      benchmark::DoNotOptimize(out.data());
    } else {
      for (const bench::BatchRun& r : runs) {
        bench::RunOutput out = bench::Simulate(*r.spec, *r.controller, road, log);
        benchmark::DoNotOptimize(out.series.seat_accel_m_per_s2.data());
      }
    }
  }
  state.counters["runs_per_s"] =
      benchmark::Counter(static_cast<double>(runs.size()), benchmark::Counter::kIsIterationInvariantRate);
}

// one full 50 s paper-road run (mr layer)
void BM_PaperRoadRun(benchmark::State& state, const std::string& name) {
  TimeRuns(state, DefaultConfig().spec, name);
}

// the same run under each plant integrator (simulation.integrator; exponential at its default
// exponential_step_s unless `step_s` > 0)
void BM_IntegratorRun(benchmark::State& state, bench::Integrator integrator, double step_s, const std::string& name) {
  bench::RunSpec spec = DefaultConfig().spec;
  spec.sim.integrator = integrator;
  if (step_s > 0.0) spec.sim.exponential_step_s = step_s;
  TimeRuns(state, spec, name);
}

// the same run with a chosen plant damper (the model damper stays Table 1's tanh): tanh =
// today's run; bouc_wen (Spencer 1997's prototype set, the stiffer state) and the seat preset's
// Bouc–Wen, whose internal states ride in the plant's RK4; tanh_eta190 and bingham_eta190: with
// the command filter's state (η as Spencer's)
void BM_PlantDamperRun(benchmark::State& state, const std::string& plant_damper, const std::string& name) {
  bench::RunSpec spec = DefaultConfig().spec;
  if (plant_damper == "tanh_eta190") {
    damper::MrDamperParams p = spec.damper;
    p.eta_per_s = 190.0;
    spec.plant_damper = p;
  }
  if (plant_damper == "bingham_eta190") spec.plant_damper = damper::BinghamParams{.eta_per_s = 190.0};
  if (plant_damper == "bouc_wen") spec.plant_damper = damper::BoucWenParams{};
  if (plant_damper == "seat_bouc_wen") {
    spec.plant_damper = bench::ApplyPreset(bench::FindPreset("car_corner_seat"), bench::Config{}).spec.plant_damper;
  }
  TimeRuns(state, spec, name);
}

void RegisterAll() {
  // the example plug-in's plugin_linear_damper, to compare with the built-in linear_damper
  controllers::LoadPlugin(SEATBENCH_EXAMPLE_PLUGIN);
  for (const auto& entry : controllers::Registry()) {
    const std::string name(entry.name);
    benchmark::RegisterBenchmark(("controller_step/" + name).c_str(), BM_ControllerStep, name);
  }
  for (const auto& entry : controllers::Registry()) {
    const std::string name(entry.name);
    benchmark::RegisterBenchmark(("control_cycle_exact/" + name).c_str(), BM_ControlCycle, name,
                                 damper::InverseKind::kExact);
  }
  benchmark::RegisterBenchmark("damper/forward", BM_DamperForward);
  benchmark::RegisterBenchmark("damper/inverse_exact", BM_DamperInverse, damper::InverseKind::kExact);
  benchmark::RegisterBenchmark("damper/inverse_paper_quadratic", BM_DamperInverse,
                               damper::InverseKind::kPaperQuadratic);
  benchmark::RegisterBenchmark("plant/rk4_step", BM_PlantRk4Step);
  benchmark::RegisterBenchmark("plant/bare_rk4_loop_paper_road_50s", BM_BareRk4Loop)->Unit(benchmark::kMillisecond)->UseRealTime();
  benchmark::RegisterBenchmark("plant/reference_step_exact", BM_ReferenceStep, true);
  benchmark::RegisterBenchmark("plant/reference_step_rk4", BM_ReferenceStep, false);
  benchmark::RegisterBenchmark("analysis/welch_psd_50k", BM_WelchPsd)->Unit(benchmark::kMicrosecond);
  benchmark::RegisterBenchmark("analysis/iso_wk_50k", BM_IsoWkWeighting)->Unit(benchmark::kMicrosecond);
  for (const auto& entry : controllers::Registry()) {
    const std::string name(entry.name);
    benchmark::RegisterBenchmark(("run_paper_road_50s_mr/" + name).c_str(), BM_PaperRoadRun, name)
        ->Unit(benchmark::kMillisecond)
        ->UseRealTime();
  }
  // a lone run under each integrator, against plant/bare_rk4_loop_paper_road_50s (issue 37)
  for (const char* name : {"backstepping_smc", "passive"}) {
    benchmark::RegisterBenchmark((std::string("run_paper_road_50s_mr_integrator/rk4/") + name).c_str(), BM_IntegratorRun,
                                 bench::Integrator::kRk4, 0.0, name)
        ->Unit(benchmark::kMillisecond)
        ->UseRealTime();
    for (const auto& [label, step] : {std::pair{"", 0.0}, std::pair{"_2e-4", 2e-4}}) {
      benchmark::RegisterBenchmark(
          (std::string("run_paper_road_50s_mr_integrator/exponential") + label + "/" + name).c_str(), BM_IntegratorRun,
          bench::Integrator::kExponential, step, name)
          ->Unit(benchmark::kMillisecond)
          ->UseRealTime();
    }
  }
  // every signal logged (--save-series, a plotted run) and the signals the metrics read; the
  // paper's plant and the realistic seat's
  for (const bool seat : {false, true}) {
    for (const auto& [log_name, log] :
         {std::pair{"all", bench::SeriesLog::kAll}, std::pair{"metrics", bench::SeriesLog::kMetrics}}) {
      const std::string prefix =
          std::string("run_paper_road_50s_mr_every_law") + (seat ? "_seat/" : "/") + log_name + "/";
      benchmark::RegisterBenchmark((prefix + "scalar").c_str(), BM_PaperRoadAllLaws, false, "", log, seat, 0)
          ->Unit(benchmark::kMillisecond)
          ->UseRealTime();
      for (const char* kernel : {"avx512", "avx2", "sse2"}) {
        benchmark::RegisterBenchmark((prefix + "batched_" + kernel).c_str(), BM_PaperRoadAllLaws, true, kernel, log,
                                     seat, 0)
            ->Unit(benchmark::kMillisecond)
            ->UseRealTime();
      }
    }
  }
  // a small batch (a tune or calibrate iteration's few runs) against the same runs one by one:
  // the kernel as wide as the batch (batch::LanesFor), the widest instruction set
  for (const std::size_t count : {2, 3, 5, 7}) {
    const std::string prefix = "run_paper_road_50s_mr_small_batch/" + std::to_string(count) + "_runs/";
    for (const bool batched : {false, true}) {
      benchmark::RegisterBenchmark((prefix + (batched ? "batched" : "scalar")).c_str(), BM_PaperRoadAllLaws, batched,
                                   "", bench::SeriesLog::kMetrics, false, count)
          ->Unit(benchmark::kMillisecond)
          ->UseRealTime();
    }
  }
  for (const char* plant_damper : {"tanh", "tanh_eta190", "bingham_eta190", "bouc_wen", "seat_bouc_wen"}) {
    for (const char* name : {"passive", "skyhook_onoff"}) {
      benchmark::RegisterBenchmark(
          (std::string("run_paper_road_50s_plant_damper/") + plant_damper + "/" + name).c_str(),
          BM_PlantDamperRun, plant_damper, name)
          ->Unit(benchmark::kMillisecond)
          ->UseRealTime();
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  bench::KeepFreedMemory();
  RegisterAll();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
