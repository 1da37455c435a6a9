// The reproduce verdict: the paper's values within tolerance per layer, the ranking, the
// closest preset; and Tables 3-5 in full.
#include <catch2/catch.hpp>
#include <string>

#include "bench/report/tables.hpp"

using namespace seatbench::bench;
using Catch::Matchers::Contains;
using Catch::Matchers::StartsWith;

namespace {

// the paper's five controllers on paper_road with the paper's values (docs/model.md §9), the RMS of
// acceleration and displacement falling in the paper's order; `edit` changes them
std::vector<RunRecord> PaperRecords(seatbench::controllers::ActuationLayer layer,
                                    const std::function<void(const std::string&, Metrics&)>& edit = {}) {
  std::vector<RunRecord> out;
  double rms = 1.0;
  for (const PaperRow& row : PaperRows()) {
    RunRecord r;
    r.controller = row.controller;
    r.scenario = "paper_road";
    r.layer = layer;
    r.metrics = {{"seat_vel_rms_m_per_s", row.vel_rms},
                 {"seat_vel_rms_m_per_s_reduction_pct", row.vel_red},
                 {"seat_accel_rms_m_per_s2_reduction_pct", row.acc_red},
                 {"seat_disp_rms_m_reduction_pct", row.disp_red},
                 {"seat_accel_rms_m_per_s2", rms},
                 {"seat_disp_rms_m", 0.01 * rms}};
    rms -= 0.1;
    if (edit) edit(row.controller, r.metrics);
    out.push_back(std::move(r));
  }
  return out;
}

}  // namespace

TEST_CASE("reproduce verdict: the paper's own values are reproduced", "[reproduce]") {
  const auto scores = ScoreReproduction(PaperRecords(seatbench::controllers::ActuationLayer::kMr), "paper_road");
  REQUIRE(scores.size() == 1);
  CHECK(scores[0].values == 17);
  CHECK(scores[0].within == 17);
  CHECK(scores[0].rankings_held == 3);
  CHECK_THAT(ReproduceVerdict(scores, "test", {}), StartsWith("REPRODUCED (test)") && Contains("mr 17/17"));
}

TEST_CASE("reproduce verdict: the tolerance edges, the ranking and the closest preset", "[reproduce]") {
  using seatbench::controllers::ActuationLayer;
  // passive's velocity RMS 9.9 % high (in), smc's 10.1 % high (out); fuzzy_smc's acceleration
  // reduction 5 points low (in), skyhook_backstepping's 5.1 (out); displacement ranking broken
  auto records = PaperRecords(ActuationLayer::kMr, [](const std::string& c, Metrics& m) {
    if (c == "passive") m["seat_vel_rms_m_per_s"] *= 1.099;
    if (c == "smc") m["seat_vel_rms_m_per_s"] *= 1.101;
    if (c == "fuzzy_smc") m["seat_accel_rms_m_per_s2_reduction_pct"] -= 5.0;
    if (c == "skyhook_backstepping") m["seat_accel_rms_m_per_s2_reduction_pct"] -= 5.1;
    if (c == "backstepping_smc") m["seat_disp_rms_m"] = 1.0;
  });
  const auto ideal = PaperRecords(ActuationLayer::kIdealActive, [](const std::string& c, Metrics& m) {
    if (c != "passive") m["seat_vel_rms_m_per_s_reduction_pct"] += 20.0;
  });
  records.insert(records.end(), ideal.begin(), ideal.end());
  const auto scores = ScoreReproduction(records, "paper_road");
  REQUIRE(scores.size() == 2);
  const ReproduceScore& mr = scores[0].layer == ActuationLayer::kMr ? scores[0] : scores[1];
  const ReproduceScore& active = scores[0].layer == ActuationLayer::kMr ? scores[1] : scores[0];
  CHECK(mr.within == 15);
  CHECK(mr.rankings_held == 2);
  CHECK(active.within == 13);
  // the closest preset: most values within, then the least objective
  const std::vector<std::pair<std::string, std::vector<ReproduceScore>>> presets{
      {"far", {active}}, {"near", {mr}}, {"also_near_but_worse", {mr}}};
  auto worse = presets;
  worse[2].second[0].objective += 1.0;
  const std::string verdict = ReproduceVerdict(scores, "test", worse);
  INFO(verdict);
  CHECK_THAT(verdict, StartsWith("NOT REPRODUCED (test)"));
  CHECK_THAT(verdict, Contains("mr 15/17") && Contains("ideal_active 13/17") && Contains("2 of 3 signals on mr"));
  CHECK_THAT(verdict, Contains("Closest preset: near (mr 15/17)"));
  CHECK_THAT(verdict, Contains("| far | 13/17 | 3/3 |"));
}

TEST_CASE("reproduce tables: Tables 3, 4 and 5 in full for every layer", "[reproduce]") {
  const std::string t = ReproduceTables(PaperRecords(seatbench::controllers::ActuationLayer::kMr), "paper_road");
  CHECK_THAT(t, Contains("### Table 3: seat acceleration") && Contains("### Table 4: seat velocity") &&
                    Contains("### Table 5: seat displacement"));
  CHECK_THAT(t, Contains("| smc | n/a | n/a | n/a | 0.9000 | 31.0 / 31.0 / 0.0 |"));
  CHECK_THAT(t, Contains("by displacement RMS: holds"));
}

TEST_CASE("the seat rig's verdict: a relative change within 5 points of the rig or of their simulation",
          "[reproduce][seat-rig]") {
  const double rig = RelativeChangePct(1.19, 0.99);  // their FW-RMS on the rig: -16.8 %
  const double sim = RelativeChangePct(1.07, 1.04);  // in their simulation: -2.8 %
  CHECK_THAT(rig, Catch::Matchers::WithinAbs(-16.81, 0.01));
  CHECK_THAT(sim, Catch::Matchers::WithinAbs(-2.80, 0.01));
  // passive at 1.0 and skyhook at 1 + change/100 on two roads, every figure's metric alike
  auto records = [](double change_pct) {
    std::vector<RunRecord> out;
    for (int rep = 0; rep < 2; ++rep) {
      for (const char* c : {"passive", "skyhook_onoff"}) {
        RunRecord r;
        r.controller = c;
        r.scenario = kSeatRigScenario;
        r.repetition = rep;
        const double v = std::string(c) == "passive" ? 1.0 : 1.0 + change_pct / 100.0;
        r.metrics = {{"seat_a_w_m_per_s2", v}, {"seat_vdv_m_per_s1_75", v}, {"stroke_rms_m", 1e-3 * v}};
        out.push_back(r);
      }
    }
    return out;
  };
  const auto at = [&](double change_pct) { return ScoreSeatRig(records(change_pct), kSeatRigScenario).front(); };
  CHECK(at(rig + 4.99).meets_rig);
  CHECK_FALSE(at(rig + 5.01).meets_rig);
  CHECK(at(rig - 4.99).meets_rig);
  CHECK_FALSE(at(rig - 5.01).meets_rig);
  CHECK(at(sim + 4.99).meets_sim);
  CHECK_FALSE(at(sim + 5.01).meets_sim);
  CHECK_FALSE(at(sim + 4.99).meets_rig);
  // the stroke is compared in mm
  CHECK_THAT(ScoreSeatRig(records(-10.0), kSeatRigScenario)[2].passive, Catch::Matchers::WithinRel(1.0, 1e-12));
  const std::string text = SeatRigSection(ScoreSeatRig(records(-5.0), kSeatRigScenario), "test");
  CHECK_THAT(text, Contains("FW-RMS (Wk-weighted a_w, m/s²): REPRODUCED (simulation): ours -5.0 %"));
  const std::string both = SeatRigSection(ScoreSeatRig(records(-40.0), kSeatRigScenario), "test");
  CHECK_THAT(both, Contains("FW-RMS (Wk-weighted a_w, m/s²): NOT REPRODUCED: ours -40.0 %"));
  CHECK_THROWS_WITH(ScoreSeatRig({}, kSeatRigScenario), Contains("no completed run of passive"));
}
