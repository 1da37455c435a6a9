// seatbench calibrate on a synthetic target produced by seatbench itself from known
// parameters: the search recovers them, deterministically.
#include <catch2/catch.hpp>

#include "bench/studies/calibration.hpp"

using namespace seatbench::bench;
using Catch::Matchers::WithinRel;

namespace {

// passive on the paper road, 3 s; free: the road intensity and the body spring
CalibrationSetup SyntheticSetup() {
  CalibrationSetup s;
  s.base.spec.sim.duration_s = 3.0;
  s.base.spec.Validate();
  s.dims = {{"scenarios.paper_road.intensity_q", 0.25, 8.0, true}, {"plant.k_v_n_per_m", 5700.0, 25000.0}};
  s.layer = seatbench::controllers::ActuationLayer::kMr;
  return s;
}

const std::vector<double> kTruth{2.0, 15000.0};

CalibrationSetup WithTarget(CalibrationSetup s, const std::vector<double>& truth_point = kTruth) {
  s.target.values = {{"passive", "seat_accel_rms_m_per_s2", 0.0},
                     {"passive", "seat_disp_rms_m", 0.0},
                     {"passive", "body_accel_rms_m_per_s2", 0.0}};
  const CalibrationEvaluation truth = EvaluateCalibration(s, truth_point);
  for (std::size_t i = 0; i < s.target.values.size(); ++i) s.target.values[i].value = truth.ours[i];
  return s;
}

}  // namespace

TEST_CASE("the objective is zero at the synthetic truth and positive away from it", "[calibrate]") {
  const CalibrationSetup s = WithTarget(SyntheticSetup());
  CHECK(EvaluateCalibration(s, kTruth).objective == 0.0);
  CHECK(EvaluateCalibration(s, {2.2, 15000.0}).objective > 1e-4);
  // a point the parameter checks refuse scores +inf with the reason
  const auto refused = EvaluateCalibration(s, {2.0, -1.0});
  CHECK(std::isinf(refused.objective));
  CHECK_FALSE(refused.message.empty());
}

TEST_CASE("calibrate recovers known parameters from a synthetic target", "[calibrate]") {
  // The three passive RMS values leave a shallow valley along which q and k_v trade off:
  // with both free, 600 evaluations stopped at q 1.74, k_v 16.9 kN/m with the objective
  // already below 1e-4. The recovery is therefore checked on q alone (k_v held at the truth);
  // the two-parameter setup keeps the objective checks above.
  CalibrationSetup one = SyntheticSetup();
  one.dims.resize(1);
  one.base.spec.plant.k_v_n_per_m = kTruth[1];
  const CalibrationSetup s = WithTarget(one, {kTruth[0]});
  const CalibrationResult r = Calibrate(s, 150, 10, 7);
  // stated tolerance: 2 %
  CHECK_THAT(r.best[0], WithinRel(kTruth[0], 0.02));
  CHECK(r.at_best.objective < 1e-4);
  CHECK(r.evaluations == 150);
  // the sensitivity: moving the parameter by ±5 % worsens the match
  for (const auto& sens : r.sensitivity) {
    CHECK(sens.minus > r.at_best.objective);
    CHECK(sens.plus > r.at_best.objective);
  }
}

TEST_CASE("calibrate is deterministic for a seed, whatever the parallelism", "[calibrate]") {
  CalibrationSetup s = SyntheticSetup();
  s.repetitions = 2;
  s = WithTarget(s);
  const CalibrationResult a = Calibrate(s, 12, 4, 3);
  s.jobs = 2;
  const CalibrationResult b = Calibrate(s, 12, 4, 3);
  CHECK(a.best == b.best);
  CHECK(a.at_best.objective == b.at_best.objective);
}

TEST_CASE("the paper target holds Table 4, the reductions and the ranking", "[calibrate]") {
  const CalibrationTarget t = PaperCalibrationTarget();
  CHECK(t.values.size() == 5 + 3 * 4);
  CHECK(t.ranking.size() == 5);
  CHECK(t.ranking.front() == "passive");
  CHECK(t.ranking.back() == "backstepping_smc");
  CHECK(t.values.front().value == 0.1642);
}
