// docs/model.md §1: halving dt_plant must change every reported RMS by < 0.1 %. The plant runs the full
// simulation loop (MR damper at 0 V, passive baseline) at dt_plant = 1e-4 s and 5e-5 s.
#include <catch2/catch.hpp>
#include <cmath>
#include <span>
#include <string>
#include <vector>

#include "analysis/statistics.hpp"
#include "bench/engine/simulation.hpp"
#include "controllers/passive.hpp"
#include "scenarios/road.hpp"

namespace seatbench::plant {
namespace {

using Catch::Matchers::WithinRel;

double SettledRms(const std::vector<double>& x, double dt_ctrl_s, double settle_s) {
  return analysis::ComputeStats(analysis::SettledTail(x, 1.0 / dt_ctrl_s, settle_s)).rms;
}

TEST_CASE("Halving dt_plant changes every RMS by < 0.1 % (docs/model.md §1)", "[plant][rk4][dt_halving][accuracy]") {
  constexpr double kDuration = 15.0;
  constexpr double kFine = 5e-5;
  constexpr double kCoarse = 1e-4;

  // one road for both runs: the OU road at another step is another realisation, so the coarse
  // road is every second sample of the fine one
  const scenarios::RoadProfile fine_road =
      scenarios::GeneratePaperRoad(scenarios::PaperRoadParams{}, kDuration, kFine, 20240611);
  scenarios::RoadProfile coarse_road{kCoarse, {}};
  for (std::size_t i = 0; i < fine_road.z0_m.size(); i += 2) {
    coarse_road.z0_m.push_back(fine_road.z0_m[i]);
  }
  REQUIRE(coarse_road.z0_m.size() == scenarios::RoadSampleCount(kDuration, kCoarse));

  bench::RunSpec spec;
  spec.sim.duration_s = kDuration;
  spec.sim.dt_ctrl_s = 1e-3;
  spec.sim.settle_s = 1.0;
  controllers::Passive passive(spec.plant, controllers::PassiveParams{});
  spec.sim.dt_plant_s = kCoarse;
  const bench::RunOutput coarse = bench::Simulate(spec, passive, coarse_road);
  REQUIRE(coarse.status == bench::RunStatus::kOk);

  // the fine run sees either the fine road (the coarse road plus the OU detail at the
  // midpoints: the docs/model.md's check) or the coarse road refined linearly (the same continuous
  // input: the integrator's own error, which is far smaller)
  scenarios::RoadProfile refined_road{kFine, {}};
  for (std::size_t i = 0; i + 1 < coarse_road.z0_m.size(); ++i) {
    refined_road.z0_m.push_back(coarse_road.z0_m[i]);
    refined_road.z0_m.push_back(0.5 * (coarse_road.z0_m[i] + coarse_road.z0_m[i + 1]));
  }
  refined_road.z0_m.push_back(coarse_road.z0_m.back());
  REQUIRE(refined_road.z0_m.size() == fine_road.z0_m.size());
  const bool same_input = GENERATE(false, true);
  const double tolerance_pct = same_input ? 1e-5 : 0.1;
  spec.sim.dt_plant_s = kFine;
  const bench::RunOutput fine =
      bench::Simulate(spec, passive, same_input ? refined_road : fine_road);
  REQUIRE(fine.status == bench::RunStatus::kOk);
  REQUIRE(coarse.series.size() == fine.series.size());

  struct Signal {
    const char* name;
    std::vector<double> bench::Series::*member;
  };
  const Signal signals[] = {
      {"seat_accel", &bench::Series::seat_accel_m_per_s2},
      {"seat_vel", &bench::Series::seat_vel_m_per_s},
      {"seat_disp", &bench::Series::seat_disp_m},
      {"body_accel", &bench::Series::body_accel_m_per_s2},
      {"stroke", &bench::Series::stroke_m},
      {"stroke_vel", &bench::Series::stroke_vel_m_per_s},
      {"tyre_load", &bench::Series::tyre_load_n},
      {"damper_force", &bench::Series::damper_force_n},
  };
  for (const Signal& sig : signals) {
    const double rms_coarse = SettledRms(coarse.series.*sig.member, spec.sim.dt_ctrl_s, 1.0);
    const double rms_fine = SettledRms(fine.series.*sig.member, spec.sim.dt_ctrl_s, 1.0);
    const double change_pct = 100.0 * (rms_coarse - rms_fine) / rms_fine;
    INFO((same_input ? "refined coarse road" : "fine road")
         << ", " << sig.name << ": RMS " << rms_coarse << " at 1e-4 s, " << rms_fine
         << " at 5e-5 s, change " << change_pct << " %");
    CHECK(std::abs(change_pct) < tolerance_pct);
  }
}

}  // namespace
}  // namespace seatbench::plant
