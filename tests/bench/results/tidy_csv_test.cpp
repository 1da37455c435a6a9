// metrics.csv and runs.csv: one row per run and metric (long) and one per run (wide), with
// units from the metric names, readable without flattening summary.json.
#include <catch2/catch.hpp>
#include <sstream>
#include <string>

#include "bench/results/results_io.hpp"

namespace sb = seatbench::bench;
using Catch::Matchers::Contains;

namespace {

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

}  // namespace

TEST_CASE("tidy tables: metrics.csv long with units, runs.csv wide, not-run runs left out", "[results][csv]") {
  sb::RunRecord a;
  a.controller = "smc";
  a.scenario = "paper_road";
  a.repetition = 1;
  a.seed = 42;
  a.wall_s = 0.5;
  a.metrics = {{"seat_a_w_m_per_s2", 0.25}, {"stroke_rms_m", 0.002}, {"seat_seat_pct", NAN}};
  sb::RunRecord b = a;
  b.controller = "passive";
  b.metrics = {{"seat_a_w_m_per_s2", 0.5}, {"damper_power_mean_w", 3.0}};
  sb::RunRecord missing = a;
  missing.controller = "fuzzy_smc";
  missing.missing = true;

  const auto longform = Lines(sb::MetricsCsv({a, b, missing}));
  REQUIRE(longform.size() == 1 + 3 + 2);
  CHECK(longform[0] == "block,scenario,controller,layer,repetition,seed,metric,value,unit");
  CHECK(longform[1] == "0,paper_road,smc,mr,1,42,seat_a_w_m_per_s2,0.25,m/s^2");
  CHECK(longform[2] == "0,paper_road,smc,mr,1,42,seat_seat_pct,,%");  // NaN: empty
  CHECK(longform[3] == "0,paper_road,smc,mr,1,42,stroke_rms_m,0.002,m");
  CHECK(longform[5] == "0,paper_road,passive,mr,1,42,seat_a_w_m_per_s2,0.5,m/s^2");

  const auto wide = Lines(sb::RunsCsv({a, b, missing}));
  REQUIRE(wide.size() == 3);
  CHECK(wide[0] ==
        "block,scenario,controller,layer,repetition,seed,status,wall_time_s,damper_power_mean_w,"
        "seat_a_w_m_per_s2,seat_seat_pct,stroke_rms_m");
  CHECK(wide[1] == "0,paper_road,smc,mr,1,42,ok,0.5,,0.25,,0.002");
  CHECK(wide[2] == "0,paper_road,passive,mr,1,42,ok,0.5,3,0.5,,");

  CHECK(sb::MetricUnit("seat_vdv_m_per_s1_75") == "m/s^1.75");
  CHECK(sb::MetricUnit("e1_rms_m_s") == "m*s");
  CHECK(sb::MetricUnit("damper_force_rms_n") == "N");
  CHECK(sb::MetricUnit("voltage_saturation_ratio") == "1");
}
