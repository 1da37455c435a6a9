// Micro benchmarks of the real-time loop, part of seatbench_micro (README "Real-time loop"):
// the loop's own cost per cycle against the bare simulated run, and the plant link's cost and
// round trip over loopback. Unpaced (RealtimeOptions::pace = false): cycles back to back, so
// the figures are the loop's work, not its sleeping.
#include <benchmark/benchmark.h>

#include <chrono>
#include <future>

#include "bench/engine/config.hpp"
#include "bench/realtime/realtime.hpp"

namespace seatbench {
namespace {

constexpr double kSeconds = 10.0;  // 10 000 cycles of the paper road

struct Setup {
  bench::Config config;
  bench::RunSpec spec;
  scenarios::RoadProfile road;
  Setup() {
    config.spec.sim.duration_s = kSeconds;
    bench::ScenarioRun run = bench::MakeScenarioRun(config, "paper_road", controllers::ActuationLayer::kMr);
    spec = run.spec;
    road = std::move(run.road);
  }
};

bench::RealtimeOptions Unpaced() {
  bench::RealtimeOptions o;
  o.pace = false;
  o.rt.lock_memory = false;
  return o;
}

void PerCycle(benchmark::State& state, double seconds, std::int64_t cycles) {
  state.counters["ns_per_cycle"] = seconds * 1e9 / static_cast<double>(cycles);
}

// the same run through Simulate (realtime = false) or the in-process real-time loop, unpaced:
// the difference of ns_per_cycle is the real-time path's overhead (stamps, the hold, the
// deadline bookkeeping)
void BM_LoopOverhead(benchmark::State& state, bool realtime) {
  const Setup s;
  auto law = s.config.MakeController("backstepping_smc");
  double wall = 0.0;
  std::int64_t cycles = 0;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    if (realtime) {
      bench::RealtimeOutput out = bench::RunRealtime(s.spec, *law, s.road, Unpaced(), bench::SeriesLog::kMetrics);
      benchmark::DoNotOptimize(out.run.series.seat_accel_m_per_s2.data());
    } else {
      bench::RunOutput out = bench::Simulate(s.spec, *law, s.road, bench::SeriesLog::kMetrics);
      benchmark::DoNotOptimize(out.series.seat_accel_m_per_s2.data());
    }
    wall += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    cycles += s.spec.sim.ControlSteps();
  }
  PerCycle(state, wall, cycles);
}
BENCHMARK_CAPTURE(BM_LoopOverhead, simulate, false)->Name("realtime/loop_overhead/simulate")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_LoopOverhead, realtime, true)->Name("realtime/loop_overhead/realtime_unpaced")->Unit(benchmark::kMillisecond);

// the loop closed through a plant server on another thread over loopback, unpaced: each cycle
// is a command, the server's period of plant and its measurement; round_trip_p50/p99_us are
// the controller's command-to-measurement times
void BM_PlantLink(benchmark::State& state) {
  const Setup s;
  auto law = s.config.MakeController("backstepping_smc");
  double wall = 0.0, p50 = 0.0, p99 = 0.0;
  std::int64_t cycles = 0;
  for (auto _ : state) {
    bench::PlantServerOptions so;
    so.listen = {"127.0.0.1", 0};
    so.sessions = 1;
    so.timeout_periods = 1e4;
    std::promise<int> port;
    auto bound = port.get_future();
    so.on_listening = [&port](int p) { port.set_value(p); };
    auto server = std::async(std::launch::async, [&] { return bench::RunPlantServer(s.spec, s.road, so); });
    bench::RealtimeOptions o = Unpaced();
    o.plant = bench::link::Endpoint{"127.0.0.1", bound.get()};
    const auto t0 = std::chrono::steady_clock::now();
    const bench::RealtimeOutput out = bench::RunRealtime(s.spec, *law, s.road, o, bench::SeriesLog::kMetrics);
    wall += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    server.get();
    cycles += s.spec.sim.ControlSteps();
    p50 = out.link->round_trip.p50_s * 1e6;
    p99 = out.link->round_trip.p99_s * 1e6;
  }
  PerCycle(state, wall, cycles);
  state.counters["round_trip_p50_us"] = p50;
  state.counters["round_trip_p99_us"] = p99;
}
BENCHMARK(BM_PlantLink)->Name("realtime/plant_link_unpaced")->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace seatbench
