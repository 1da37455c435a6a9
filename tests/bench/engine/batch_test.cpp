// Batched runs (SimulateBatch, bench/engine/batch_kernel.hpp): bitwise the runs Simulate gives,
// so a run's result depends on nothing but the run: not on the other runs in its batch, their
// number or the vector width.
#include <catch2/catch.hpp>
#include <algorithm>
#include <atomic>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "bench/engine/batch_kernel.hpp"
#include "bench/engine/config.hpp"
#include "bench/engine/metrics.hpp"
#include "bench/engine/preset.hpp"
#include "bench/engine/simulation.hpp"
#include "controllers/registry.hpp"
#include "damper/tanh.hpp"
#include "tests/bench/engine/soft_seat.hpp"
#include "tests/sanitizer.hpp"

namespace seatbench::bench {
namespace {

using controllers::ActuationLayer;

// each case's record: 3 s, 1.5 s in the sanitizer build (the same steps and code, fewer of them)
constexpr double kDuration = testing::kSanitized ? 1.5 : 3.0;

Config SoftSeat() { return bench::SoftSeat(true, kDuration); }

Config PaperDamper() {
  Config c;
  c.spec.sim.duration_s = kDuration;
  return c;
}

struct Case {
  std::string name;
  Config config;
  std::string scenario;
};

// the realistic seat: a Bouc–Wen plant damper (its three states in the plant's RK4), end stops
Config Seat() {
  Config c = ApplyPreset(FindPreset("car_corner_seat"), Config{});
  c.spec.sim.duration_s = kDuration;
  return c;
}

// a Bouc–Wen plant damper whose γ and β are 1000 times Spencer's prototype set:
// its fastest rate ≈ 2 √(A (γ+β)) |ẋ − ẏ| splits a plant step into parts once |ẋ − ẏ| passes
// about 3 mm/s (up to some 20 parts here), so the lanes of a batch take different numbers of parts
Config SharpBoucWen() {
  Config c = PaperDamper();
  damper::BoucWenParams bw;
  bw.gamma_per_m2 *= 1000.0;
  bw.beta_per_m2 *= 1000.0;
  c.spec.plant_damper = bw;
  return c;
}

std::vector<Case> Cases() {
  return {{"paper damper, paper road", PaperDamper(), "paper_road"},
          {"soft seat with end stops, HIL sine", SoftSeat(), "hil_sine"},
          {"soft seat with end stops, ISO 7096 EM6 platform", SoftSeat(), "em6"},
          {"seat preset (Bouc-Wen plant damper, end stops), EM3 platform", Seat(), "em3"},
          {"a sharp Bouc-Wen plant damper (steps in parts), HIL sine", SharpBoucWen(), "hil_sine"}};
}

// one law's run of a case on a layer, owning what SimulateBatch points at
struct Job {
  RunSpec spec;
  std::unique_ptr<controllers::Controller> law;
  std::string label;
};

std::vector<Job> Jobs(const Config& config, ActuationLayer layer) {
  std::vector<Job> jobs;
  jobs.reserve(controllers::Registry().size());
  for (const auto& entry : controllers::Registry()) {
    Job j{config.spec, config.MakeController(entry.name), entry.name};
    j.spec.actuation.layer = layer;
    jobs.push_back(std::move(j));
  }
  return jobs;
}

std::vector<BatchRun> Runs(std::vector<Job>& jobs, const scenarios::RoadProfile& road) {
  std::vector<BatchRun> runs;
  runs.reserve(jobs.size());
  for (Job& j : jobs) runs.push_back({&j.spec, j.law.get(), &road, SeriesLog::kAll});
  return runs;
}

Metrics MetricsOf(const RunOutput& out, const Config& c) {
  return ComputeRunMetrics(out, c.spec.sim, c.spec.damper.phi_max_v, c.analysis, c.spec.end_stops);
}

bool SameBits(double a, double b) { return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b); }

// every logged sample of every signal, bitwise (the sign of a zero, a NaN's bits)
void RequireSameSeries(const Series& a, const Series& b) {
  for (const SeriesColumn& col : kSeriesColumns) {
    const auto& x = a.*col.member;
    const auto& y = b.*col.member;
    REQUIRE(x.size() == y.size());
    for (std::size_t i = 0; i < x.size(); ++i) {
      INFO(col.name << "[" << i << "]: " << x[i] << " and " << y[i]);
      REQUIRE(SameBits(x[i], y[i]));
    }
  }
}

// the kernels this CPU runs (SSE2 always: x86-64's baseline)
std::vector<std::string> Kernels() {
  std::vector<std::string> names;
  for (const char* name : {"avx512", "avx2", "sse2"}) {
    try {
      batch::SelectKernel(name);
      names.emplace_back(name);
    } catch (const std::invalid_argument&) {
      // this CPU does not run it
    }
  }
  return names;
}

// a passive law (0 V) that raises `flag` at its `at`-th step: an interrupt mid-batch
class RaiseAt final : public controllers::Controller {
 public:
  RaiseAt(std::atomic<int>& flag, int at) : flag_(flag), at_(at) {}
  std::string_view name() const override { return "raise_at"; }
  Json Params() const override { return Json::object(); }

 private:
  controllers::Command DoStep(const controllers::Observation&) noexcept override {
    if (++steps_ == at_) flag_.store(1);
    controllers::Command c;
    c.force_based = false;
    return c;
  }
  void DoReset() override { steps_ = 0; }
  std::unique_ptr<controllers::Controller> DoClone() const override { return std::make_unique<RaiseAt>(flag_, at_); }

  std::atomic<int>& flag_;
  int at_;
  int steps_ = 0;
};

TEST_CASE("batched runs are bitwise the scalar runs, every law and layer", "[batch]") {
  REQUIRE(Kernels().back() == "sse2");
  for (const Case& c : Cases()) {
    // the RK4 steps every run took, and whether the lanes of a batch differed in them
    std::int64_t most_steps = 0;
    bool lanes_differ = false;
    const auto road = MakeRoad(c.config.Scenario(c.scenario), c.config.spec.sim.duration_s,
                               c.config.spec.sim.dt_plant_s, 7);
    for (const auto layer : {ActuationLayer::kIdealActive, ActuationLayer::kIdealSemiactive, ActuationLayer::kMr}) {
      std::vector<Job> jobs = Jobs(c.config, layer);
      const std::vector<BatchRun> runs = Runs(jobs, road);
      const std::vector<RunOutput> batched = SimulateBatch(runs);
      REQUIRE(batched.size() == jobs.size());
      for (std::size_t i = 0; i < jobs.size(); ++i) {
        INFO(c.name << ", " << plant::EnumToString(layer) << ", " << jobs[i].label);
        const RunOutput scalar = Simulate(jobs[i].spec, *jobs[i].law, road);
        REQUIRE(scalar.status == batched[i].status);
        RequireSameSeries(scalar.series, batched[i].series);
        CHECK(scalar.inverse_calls == batched[i].inverse_calls);
        CHECK(scalar.rk4_steps == batched[i].rk4_steps);
        most_steps = std::max(most_steps, batched[i].rk4_steps);
        lanes_differ = lanes_differ || batched[i].rk4_steps != batched[0].rk4_steps;
        const Metrics a = MetricsOf(scalar, c.config);
        const Metrics b = MetricsOf(batched[i], c.config);
        REQUIRE(a.size() == b.size());
        for (const auto& [name, value] : a) {
          INFO(name << ": " << value << " and " << b.at(name));
          CHECK(SameBits(value, b.at(name)));
        }
      }
      // the narrower kernels (4 and 8 lanes: the first 3 and 6 runs) give the same runs
      if (layer != ActuationLayer::kMr) continue;
      for (const std::size_t n : {3, 6}) {
        const std::vector<RunOutput> few = SimulateBatch(std::span(runs).first(n));
        for (std::size_t i = 0; i < n; ++i) {
          INFO(c.name << ", " << n << " runs in a batch, " << jobs[i].label);
          RequireSameSeries(batched[i].series, few[i].series);
          CHECK(batched[i].rk4_steps == few[i].rk4_steps);
        }
      }
    }
    const std::int64_t plant_steps = c.config.spec.sim.ControlSteps() * c.config.spec.sim.SubSteps();
    INFO(c.name << ": most RK4 steps " << most_steps << " for " << plant_steps << " plant steps");
    if (c.name.starts_with("a sharp Bouc-Wen")) {
      // the split steps ran, in different numbers per lane
      CHECK(most_steps > plant_steps);
      CHECK(lanes_differ);
    } else {
      CHECK(most_steps == plant_steps);
    }
  }
}

TEST_CASE("a batched run does not depend on its batch: the other runs, their number, the vector width",
          "[batch]") {
  const Config c = SoftSeat();
  const auto road = MakeRoad(c.Scenario("hil_sine"), c.spec.sim.duration_s, c.spec.sim.dt_plant_s, 3);
  const auto road_b = MakeRoad(c.Scenario("hil_sine"), c.spec.sim.duration_s, c.spec.sim.dt_plant_s, 4);
  // every law three times: more runs than two batches take
  std::vector<Job> jobs = Jobs(c, ActuationLayer::kMr);
  for (int copy = 0; copy < 2; ++copy) {
    for (Job& j : Jobs(c, ActuationLayer::kMr)) jobs.push_back(std::move(j));
  }
  REQUIRE(jobs.size() > static_cast<std::size_t>(batch::kLanes));
  std::vector<BatchRun> runs = Runs(jobs, road);
  // the same spec, law and road as runs[2], in other company (a run on another road beside it)
  const BatchRun probe = runs[2];
  const RunOutput alone = SimulateBatch(std::vector<BatchRun>{probe})[0];
  const RunOutput in_full = SimulateBatch(runs)[2];
  BatchRun other = runs[5];
  other.road = &road_b;
  const RunOutput second = SimulateBatch(std::vector<BatchRun>{other, runs[0], probe})[2];
  // runs[2]'s first twin (a later copy of the laws) in the call's second batch or later
  const std::size_t laws = controllers::Registry().size();
  const auto lanes = static_cast<std::size_t>(batch::kLanes);
  const std::size_t twin = 2 + laws * ((lanes - 2 + laws - 1) / laws);
  REQUIRE(twin >= lanes);
  REQUIRE(twin < runs.size());
  const RunOutput second_batch = SimulateBatch(runs)[twin];
  RequireSameSeries(alone.series, in_full.series);
  RequireSameSeries(alone.series, second.series);
  RequireSameSeries(alone.series, second_batch.series);
  // every kernel this CPU runs gives the same run, bitwise, in each of its widths (4, 8 and 16
  // lanes: batches of 3, 6 and 12 runs)
  for (const std::string& kernel : Kernels()) {
    INFO(kernel);
    RequireSameSeries(alone.series, SimulateBatch(runs, kernel)[2].series);
    for (const std::size_t n : {3, 6, 12}) {
      INFO(n << " runs: " << batch::LanesFor(static_cast<int>(n)) << " lanes");
      const std::vector<BatchRun> first(runs.begin(), runs.begin() + static_cast<std::ptrdiff_t>(n));
      RequireSameSeries(alone.series, SimulateBatch(first, kernel)[2].series);
    }
  }
  CHECK(batch::LanesFor(1) == 4);
  CHECK(batch::LanesFor(5) == 8);
  CHECK(batch::LanesFor(9) == batch::kLanes);
}

// the first three laws under mr, the second with a divergence bound its run passes after a
// fraction of a second
std::vector<Job> ThreeWithOneDiverging(const Config& c) {
  std::vector<Job> jobs = Jobs(c, ActuationLayer::kMr);
  jobs.resize(3);
  jobs[1].spec.sim.divergence_bound_si = 0.002;
  return jobs;
}

TEST_CASE("a run that diverges in a batch stops as it does alone, the others go on", "[batch]") {
  const Config c = SoftSeat();
  const auto road = MakeRoad(c.Scenario("hil_sine"), c.spec.sim.duration_s, c.spec.sim.dt_plant_s, 3);
  std::vector<Job> jobs = ThreeWithOneDiverging(c);
  const std::vector<BatchRun> runs = Runs(jobs, road);
  const std::vector<RunOutput> batched = SimulateBatch(runs);
  for (std::size_t i = 0; i < jobs.size(); ++i) {
    const RunOutput alone = SimulateBatch(std::vector<BatchRun>{runs[i]})[0];
    REQUIRE(batched[i].status == alone.status);
    RequireSameSeries(alone.series, batched[i].series);
  }
  REQUIRE(batched[1].status == RunStatus::kDiverged);
  CHECK(batched[1].failure.time_s < 1.0);
  CHECK(batched[0].status == RunStatus::kOk);
  CHECK(batched[0].series.size() == static_cast<std::size_t>(c.spec.sim.ControlSteps()));
}

TEST_CASE("an interrupt stops a batch's runs at the next period, a diverged run keeps its result", "[batch]") {
  const Config c = SoftSeat();
  const auto road = MakeRoad(c.Scenario("hil_sine"), c.spec.sim.duration_s, c.spec.sim.dt_plant_s, 3);
  // run 1 diverges early; run 2's law raises the flag at its 1000th step (t = 0.999 s)
  std::vector<Job> jobs = ThreeWithOneDiverging(c);
  std::atomic<int> stop{0};
  jobs[2].law = std::make_unique<RaiseAt>(stop, 1000);
  const std::vector<RunOutput> out = SimulateBatch(Runs(jobs, road), {}, &stop);
  REQUIRE(stop.load() == 1);
  REQUIRE(out[1].status == RunStatus::kDiverged);
  CHECK_FALSE(out[1].stopped);
  REQUIRE(out[1].failure.time_s < 0.999);
  for (const std::size_t i : {std::size_t{0}, std::size_t{2}}) {
    INFO("run " << i);
    CHECK(out[i].stopped);
    CHECK(out[i].status == RunStatus::kOk);
    // the periods up to the one whose sample raised the flag, every signal cut there
    CHECK(out[i].series.size() == 1000);
    CHECK(out[i].series.stroke_m.size() == 1000);
  }
  // Simulate stops the same way
  stop.store(0);
  const RunOutput alone = Simulate(jobs[2].spec, *jobs[2].law, road, SeriesLog::kAll, &stop);
  CHECK(alone.stopped);
  CHECK(alone.series.size() == 1000);
}

TEST_CASE("SimulateBatch refuses runs it does not take", "[batch]") {
  const Config c = PaperDamper();
  const auto road = MakeRoad(c.Scenario("paper_road"), c.spec.sim.duration_s, c.spec.sim.dt_plant_s, 3);
  std::vector<Job> jobs = Jobs(c, ActuationLayer::kMr);
  jobs.resize(2);
  jobs[1].spec.actuation.layer = ActuationLayer::kHil;
  CHECK_FALSE(Batchable(jobs[1].spec));
  CHECK_THROWS_AS(SimulateBatch(Runs(jobs, road)), std::invalid_argument);
  jobs[1].spec = c.spec;
  jobs[1].spec.sim.duration_s = 2.0;
  CHECK_THROWS_AS(SimulateBatch(Runs(jobs, road)), std::invalid_argument);
  const std::vector<BatchRun> one = Runs(jobs, road);
  CHECK_THROWS_AS(SimulateBatch(std::span(one).first(1), "avx1024"), std::invalid_argument);
  // two runs of one law instance would interleave its steps
  jobs[1].spec = c.spec;
  std::vector<BatchRun> shared = Runs(jobs, road);
  shared[1].controller = shared[0].controller;
  CHECK_THROWS_AS(SimulateBatch(shared), std::invalid_argument);
}

TEST_CASE("each kernel's tanh is damper::Tanh, bitwise, NaN and infinities included", "[batch][tanh]") {
  std::vector<double> y;
  for (double v = -25.0; v <= 25.0; v += 1.0 / 4096.0) y.push_back(v);
  for (double v = 1e-300; v < 1.0; v *= 1.7) y.push_back(v);
  for (const double v : {0.0, -0.0, 19.0, std::nextafter(19.0, 20.0), 19.5, 1e300, -1e300,
                         std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity(),
                         std::numeric_limits<double>::denorm_min(), std::numeric_limits<double>::quiet_NaN()}) {
    y.push_back(v);
  }
  for (const std::string& name : Kernels()) {
    const batch::Kernel* kernel = &batch::SelectKernel(name);
    INFO(name);
    // the last vector is partly filled
    REQUIRE(y.size() % batch::kLanes != 0);
    std::vector<double> t(y.size());
    kernel->tanh(y.data(), t.data(), static_cast<int>(y.size()));
    for (std::size_t i = 0; i < y.size(); ++i) {
      const double scalar = damper::Tanh(y[i]);
      INFO("tanh(" << y[i] << "): kernel " << t[i] << ", damper::Tanh " << scalar);
      if (std::isnan(scalar)) {
        REQUIRE(std::isnan(t[i]));
      } else {
        REQUIRE(std::bit_cast<std::uint64_t>(t[i]) == std::bit_cast<std::uint64_t>(scalar));
      }
    }
  }
}

}  // namespace
}  // namespace seatbench::bench
