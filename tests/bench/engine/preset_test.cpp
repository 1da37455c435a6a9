// Parameter presets and the provenance of overridden fields: a field set by a preset shows
// the preset's label, one set by a parameter file shows Assumed and the file, and results
// and `list` no longer show the default's label for either.
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>

#include "bench/engine/preset.hpp"
#include "damper/rig_synth.hpp"
#include "scenarios/rng.hpp"
#include "tests/bench/cli_runner.hpp"

using namespace seatbench::bench;
using Catch::Matchers::Contains;
using namespace seatbench::testing;  // RunCli, Scratch, WriteFile (cli_runner.hpp)

namespace {

const char* kPresetText = R"({
  "preset": "test_fit", "doc": "a fitted seat mass and road",
  "parameters": {"plant": {"m_s_kg": 95}, "scenarios": {"paper_road": {"intensity_q": 0.5}}},
  "provenance": {"plant.m_s_kg": "Calibrated", "scenarios.paper_road.intensity_q": "Calibrated"},
  "fit": {"objective": 0.25}})";

std::string PresetError(const Json& j) {
  try {
    ParsePreset(j, "p.json");
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("the paper preset is the embedded defaults and marks nothing", "[preset]") {
  const Config c = ApplyPreset(FindPreset("paper"), Config{});
  CHECK(c.origins.empty());
  CHECK(DescribeConfig(c, {"smc"}, {"paper_road"}) == DescribeConfig(Config{}, {"smc"}, {"paper_road"}));
  CHECK_THAT(PresetNames(), Contains("paper"));
}

TEST_CASE("a preset's fields carry its label and name in the results", "[preset]") {
  const Preset p = ParsePreset(Json::parse(kPresetText), "test");
  const Config c = ApplyPreset(p, Config{});
  CHECK(c.spec.plant.m_s_kg == 95.0);
  const Json d = DescribeConfig(c, {}, {"paper_road"});
  CHECK(d["plant"]["m_s_kg"]["provenance"] == "Calibrated");
  CHECK(d["plant"]["m_s_kg"]["source"] == "preset test_fit");
  CHECK(d["scenarios"]["paper_road"]["params"]["intensity_q"]["provenance"] == "Calibrated");
  // untouched fields keep their default label and have no source
  CHECK(d["plant"]["k_s_n_per_m"]["provenance"] == "Assumed");
  CHECK_FALSE(d["plant"]["k_s_n_per_m"].contains("source"));
  // the file format round-trips
  CHECK(PresetJson(ParsePreset(PresetJson(p), "again")) == PresetJson(p));
}

TEST_CASE("a parameter file over a preset wins and is named as the source", "[preset]") {
  const auto dir = Scratch("preset_params");
  const std::string file =
      WriteFile(dir / "mine.json", R"({"plant": {"m_s_kg": 70}, "controllers": {"smc": {"c1_per_s2": 30}}})");
  const Config c = LoadConfigFile(file, ApplyPreset(ParsePreset(Json::parse(kPresetText), "test"), Config{}));
  CHECK(c.spec.plant.m_s_kg == 70.0);
  const Json d = DescribeConfig(c, {"smc"}, {"paper_road"});
  CHECK(d["plant"]["m_s_kg"]["provenance"] == "Assumed");
  CHECK(d["plant"]["m_s_kg"]["source"] == "params file " + file);
  // a Paper gain set by the user is no longer labelled Paper
  CHECK(DescribeConfig(Config{}, {"smc"}, {})["controllers"]["smc"]["c1_per_s2"]["provenance"] == "Paper");
  CHECK(d["controllers"]["smc"]["c1_per_s2"]["provenance"] == "Assumed");
  CHECK(d["controllers"]["smc"]["c1_per_s2"]["source"] == "params file " + file);
  CHECK(d["scenarios"]["paper_road"]["params"]["intensity_q"]["source"] == "preset test_fit");
}

TEST_CASE("bad presets name the file and the JSON path", "[preset][bad-input]") {
  Json j = Json::parse(kPresetText);
  j["provenance"].erase("plant.m_s_kg");
  CHECK_THAT(PresetError(j), Contains("p.json: $.provenance: no label for plant.m_s_kg"));
  j = Json::parse(kPresetText);
  j["provenance"]["plant.m_s_kg"] = "Guessed";
  CHECK_THAT(PresetError(j), Contains("$.provenance.plant.m_s_kg: expected one of Paper, Derived"));
  j = Json::parse(kPresetText);
  j["provenance"]["plant.k_s_n_per_m"] = "Calibrated";
  CHECK_THAT(PresetError(j), Contains("plant.k_s_n_per_m: labels a field the parameters do not set"));
  j = Json::parse(kPresetText);
  j["parameters"]["plant"]["m_s_kg"] = -1;
  CHECK_THAT(PresetError(j), Contains("$.plant.m_s_kg"));
  j = Json::parse(kPresetText);
  j["extra"] = 1;
  CHECK_THAT(PresetError(j), Contains("$.extra: unknown key"));
}

TEST_CASE("an unknown preset exits 2 naming the known ones and writes nothing", "[preset][bad-input][cli]") {
  const auto dir = Scratch("preset_unknown");
  const auto r = RunCli("reproduce --preset paper_typo --duration 2 --out " + (dir / "out").string());
  CHECK(r.exit_code == 2);
  CHECK_THAT(r.output, Contains("unknown preset 'paper_typo'; known presets: car_corner_seat, paper"));
  CHECK_FALSE(std::filesystem::exists(dir / "out"));
}

TEST_CASE("list shows the provenance of a preset's and a file's fields", "[preset][cli]") {
  const auto dir = Scratch("preset_list");
  const std::string preset = WriteFile(dir / "fit.json", kPresetText);
  const std::string params = WriteFile(dir / "mine.json", R"({"plant": {"k_s_n_per_m": 12000}})");
  const auto r = RunCli("list parameters --preset " + preset + " --params " + params);
  REQUIRE(r.exit_code == 0);
  CHECK_THAT(r.output, Contains("m_s_kg = 95.0 kg in (0, inf) [Calibrated, preset test_fit]"));
  CHECK_THAT(r.output, Contains("k_s_n_per_m = 12000.0 N/m in [0, inf) [Assumed, params file " + params + "]"));
}

TEST_CASE("the seat preset is Feng et al. 2025's rig: its damper's published forces, a 2 Hz seat, no second damper",
          "[preset][seat]") {
  const Preset seat = FindPreset("seat");
  const Config c = ApplyPreset(seat, Config{});
  // the published peak forces on the damper's axis at +-8 mm, 2 Hz (216.61 N at 0 A, 1151.91 N
  // at 2 A), from the seat-coordinate damper: seat stroke 8 mm / r, force x 1/r
  const double r = seat.fit.at("linkage_ratio").get<double>();
  for (const auto& [current_a, published_n] : {std::pair{0.0, 216.61}, std::pair{2.0, 1151.91}}) {
    seatbench::damper::SynthExcitation sine;
    sine.amplitude_m = 0.008 / r;
    sine.frequency_hz = 2.0;
    sine.duration_s = 2.0;
    sine.sample_rate_hz = 10000.0;
    seatbench::damper::SynthVoltage constant;
    constant.levels_v = {current_a};
    seatbench::scenarios::Rng rng(1);
    const auto s = seatbench::damper::SynthesizeRig(c.spec.damper, sine, constant, {},
                                                    seatbench::damper::RandomSourceOf(rng));
    double peak = 0.0;
    for (const double f : s.force_n) peak = std::max(peak, std::abs(f));
    INFO(current_a << " A: " << peak / r << " N on the damper's axis");
    CHECK_THAT(peak / r, Catch::Matchers::WithinRel(published_n, 0.05));
  }
  // saturating above 1.6 A: within 5 % of the 2 A force
  CHECK(seat.fit.at("force_at_1_6_a_over_2_a").get<double>() > 0.95);
  // the 0 A seat's resonance: the air spring and the 60 kg load (the damper adds no stiffness)
  CHECK(c.spec.plant.m_s_kg == 60.0);
  CHECK(c.spec.damper.kd0_n_per_m == 0.0);
  const double f_n = std::sqrt(c.spec.plant.k_s_n_per_m / c.spec.plant.m_s_kg) / (2.0 * M_PI);
  CHECK(f_n >= 2.0);
  CHECK(f_n <= 2.1);
  // no parallel viscous damper but the air spring's own: c_s below 0.1 of critical
  CHECK(c.spec.plant.c_s_n_s_per_m < 0.1 * 2.0 * std::sqrt(c.spec.plant.k_s_n_per_m * c.spec.plant.m_s_kg));
  CHECK_FALSE(c.spec.plant_damper.has_value());  // the plant's damper is the model's
  CHECK(c.spec.damper.eta_per_s > 0.0);          // behind the command lag
  CHECK(c.origins.at("plant.m_s_kg").provenance == seatbench::plant::Provenance::kPaper);
}

TEST_CASE("the car-corner damper set stays a preset under a name that says what it is", "[preset][seat]") {
  const Preset corner = FindPreset("car_corner_seat");
  CHECK_THAT(corner.doc, Contains("a passenger-car corner"));
  CHECK(ApplyPreset(corner, Config{}).spec.plant_damper.has_value());
}
