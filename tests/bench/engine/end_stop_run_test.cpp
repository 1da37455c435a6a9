// End stops in a whole run (docs/model.md §12.1): a soft seat on the 2 Hz HIL sine with a 10 mm free
// stroke hits its stops; the metrics count the impacts, and the stroke stays within the
// free stroke plus the elastomer's compression. Off, the run is the run without stops.
#include <catch2/catch.hpp>
#include <cmath>

#include "bench/engine/config.hpp"
#include "bench/engine/metrics.hpp"
#include "tests/bench/engine/soft_seat.hpp"

namespace seatbench::bench {
namespace {

Config SoftSeat(bool stops) { return bench::SoftSeat(stops, 6.0); }

Metrics RunPassive(const Config& c) {
  const auto road = MakeRoad(c.Scenario("hil_sine"), c.spec.sim.duration_s, c.spec.sim.dt_plant_s, 1);
  auto passive = c.MakeController("passive");
  const RunOutput out = Simulate(c.spec, *passive, road, SeriesLog::kMetrics);
  REQUIRE(out.status == RunStatus::kOk);
  return ComputeRunMetrics(out, c.spec.sim, c.spec.damper.phi_max_v, c.analysis, c.spec.end_stops);
}

TEST_CASE("end stops in a run: impacts counted, stroke held near the free stroke", "[end_stop]") {
  const Metrics free_run = RunPassive(SoftSeat(false));
  const Metrics stopped = RunPassive(SoftSeat(true));
  // without stops the soft seat swings beyond 10 mm, and no end-stop metric is reported
  REQUIRE(free_run.at("stroke_max_abs_m") > 0.012);
  CHECK(free_run.count("end_stop_impact_count") == 0);
  // with them, about two contacts per 2 Hz cycle over the 5 s after settling
  CHECK(stopped.at("end_stop_impact_count") >= 10.0);
  CHECK(stopped.at("end_stop_contact_time_pct") > 0.0);
  CHECK(stopped.at("end_stop_contact_time_pct") < 100.0);
  CHECK(stopped.at("end_stop_peak_force_n") > 0.0);
  CHECK(stopped.at("stroke_max_abs_m") < free_run.at("stroke_max_abs_m"));
  CHECK(stopped.at("stroke_peak_free_travel_pct") > 100.0);
  // the peak force is at least the stop's spring force at the peak penetration (the sample
  // there moves at a few mm/s, so its damping part is a few N)
  const Config seat = SoftSeat(true);
  const plant::EndStopParams& p = seat.spec.end_stops;
  const double delta = stopped.at("stroke_max_abs_m") - p.free_stroke_m;
  CHECK(stopped.at("end_stop_peak_force_n") >= 0.98 * (p.k_n_per_m * delta + p.k3_n_per_m3 * std::pow(delta, 3)));
}

}  // namespace
}  // namespace seatbench::bench
