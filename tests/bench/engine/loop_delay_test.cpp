// The loop delay (actuation.delay_s, docs/model.md §12.8): a command reaches the plant a whole
// number of control periods after the law decided it, the idle command until then; without a
// delay the run is as before, bit for bit; a delay that is no whole number of periods is refused.
#include <catch2/catch.hpp>
#include <bit>
#include <cstdint>
#include <vector>

#include "bench/engine/config.hpp"
#include "bench/engine/simulation.hpp"
#include "controllers/controller.hpp"

using namespace seatbench::bench;
using Catch::Matchers::Contains;
using seatbench::controllers::ActuationLayer;

namespace {

// a voltage law whose command is its sample number (mod 200) / 100 V: each sample's own
class CountingLaw final : public seatbench::controllers::CopyableController<CountingLaw> {
 public:
  std::string_view name() const override { return "counting"; }
  Json Params() const override { return Json::object(); }

 private:
  seatbench::controllers::Command DoStep(const seatbench::controllers::Observation&) noexcept override {
    seatbench::controllers::Command c;
    c.force_based = false;
    c.voltage_v = 0.01 * static_cast<double>(k_++ % 200);
    return c;
  }
  void DoReset() override { k_ = 0; }
  std::int64_t k_ = 0;
};

RunOutput RunWithDelay(double delay_s, ActuationLayer layer = ActuationLayer::kMr) {
  Config c;
  c.spec.sim.duration_s = 0.5;
  c.spec.sim.settle_s = 0.1;
  c.spec.actuation.delay_s = delay_s;
  ScenarioRun run = MakeScenarioRun(c, "paper_road", layer);
  CountingLaw law;
  return Simulate(run.spec, law, run.road, SeriesLog::kAll);
}

}  // namespace

TEST_CASE("a loop delay applies each command a whole number of periods late, 0 V before the first",
          "[delay]") {
  const RunOutput none = RunWithDelay(0.0);
  const RunOutput late = RunWithDelay(0.04);  // 40 periods of 1 ms
  const auto& v0 = none.series.voltage_v;
  const auto& v = late.series.voltage_v;
  REQUIRE(v.size() == v0.size());
  for (std::size_t k = 0; k < v.size(); ++k) {
    INFO("sample " << k);
    CHECK(v[k] == (k < 40 ? 0.0 : 0.01 * static_cast<double>((k - 40) % 200)));
  }
  // the plant felt something else: the seat moves differently once the delay matters
  CHECK(none.series.seat_accel_m_per_s2 != late.series.seat_accel_m_per_s2);
}

TEST_CASE("a delay of no whole number of periods is refused, naming the period", "[delay]") {
  CHECK_THROWS_WITH(RunWithDelay(0.0405), Contains("actuation.delay_s = 0.0405 s") && Contains("dt_ctrl_s = 0.001"));
  CHECK_THROWS_WITH(RunWithDelay(2.0), Contains("actuation.delay_s") && Contains("[0, 1] s"));
}
