// The passive trade-off frontier and the frontier gain (docs/model.md §12.4) on records with known
// metrics, and the controller labels that name the passive settings.
#include "bench/studies/frontier.hpp"

#include <catch2/catch.hpp>
#include <cmath>

#include "analysis/inference.hpp"
#include "bench/engine/config.hpp"

using namespace seatbench::bench;
using Catch::Matchers::Contains;
using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;

namespace {

RunRecord Record(const std::string& controller, int rep, double stroke_rms_m, double a_w, double impacts = 0.0) {
  RunRecord r;
  r.controller = controller;
  r.scenario = "road";
  r.repetition = rep;
  r.metrics["stroke_rms_m"] = stroke_rms_m;
  r.metrics["seat_a_w_m_per_s2"] = a_w;
  r.metrics["seat_vdv_m_per_s1_75"] = 2.0 * a_w;
  r.metrics["stroke_max_abs_m"] = 3.0 * stroke_rms_m;
  r.metrics["end_stop_impact_count"] = impacts;
  return r;
}

// three passive settings per road: soft (large W, low J), medium, firm (small W, high J),
// the road's roughness scaling both
void AddPassive(std::vector<RunRecord>& out, int rep, double scale, double soft_impacts = 0.0) {
  out.push_back(Record("passive", rep, 0.010 * scale, 1.0 * scale, soft_impacts));
  out.push_back(Record("passive@1V", rep, 0.006 * scale, 1.2 * scale));
  out.push_back(Record("passive@2V", rep, 0.004 * scale, 1.6 * scale));
}

const ControllerVerdict& Verdict(const Frontier& f, const std::string& name) {
  for (const auto& c : f.controllers) {
    if (c.controller == name) return c;
  }
  FAIL("no verdict for " << name);
  throw;
}

}  // namespace

TEST_CASE("frontier curve: the non-dominated points, stroke ascending", "[frontier]") {
  const std::vector<TradeOffPoint> pts{{0.010, 1.0}, {0.004, 1.6}, {0.006, 1.2}, {0.008, 1.3}, {0.012, 1.1}};
  const auto curve = FrontierCurve(pts);
  // (0.008, 1.3) is beaten by (0.006, 1.2); (0.012, 1.1) by (0.010, 1.0)
  REQUIRE(curve.size() == 3);
  CHECK(curve[0].stroke_rms_m == 0.004);
  CHECK(curve[1].stroke_rms_m == 0.006);
  CHECK(curve[2].stroke_rms_m == 0.010);
  bool clipped = true;
  CHECK(FrontierValue(curve, 0.006, &clipped) == 1.2);
  CHECK_FALSE(clipped);
  CHECK(FrontierValue(curve, 0.010, &clipped) == 1.0);
  CHECK_FALSE(clipped);
  CHECK_THAT(FrontierValue(curve, 0.008, &clipped), WithinRel(1.1, 1e-12));
  CHECK_FALSE(clipped);
  CHECK(FrontierValue(curve, 0.002, &clipped) == 1.6);
  CHECK(clipped);
  CHECK(FrontierValue(curve, 0.02, &clipped) == 1.0);
  CHECK(clipped);
}

TEST_CASE("frontier gain: zero for a passive setting, the margin below the frontier otherwise", "[frontier]") {
  std::vector<RunRecord> records;
  const double scales[] = {1.0, 1.1, 0.9, 1.05};
  for (int rep = 0; rep < 4; ++rep) {
    AddPassive(records, rep, scales[rep]);
    // a copy of the medium passive setting under another name
    records.push_back(Record("copy", rep, 0.006 * scales[rep], 1.2 * scales[rep]));
    // 10 % below the frontier midway between medium and soft on every road (J_f = 1.1 s)
    records.push_back(Record("better", rep, 0.008 * scales[rep], 0.99 * scales[rep]));
    // a law that wins on some roads and loses on others
    records.push_back(Record("mixed", rep, 0.006 * scales[rep], (rep % 2 == 0 ? 1.1 : 1.3) * scales[rep]));
  }
  const auto frontiers = ComputeFrontiers(records);
  REQUIRE(frontiers.size() == 1);
  const Frontier& f = frontiers[0];
  CHECK(f.roads == 4);
  REQUIRE(f.passive.size() == 3);
  CHECK(f.passive[0].controller == "passive");
  CHECK(f.passive[2].voltage_v == 2.0);
  CHECK(f.best_passive == "passive");  // no impacts anywhere: the least a_w

  const ControllerVerdict& copy = Verdict(f, "copy");
  CHECK_THAT(copy.frontier_gain_pct.mean, WithinAbs(0.0, 1e-12));
  CHECK_FALSE(copy.frontier_gain_pct.distinguishable);
  CHECK_FALSE(copy.clipped);
  CHECK_THAT(copy.reduction_vs_passive_pct.mean, WithinRel(-20.0, 1e-12));

  const ControllerVerdict& better = Verdict(f, "better");
  CHECK_THAT(better.frontier_gain_pct.mean, WithinRel(10.0, 1e-9));
  CHECK(better.frontier_gain_pct.n == 4);
  CHECK_THAT(better.reduction_vs_best_pct.mean, WithinRel(1.0, 1e-9));
  CHECK_THAT(better.mean.a_w_m_per_s2, WithinRel(0.99 * (1.0 + 1.1 + 0.9 + 1.05) / 4.0, 1e-12));

  // the interval is the Student-t one over the per-road gains
  const ControllerVerdict& mixed = Verdict(f, "mixed");
  const std::vector<double> gains{100.0 * (1.2 - 1.1) / 1.2, 100.0 * (1.2 - 1.3) / 1.2, 100.0 * (1.2 - 1.1) / 1.2,
                                  100.0 * (1.2 - 1.3) / 1.2};
  const auto ci = seatbench::analysis::MeanConfidenceInterval(gains, 0.95);
  CHECK_THAT(mixed.frontier_gain_pct.mean, WithinAbs(ci.mean, 1e-9));
  CHECK_THAT(mixed.frontier_gain_pct.half_width, WithinRel(ci.half_width, 1e-9));
  CHECK_FALSE(mixed.frontier_gain_pct.distinguishable);
}

TEST_CASE("frontier: best passive avoids end-stop impacts, and a law beyond the passive range is clipped", "[frontier]") {
  std::vector<RunRecord> records;
  for (int rep = 0; rep < 3; ++rep) {
    AddPassive(records, rep, 1.0 + 0.01 * rep, /*soft_impacts=*/4.0);
    records.push_back(Record("wide", rep, 0.02, 0.9));
  }
  const Frontier f = ComputeFrontiers(records).at(0);
  CHECK(f.best_passive == "passive@1V");
  const ControllerVerdict& wide = Verdict(f, "wide");
  CHECK(wide.clipped);
  CHECK(wide.frontier_gain_pct.distinguishable);
}

TEST_CASE("frontier: none without two passive settings, and failed runs leave their road out", "[frontier]") {
  std::vector<RunRecord> records{Record("passive", 0, 0.01, 1.0), Record("smc", 0, 0.01, 0.9)};
  CHECK(ComputeFrontiers(records).empty());
  records.clear();
  for (int rep = 0; rep < 3; ++rep) AddPassive(records, rep, 1.0);
  records[4].status = RunStatus::kDiverged;  // passive@1V on road 1
  records.push_back(Record("smc", 0, 0.006, 1.0));
  const Frontier f = ComputeFrontiers(records).at(0);
  CHECK(f.roads == 2);
  CHECK(Verdict(f, "smc").frontier_gain_pct.n == 1);
  CHECK(std::isnan(Verdict(f, "smc").frontier_gain_pct.half_width));
  CHECK_FALSE(Verdict(f, "smc").frontier_gain_pct.distinguishable);
}

TEST_CASE("controller labels: passive@<v>V sets the voltage, anything else is refused by name", "[frontier][config]") {
  const ControllerLabel plain = ParseControllerLabel("smc");
  CHECK(plain.law == "smc");
  CHECK(plain.params.empty());
  const ControllerLabel p = ParseControllerLabel("passive@1.25V");
  CHECK(p.law == "passive");
  CHECK(p.params.at("voltage_v").get<double>() == 1.25);
  CHECK(PassiveLabel(1.25) == "passive@1.25V");
  CHECK(PassiveLabel(2.5 * 3 / 10) == "passive@0.75V");
  CHECK(PassiveLabel(2.5 / 3.0) == "passive@0.8333333333333334V");
  CHECK(ParseControllerLabel(PassiveLabel(2.5 / 3.0)).params.at("voltage_v").get<double>() == 2.5 / 3.0);
  for (const char* bad : {"smc@1V", "passive@", "passive@1", "passive@xV", "passive@-1V", "passive@1.5.0V"}) {
    INFO(bad);
    CHECK_THROWS_WITH(ParseControllerLabel(bad), Contains(std::string("'") + bad + "'"));
  }
  Config config;
  const auto c = config.MakeController("passive@2V");
  CHECK(c->Params().at("voltage_v").get<double>() == 2.0);
  double v = -1.0;
  CHECK(PassiveVoltage("passive", &v));
  CHECK(v == 0.0);
  CHECK(PassiveVoltage("passive@2V", &v));
  CHECK(v == 2.0);
  CHECK_FALSE(PassiveVoltage("smc", &v));
}
