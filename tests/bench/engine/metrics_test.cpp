// Per-run metrics on synthetic series with known answers: band RMS in the default and
// configured bands, ISO 2631-1 ratios and class, SEAT, switching rate, chattering,
// reductions, determinism, and the `analysis` section of a parameter file.
#include "bench/engine/metrics.hpp"

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "analysis/iso2631.hpp"
#include "bench/engine/config.hpp"
#include "bench/engine/scenario_catalog.hpp"

using namespace seatbench::bench;
using Catch::Matchers::Contains;
using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;

namespace {

constexpr double kFs_hz = 1000.0;
constexpr double kPi = std::numbers::pi;

SimulationParams Sim() {
  SimulationParams sim;
  sim.duration_s = 30.0;
  sim.settle_s = 10.0;  // lets the Wk high-pass settle
  return sim;
}

// every signal zero except a 10 Hz unit seat acceleration, a body acceleration twice
// as large, a 3 Hz sliding surface and a smooth 2 Hz damper force (plus `chatter_n`
// of a 200 Hz square wave)
RunOutput Synthetic(double chatter_n = 0.0) {
  RunOutput run;
  Series& s = run.series;
  const auto n = static_cast<std::size_t>(30.0 * kFs_hz);
  for (std::vector<double>* v :
       {&s.time_s, &s.road_m, &s.seat_disp_m, &s.seat_vel_m_per_s, &s.seat_accel_m_per_s2, &s.body_disp_m,
        &s.body_vel_m_per_s, &s.body_accel_m_per_s2, &s.tyre_disp_m, &s.tyre_load_n, &s.ref_seat_disp_m,
        &s.ref_seat_vel_m_per_s, &s.ref_seat_accel_m_per_s2, &s.e1_m_s, &s.e2_m, &s.e3_m_per_s,
        &s.sliding_surface, &s.stroke_m, &s.stroke_vel_m_per_s, &s.demanded_force_n, &s.damper_force_n,
        &s.produced_force_n, &s.cylinder_disp_m, &s.voltage_v}) {
    v->assign(n, 0.0);
  }
  for (std::size_t i = 0; i < n; ++i) {
    const double t = static_cast<double>(i) / kFs_hz;
    s.time_s[i] = t;
    s.seat_accel_m_per_s2[i] = std::sin(2.0 * kPi * 10.0 * t);
    s.body_accel_m_per_s2[i] = 2.0 * s.seat_accel_m_per_s2[i];
    s.sliding_surface[i] = std::sin(2.0 * kPi * 3.0 * t + 0.1);
    const double square = std::sin(2.0 * kPi * 200.0 * t + 0.3) >= 0.0 ? 1.0 : -1.0;
    s.damper_force_n[i] = 100.0 * std::sin(2.0 * kPi * 2.0 * t) + chatter_n * square;
  }
  return run;
}

}  // namespace

TEST_CASE("a 10 Hz seat acceleration: bands, ISO 2631-1 ratios, class and SEAT", "[metrics]") {
  const Metrics m = ComputeRunMetrics(Synthetic(), Sim(), 2.5);
  const double rms = 1.0 / std::numbers::sqrt2;
  CHECK_THAT(m.at("seat_accel_band_4_12hz_rms_m_per_s2"), WithinRel(rms, 0.01));
  CHECK_THAT(m.at("seat_accel_band_8_12hz_rms_m_per_s2"), WithinRel(rms, 0.01));
  CHECK_THAT(m.at("seat_accel_band_0p5_80hz_rms_m_per_s2"), WithinRel(rms, 0.01));
  CHECK(m.at("seat_accel_band_1_4hz_rms_m_per_s2") < 0.01 * rms);
  CHECK(m.at("seat_accel_band_4_8hz_rms_m_per_s2") < 0.01 * rms);

  const double gain = std::abs(seatbench::analysis::DigitalResponse(seatbench::analysis::Weighting::kWk, 10.0, kFs_hz));
  const double a_w = m.at("seat_a_w_m_per_s2");
  CHECK_THAT(a_w, WithinRel(gain * rms, 1e-3));
  CHECK_THAT(m.at("seat_mtvv_a_w_ratio"), WithinRel(1.0, 0.02));
  CHECK_THAT(m.at("seat_vdv_a_w_t_ratio"), WithinRel(std::pow(3.0 / 8.0, 0.25) * std::numbers::sqrt2, 0.01));
  CHECK(m.at("seat_comfort_class_count") == seatbench::analysis::ComfortClassIndex(a_w));
  CHECK_THAT(m.at("seat_seat_pct"), WithinRel(50.0, 1e-9));
  CHECK_THAT(m.at("seat_crest_factor_ratio"), WithinRel(std::numbers::sqrt2, 0.01));
}

TEST_CASE("switching rate of s and chattering of the damper force", "[metrics]") {
  const Metrics smooth = ComputeRunMetrics(Synthetic(), Sim(), 2.5);
  CHECK_THAT(smooth.at("s_sign_change_rate_hz"), WithinAbs(6.0, 0.1));
  CHECK(smooth.at("damper_force_chattering_n") < 1.0);
  const Metrics chattering = ComputeRunMetrics(Synthetic(10.0), Sim(), 2.5);
  CHECK(chattering.at("damper_force_chattering_n") > 5.0);

  // a law without a sliding surface reports no s metrics
  RunOutput passive = Synthetic();
  passive.series.sliding_surface.assign(passive.series.size(), std::nan(""));
  const Metrics p = ComputeRunMetrics(passive, Sim(), 2.5);
  CHECK_FALSE(p.contains("s_sign_change_rate_hz"));
  CHECK_FALSE(p.contains("s_rms_si"));
}

TEST_CASE("the same series gives bitwise-identical metrics", "[metrics][determinism]") {
  const RunOutput run = Synthetic(3.0);
  CHECK(ComputeRunMetrics(run, Sim(), 2.5) == ComputeRunMetrics(run, Sim(), 2.5));
}

TEST_CASE("configured bands are reported, with their reduction vs passive", "[metrics]") {
  AnalysisParams analysis;
  analysis.bands_hz = {{9.0, 11.0}, {20.0, 40.0}};
  analysis.psd_segment_length = 2048;
  Metrics m = ComputeRunMetrics(Synthetic(), Sim(), 2.5, analysis);
  CHECK_THAT(m.at("seat_accel_band_9_11hz_rms_m_per_s2"), WithinRel(1.0 / std::numbers::sqrt2, 0.01));
  CHECK(m.contains("seat_accel_band_4_12hz_rms_m_per_s2"));  // always
  CHECK_FALSE(m.contains("seat_accel_band_1_4hz_rms_m_per_s2"));

  Metrics passive = m;
  passive["seat_accel_band_9_11hz_rms_m_per_s2"] *= 2.0;
  passive["seat_a_w_m_per_s2"] *= 4.0;
  AddReductions(m, passive);
  CHECK_THAT(m.at("seat_accel_band_9_11hz_rms_m_per_s2_reduction_pct"), WithinAbs(50.0, 1e-9));
  CHECK_THAT(m.at("seat_a_w_m_per_s2_reduction_pct"), WithinAbs(75.0, 1e-9));
  CHECK_THAT(m.at("seat_accel_band_4_12hz_rms_m_per_s2_reduction_pct"), WithinAbs(0.0, 1e-12));
}

TEST_CASE("band metric names", "[metrics]") {
  CHECK(BandRmsKey({4.0, 12.0}) == "seat_accel_band_4_12hz_rms_m_per_s2");
  CHECK(BandRmsKey({0.5, 80.0}) == "seat_accel_band_0p5_80hz_rms_m_per_s2");
  const auto& keys = ReductionKeys();
  for (const Band& b : AnalysisParams{}.bands_hz) {
    CHECK(std::find(keys.begin(), keys.end(), BandRmsKey(b)) != keys.end());
  }
}

TEST_CASE("the analysis section of a parameter file", "[metrics][config]") {
  const Config c = ParseConfig(Json::parse(
      R"({"analysis": {"bands_hz": [[2, 20], [0.5, 1]], "psd_segment_length": 1024, "chattering_cutoff_hz": 80}})"));
  REQUIRE(c.analysis.bands_hz.size() == 2);
  CHECK(c.analysis.bands_hz[1] == Band{0.5, 1.0});
  CHECK(c.analysis.psd_segment_length == 1024);
  CHECK(c.analysis.chattering_cutoff_hz == 80.0);
  const Json described = DescribeConfig(c, {}, {});
  CHECK(described["analysis"]["bands_hz"]["value"] == Json::parse("[[2.0, 20.0], [0.5, 1.0]]"));
  CHECK(described["analysis"]["psd_segment_length"]["value"] == 1024);

  struct Bad {
    const char* json;
    const char* expect;
  };
  const Bad cases[] = {
      {R"({"analysis": {"bands_hz": [[4, 12], [12, 4]]}})", "bands_hz[1]"},
      {R"({"analysis": {"bands_hz": [[4, 12], [1]]}})", "$.analysis.bands_hz[1]"},
      {R"({"analysis": {"bands_hz": 4}})", "$.analysis.bands_hz"},
      {R"({"analysis": {"psd_segment_length": 4}})", "psd_segment_length"},
      {R"({"analysis": {"band_hz": [[4, 12]]}})", "band_hz"},
  };
  for (const Bad& b : cases) {
    INFO(b.json);
    CHECK_THROWS_WITH(ParseConfig(Json::parse(b.json)), Contains(b.expect));
  }
}

TEST_CASE("a run that logs only its metrics' signals has the same metrics", "[metrics][memory]") {
  Config config;
  config.spec.sim.duration_s = 3.0;
  const ScenarioDef& def = config.Scenario("paper_road");
  const auto road = MakeRoad(def, config.spec.sim.duration_s, config.spec.sim.dt_plant_s, 7);
  for (const char* name : {"passive", "backstepping_smc"}) {
    INFO(name);
    auto a = config.MakeController(name);
    auto b = config.MakeController(name);
    const RunOutput all = Simulate(config.spec, *a, road, SeriesLog::kAll);
    const RunOutput lean = Simulate(config.spec, *b, road, SeriesLog::kMetrics);
    REQUIRE(lean.series.size() == all.series.size());
    CHECK(lean.series.time_s.empty());
    CHECK(lean.series.road_m.empty());
    CHECK(lean.series.ref_seat_accel_m_per_s2.empty());
    CHECK(lean.series.seat_accel_m_per_s2 == all.series.seat_accel_m_per_s2);
    const auto analysis = config.analysis;
    const Metrics ma = ComputeRunMetrics(all, config.spec.sim, config.spec.damper.phi_max_v, analysis);
    const Metrics ml = ComputeRunMetrics(lean, config.spec.sim, config.spec.damper.phi_max_v, analysis);
    REQUIRE(ma.size() == ml.size());
    for (const auto& [key, value] : ma) {
      INFO(key);
      CHECK((value == ml.at(key) || (std::isnan(value) && std::isnan(ml.at(key)))));
    }
  }
}

TEST_CASE("a short analysis window is named with the metrics it coarsens", "[metrics][bad-input]") {
  seatbench::bench::SimulationParams sim;
  const seatbench::bench::AnalysisParams analysis;  // 4096-sample segment: 4.096 s at 1 kHz
  sim.duration_s = 20.0;
  CHECK(seatbench::bench::AnalysisWindowWarning(sim, analysis).empty());
  sim.duration_s = 1.001;  // 1 ms after the settle
  const std::string w = seatbench::bench::AnalysisWindowWarning(sim, analysis);
  CHECK_THAT(w, Catch::Matchers::Contains("0.001 s") && Catch::Matchers::Contains("PSD") &&
                    Catch::Matchers::Contains("MTVV") && Catch::Matchers::Contains("at least 5.096 s"));
  sim.duration_s = 3.0;  // 2 s: the PSD is coarse, MTVV is fine
  CHECK_THAT(seatbench::bench::AnalysisWindowWarning(sim, analysis),
             !Catch::Matchers::Contains("MTVV") && Catch::Matchers::Contains("df = 0.5 Hz"));
}
