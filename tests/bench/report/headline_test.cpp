// The headline: its cells (paired reductions or frontier gains), the best mark, the ≈ flag
// with its cause, the grouping of blocks and its length; the control-cycle latency rows.
#include "bench/report/headline.hpp"

#include <catch2/catch.hpp>
#include <sstream>
#include <string>

#include "bench/studies/matrix_file.hpp"
#include "io/format.hpp"

using namespace seatbench::bench;
using Catch::Matchers::Contains;
using Catch::Matchers::WithinAbs;

namespace {

RunRecord Run(const std::string& controller, const std::string& scenario, int repetition, int block,
              Metrics metrics) {
  RunRecord r;
  r.controller = controller;
  r.scenario = scenario;
  r.repetition = repetition;
  r.block = block;
  r.metrics = std::move(metrics);
  return r;
}

// a law `gain` % below passive's a_w on each road, ± `spread` alternately
void AddLaw(std::vector<RunRecord>& records, const std::string& law, const std::string& scenario, int block,
            double gain, double spread, double force_rms_n, double voltage_v) {
  for (int rep = 0; rep < 4; ++rep) {
    const double reduction = gain + (rep % 2 == 0 ? spread : -spread);
    const double passive_a_w = 1.0 + 0.1 * rep;
    if (law == "smc") {  // passive once per road
      records.push_back(Run("passive", scenario, rep, block,
                            {{"seat_a_w_m_per_s2", passive_a_w}, {"seat_a_w_m_per_s2_reduction_pct", 0.0},
                             {"damper_force_rms_n", force_rms_n}, {"stroke_rms_m", 2e-4},
                             {"voltage_mean_v", 0.0}}));
    }
    records.push_back(Run(law, scenario, rep, block,
                          {{"seat_a_w_m_per_s2", passive_a_w * (1.0 - reduction / 100.0)},
                           {"seat_a_w_m_per_s2_reduction_pct", reduction},
                           {"damper_force_rms_n", force_rms_n},
                           {"stroke_rms_m", 2e-4},
                           {"voltage_mean_v", voltage_v}}));
  }
}

std::size_t Lines(const std::string& text) {
  return static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n'));
}

const HeadlineCell& CellOf(const HeadlineGroup& g, const std::string& law, std::size_t column) {
  for (const HeadlineRow& row : g.rows) {
    if (row.controller == law) return row.cells.at(column);
  }
  FAIL("no row " << law);
  throw;
}

}  // namespace

TEST_CASE("headline cells: paired reduction, best mark, ≈ with its cause", "[headline]") {
  std::vector<RunRecord> records;
  // road_a: the damper moves (force RMS 300 N against f_y(0) = 134.8 N)
  AddLaw(records, "smc", "road_a", 0, 5.0, 0.5, 300.0, 1.0);        // clearly better
  AddLaw(records, "groundhook", "road_a", 0, 0.5, 4.0, 300.0, 1.0);  // within the spread
  AddLaw(records, "add", "road_a", 0, 0.2, 3.0, 300.0, 0.01);        // commands nothing
  // road_b: locked (force RMS 30 N)
  AddLaw(records, "smc", "road_b", 0, 0.1, 0.5, 30.0, 1.0);
  AddLaw(records, "groundhook", "road_b", 0, -0.1, 0.5, 30.0, 1.0);
  AddLaw(records, "add", "road_b", 0, 0.0, 0.5, 30.0, 1.0);
  const Config config;
  const auto groups = ComputeHeadline(records, config, {{"paper", "", 134.8, ""}});
  REQUIRE(groups.size() == 1);
  const HeadlineGroup& g = groups[0];
  REQUIRE(g.columns.size() == 2);
  CHECK(g.columns[0].label == "road_a");
  CHECK(g.columns[0].roads == 4);
  CHECK(g.columns[0].locked.empty());
  CHECK_THAT(g.columns[1].locked, Contains("damper force RMS 30 N"));
  // smc is ranked first, its mean reduction is the mean of the per-road ones
  REQUIRE(g.rows.size() == 3);
  CHECK(g.rows[0].controller == "smc");
  const HeadlineCell& smc = CellOf(g, "smc", 0);
  CHECK_THAT(smc.figure.mean, WithinAbs(5.0, 1e-12));
  CHECK(smc.best);
  CHECK_FALSE(smc.indistinguishable);
  CHECK(HeadlineCellText(smc).starts_with("[+5.0±"));
  CHECK(CellOf(g, "groundhook", 0).indistinguishable);
  CHECK_FALSE(CellOf(g, "groundhook", 0).best);
  CHECK(HeadlineCellText(CellOf(g, "groundhook", 0)).starts_with("≈+0.5±"));

  const std::string text = HeadlineText(groups);
  INFO(text);
  CHECK_THAT(text, Contains("road_b (stroke RMS 0.20 mm, damper force RMS 30 N): 0 V passive's damper force is "
                            "under half the 0 V yield force 135 N, the damper is locked: no voltage makes it softer"));
  CHECK_THAT(text, Contains("≈ add on road_a: mean command below"));
  CHECK_THAT(text, Contains("≈ 1 cell: within the spread over 4 roads"));
  // legend, blank, caption, header, passive a_w, three laws, three notes
  CHECK(Lines(text) == 11);
  CHECK_THAT(HeadlineMarkdown(groups), Contains("| smc | [+5.0±") && Contains("## Headline"));
}

TEST_CASE("headline: blocks with the same parameters share a group, a frontier column shows the gain over the "
          "passive seat with its block mean",
          "[headline]") {
  std::vector<RunRecord> records;
  AddLaw(records, "smc", "road_a", 0, 5.0, 0.5, 300.0, 1.0);
  RunRecord hil = Run("passive", "sine", 0, 1, {{"seat_a_w_m_per_s2", 1.0}, {"damper_force_rms_n", 300.0}});
  hil.layer = seatbench::controllers::ActuationLayer::kHil;
  records.push_back(hil);
  hil.controller = "smc";
  hil.metrics["seat_a_w_m_per_s2_reduction_pct"] = -3.0;
  records.push_back(hil);
  // block 2 with a frontier: passive at 0, 1 and 2 V and one law
  for (int rep = 0; rep < 3; ++rep) {
    const double d = 0.01 * rep;
    for (const auto& [label, a_w, stroke] : {std::tuple<std::string, double, double>{"passive", 0.9 + d, 5e-3},
                                             {"passive@1V", 1.0 + d, 3e-3},
                                             {"passive@2V", 1.2 + d, 1e-3},
                                             {"smc", 0.95 + d, 2e-3}}) {
      records.push_back(Run(label, "em1", rep, 2,
                            {{"seat_a_w_m_per_s2", a_w}, {"stroke_rms_m", stroke}, {"damper_force_rms_n", 300.0},
                             {"voltage_mean_v", 1.0}}));
    }
  }
  const Config config;
  const std::vector<HeadlineBlock> blocks{
      {"paper", "", 134.8, "default"}, {"paper_hil", "", 134.8, "default"}, {"seat", "preset seat", 60.0, "seat"}};
  const auto groups = ComputeHeadline(records, config, blocks);
  REQUIRE(groups.size() == 2);
  CHECK(groups[0].title == "paper, paper_hil — layers mr, hil");
  REQUIRE(groups[0].columns.size() == 2);
  CHECK(groups[0].columns[1].label == "sine/hil");
  // one road: no interval; the only law of its column: not marked best
  CHECK(HeadlineCellText(CellOf(groups[0], "smc", 1)) == "-3.0");
  const HeadlineGroup& seat = groups[1];
  CHECK(seat.title == "seat (preset seat) — layer mr");
  REQUIRE(seat.columns.size() == 2);  // em1 and the block mean
  CHECK(seat.columns[0].frontier);
  CHECK(seat.columns[0].best_passive == "passive");
  CHECK(seat.columns[0].seat == "passive");  // 0 V has the least a_w on the one input
  CHECK(seat.columns[1].block_mean);
  const std::vector<Frontier> frontiers = ComputeFrontiers(records);
  REQUIRE(frontiers.size() == 1);
  // the cell is the a_w reduction against the passive seat (0 V here: smc at 0.95 + d against
  // 0.90 + d), not the frontier gain (at 2 mm the frontier from (1 mm, 1.2) to (3 mm, 1.0) is at
  // 1.1 + d: +13.5 %), and the two disagree in sign
  double expected = 0.0;
  for (int rep = 0; rep < 3; ++rep) expected += 100.0 * -0.05 / (0.9 + 0.01 * rep) / 3.0;
  CHECK_THAT(CellOf(seat, "smc", 0).figure.mean, WithinAbs(expected, 1e-9));
  CHECK_THAT(frontiers[0].controllers[0].frontier_gain_pct.mean, WithinAbs(100.0 * 0.15 / 1.11, 0.02));
  // one input: the block mean is that input's figure
  CHECK_THAT(CellOf(seat, "smc", 1).figure.mean, WithinAbs(expected, 1e-9));
  CHECK(seat.rows.front().score == CellOf(seat, "smc", 0).figure.mean);  // the block mean is not scored twice
  const std::string text = HeadlineText(groups);
  INFO(text);
  CHECK_THAT(text, Contains("per-input best passive a_w m/s²") && Contains("0.910 0V"));
  CHECK_THAT(text, Contains("passive seat a_w m/s² (one setting)") && Contains("0V for all"));
  CHECK_THAT(text, Contains("change sign between references") && Contains("smc on em1"));
}

TEST_CASE("headline: a law run at its own and at tuned gains shows once, tuned, its own block mean in a note, "
          "impacts above the passive seat's named",
          "[headline][tune]") {
  std::vector<RunRecord> records;
  for (int rep = 0; rep < 3; ++rep) {
    const double d = 0.01 * rep;
    for (const auto& [label, a_w] : {std::pair<std::string, double>{"passive", 1.0 + d},
                                     {"passive@1V", 1.1 + d},
                                     {"smc", 0.98 + d},
                                     {"smc@tuned", 0.90 + d},
                                     {"add", 0.95 + d}}) {
      // add hits the end stops (3 a run), the others not
      records.push_back(Run(label, "em1", rep, 0,
                            {{"seat_a_w_m_per_s2", a_w}, {"stroke_rms_m", 2e-3}, {"damper_force_rms_n", 300.0},
                             {"voltage_mean_v", 1.0}, {"end_stop_impact_count", label == "add" ? 3.0 : 0.0}}));
    }
  }
  const auto groups = ComputeHeadline(records, Config{}, {{"seat", "preset seat", 60.0, "seat"}});
  REQUIRE(groups.size() == 1);
  const HeadlineGroup& g = groups[0];
  std::vector<std::string> rows;
  for (const HeadlineRow& r : g.rows) rows.push_back(r.controller);
  // add has no tuned twin and stays; smc is shown by smc@tuned alone, ranked first
  CHECK(rows == std::vector<std::string>{"smc@tuned", "add"});
  double own = 0.0;  // smc's own gains against the passive seat (0 V): 0.98 + d against 1.0 + d
  for (int rep = 0; rep < 3; ++rep) own += 100.0 * 0.02 / (1.0 + 0.01 * rep) / 3.0;
  const std::string note = "smc " + seatbench::io::FormatWith("%+.1f", own) + " (tuned +";
  INFO(HeadlineText(groups));
  CHECK_THAT(g.notes.back(), Contains("@tuned: gains tuned for this block") && Contains("block mean: " + note));
  // the stops the passive seat stays off, named with the law that hits them
  CHECK_THAT(HeadlineText(groups), Contains("end-stop impacts per run, laws at least 0.5 above the passive seat") &&
                                       Contains("em1 (passive seat 0.0): add 3.0."));
}

TEST_CASE("the default matrix's headline fits in 45 lines and names its three references", "[headline]") {
  // the default matrix's shape, every run present, without running it: the headline's
  // length depends on the groups, columns, laws and notes only
  Config config;
  const MatrixDefinition m = DefaultMatrixDefinition(config);
  std::vector<RunRecord> records;
  for (std::size_t b = 0; b < m.blocks.size(); ++b) {
    const MatrixSpec& spec = m.blocks[b];
    std::vector<std::string> controllers = spec.controllers;
    for (const auto& label : FrontierLabels(spec.frontier_points, 2.0)) controllers.push_back(label);
    for (const auto& s : spec.scenarios) {
      for (int rep = 0; rep < spec.repetitions; ++rep) {
        for (const auto& c : controllers) {
          for (const auto layer : spec.layers) {
            RunRecord r = Run(c, s, rep, static_cast<int>(b),
                              {{"seat_a_w_m_per_s2", 1.0 + 0.01 * rep}, {"stroke_rms_m", 1e-3},
                               {"damper_force_rms_n", 20.0}, {"voltage_mean_v", 1.0},
                               {"seat_a_w_m_per_s2_reduction_pct", 0.1 * rep}});
            r.layer = layer;
            records.push_back(r);
          }
        }
      }
    }
  }
  const std::string text = HeadlineText(ComputeHeadline(records, config, HeadlineBlocks(config, m)));
  INFO(text);
  CHECK(Lines(text) <= 45);
  CHECK_THAT(text, Contains("paper, paper_hil — layers mr, hil") && Contains("seat (preset seat) — layer mr"));
  CHECK_THAT(text, Contains("0 V passive a_w") && Contains("passive seat a_w m/s² (one setting)") &&
                       Contains("per-input best passive a_w") && Contains("block mean"));
}

TEST_CASE("control-cycle latency per controller: median p50, worst p99 and maximum", "[headline]") {
  std::vector<RunRecord> records;
  for (int i = 0; i < 3; ++i) {
    RunRecord r = Run("smc", "road_a", i, 0, {});
    r.timing.control_cycle = {1e-7, 1e-7 * (i + 1), 1e-6 * (i + 1), 1e-5 * (i + 1)};
    records.push_back(r);
  }
  const auto rows = ControlCycleLatency(records, 25e-6);
  REQUIRE(rows.size() == 1);
  CHECK(rows[0].runs == 3);
  CHECK_THAT(rows[0].p50_us, WithinAbs(0.2, 1e-9));
  CHECK_THAT(rows[0].p99_us, WithinAbs(3.0, 1e-9));
  CHECK_THAT(rows[0].max_us, WithinAbs(30.0, 1e-9));
  // the headline gives the cycles' cost, no verdict on deadlines a simulated run cannot miss
  CHECK_THAT(LatencyHeadline(rows, 1e-3), Contains("p50 ≤ 0.20 µs (smc), p99 ≤ 3.00 µs (smc)") &&
                                              Contains("1000 µs control period") && !Contains("max") && !Contains("overran"));
  // the runs whose max exceeds a 25 µs period (the third, 30 µs) are a host stall, counted
  CHECK(rows[0].stalled_runs == 1);
  CHECK_THAT(LatencyMarkdown(rows, 25e-6), Contains("| smc | 3 | 0.200 | 3.000 | 30.0 | 1.2000 | 1 |") &&
                                               Contains("a stall of the host"));
}
