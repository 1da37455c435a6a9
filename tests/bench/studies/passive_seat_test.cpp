// The block's passive seat (docs/model.md §12.6) on synthetic records: one voltage for every
// input, the least block-mean a_w ratio among the settings without end-stop impacts, the fewest
// impacts when every setting hits the stops, ties to the lower voltage, one input; and each
// law's figures against the three references.
#include "bench/studies/passive_seat.hpp"

#include <catch2/catch.hpp>
#include <map>
#include <string>
#include <vector>

using namespace seatbench::bench;
using Catch::Matchers::WithinAbs;

namespace {

// passive at 0, 1 and 2 V and one law on `inputs`, over `roads` roads; a_w of (setting, input)
// from `a_w` (a road adds 1 % of it), impacts per run from `impacts` (absent: 0)
std::vector<RunRecord> Block(const std::vector<std::string>& inputs, int roads,
                             const std::map<std::pair<std::string, std::string>, double>& a_w,
                             const std::map<std::pair<std::string, std::string>, double>& impacts = {}) {
  std::vector<RunRecord> out;
  for (const std::string& in : inputs) {
    for (int rep = 0; rep < roads; ++rep) {
      for (const std::string c : {"passive", "passive@1V", "passive@2V", "law"}) {
        RunRecord r;
        r.controller = c;
        r.scenario = in;
        r.repetition = rep;
        r.block = 1;
        const double base = a_w.at({c, in});
        const auto hit = impacts.find({c, in});
        r.metrics = {{"seat_a_w_m_per_s2", base * (1.0 + 0.01 * rep)},
                     {"stroke_rms_m", c == "passive" ? 4e-3 : c == "passive@1V" ? 3e-3 : c == "passive@2V" ? 2e-3 : 2.5e-3},
                     {"end_stop_impact_count", hit == impacts.end() ? 0.0 : hit->second}};
        out.push_back(r);
      }
    }
  }
  return out;
}

PassiveSeat SeatOf(const std::vector<RunRecord>& records) {
  const auto seats = ComputePassiveSeats(records, ComputeFrontiers(records));
  REQUIRE(seats.size() == 1);
  return seats.front();
}

}  // namespace

TEST_CASE("the passive seat is one voltage for every input, the least block-mean a_w ratio", "[passive-seat]") {
  // 1 V is best on average, though 2 V is best on b: one seat meets both roads
  const auto records = Block({"a", "b"}, 3,
                             {{{"passive", "a"}, 1.0}, {{"passive@1V", "a"}, 0.8}, {{"passive@2V", "a"}, 1.1},
                              {{"law", "a"}, 0.72}, {{"passive", "b"}, 1.0}, {{"passive@1V", "b"}, 0.9},
                              {{"passive@2V", "b"}, 0.85}, {{"law", "b"}, 0.9}});
  const PassiveSeat seat = SeatOf(records);
  CHECK(seat.block == 1);
  CHECK(seat.inputs == std::vector<std::string>{"a", "b"});
  CHECK(seat.setting == "passive@1V");
  CHECK(seat.voltage_v == 1.0);
  REQUIRE(seat.candidates.size() == 3);
  CHECK_THAT(seat.candidates[1].mean_ratio, WithinAbs(0.85, 1e-12));
  CHECK_THAT(seat.candidates[2].mean_ratio, WithinAbs(0.975, 1e-12));
  // the law against each reference on a: 10 % below the seat, 28 % below 0 V
  REQUIRE(seat.laws.size() == 1);
  const LawReferences& law = seat.laws[0];
  CHECK_THAT(law.inputs[0].vs_seat_pct.mean, WithinAbs(10.0, 1e-9));
  CHECK_THAT(law.inputs[0].vs_zero_v_pct.mean, WithinAbs(28.0, 1e-9));
  CHECK(law.inputs[0].vs_seat_pct.distinguishable);  // the same on every road: no spread
  // on b it ties the seat: 0 %; the block mean is the mean of the inputs
  CHECK_THAT(law.inputs[1].vs_seat_pct.mean, WithinAbs(0.0, 1e-9));
  CHECK_THAT(law.block_mean.vs_seat_pct.mean, WithinAbs(5.0, 1e-9));
  // the per-input oracle: 2 V on b
  CHECK(seat.frontier_best[1] == "passive@2V");
}

TEST_CASE("a setting that hits the end stops on any input is not the seat, and if all do, the fewest impacts",
          "[passive-seat]") {
  const std::map<std::pair<std::string, std::string>, double> a_w{
      {{"passive", "a"}, 1.0}, {{"passive@1V", "a"}, 0.8}, {{"passive@2V", "a"}, 0.9}, {{"law", "a"}, 0.8},
      {{"passive", "b"}, 1.0}, {{"passive@1V", "b"}, 0.8}, {{"passive@2V", "b"}, 0.9}, {{"law", "b"}, 0.8}};
  // 1 V would be best, but hits the stops on b
  CHECK(SeatOf(Block({"a", "b"}, 2, a_w, {{{"passive@1V", "b"}, 0.5}})).setting == "passive@2V");
  // every setting hits them: the fewest impacts over the inputs wins, whatever its a_w
  const PassiveSeat all = SeatOf(Block({"a", "b"}, 2, a_w,
                                       {{{"passive", "a"}, 0.2}, {{"passive@1V", "b"}, 2.0}, {{"passive@2V", "a"}, 1.0}}));
  CHECK(all.setting == "passive");
  CHECK_FALSE(all.candidates[0].impact_free);
}

TEST_CASE("ties go to the lower voltage, and one input is its own block mean", "[passive-seat]") {
  const PassiveSeat seat = SeatOf(Block({"only"}, 1,
                                        {{{"passive", "only"}, 1.0}, {{"passive@1V", "only"}, 0.9},
                                         {{"passive@2V", "only"}, 0.9}, {{"law", "only"}, 0.99}}));
  CHECK(seat.setting == "passive@1V");
  const LawReferences& law = seat.laws[0];
  CHECK_THAT(law.inputs[0].vs_seat_pct.mean, WithinAbs(-10.0, 1e-9));
  CHECK_THAT(law.block_mean.vs_seat_pct.mean, WithinAbs(-10.0, 1e-9));
  // one road: no interval, so nothing is distinguishable and nothing changes sign
  CHECK_FALSE(std::isfinite(law.block_mean.vs_seat_pct.half_width));
  CHECK_FALSE(law.block_mean.vs_seat_pct.distinguishable);
  CHECK(seat.sign_changes.empty());
}

TEST_CASE("references that disagree in sign are listed, unless one figure is under half a percent",
          "[passive-seat]") {
  // 0 V hits the stops on b, so the seat is 1 V, firmer than 0 V everywhere
  const PassiveSeat seat = SeatOf(Block({"a", "b"}, 3,
                                        {{{"passive", "a"}, 1.0}, {{"passive@1V", "a"}, 1.2}, {{"passive@2V", "a"}, 1.3},
                                         {{"law", "a"}, 1.08}, {{"passive", "b"}, 1.0}, {{"passive@1V", "b"}, 1.2},
                                         {{"passive@2V", "b"}, 1.3}, {{"law", "b"}, 1.1976}},
                                        {{{"passive", "b"}, 1.0}}));
  REQUIRE(seat.setting == "passive@1V");
  const LawReferences& law = seat.laws[0];
  // on a: 10 % better than the seat, 8 % worse than 0 V, both with no spread
  CHECK_THAT(law.inputs[0].vs_seat_pct.mean, WithinAbs(10.0, 1e-9));
  CHECK_THAT(law.inputs[0].vs_zero_v_pct.mean, WithinAbs(-8.0, 1e-9));
  // on b: 0.2 % better than the seat (tight, but no story), 19.8 % worse than 0 V
  CHECK_THAT(law.inputs[1].vs_seat_pct.mean, WithinAbs(0.2, 1e-9));
  CHECK(law.inputs[1].vs_seat_pct.distinguishable);
  CHECK(seat.sign_changes == std::vector<std::string>{"law on a: -8.0 % vs 0 V passive, +10.0 % vs the passive seat"});
}

TEST_CASE("the block mean combines the inputs' intervals", "[passive-seat]") {
  PairedFigure a{2.0, 1.0, 5, true}, b{4.0, 2.0, 3, true};
  const PairedFigure m = BlockMean({a, b});
  CHECK_THAT(m.mean, WithinAbs(3.0, 1e-12));
  CHECK_THAT(m.half_width, WithinAbs(std::sqrt(5.0) / 2.0, 1e-12));
  CHECK(m.n == 3);
  CHECK(m.distinguishable);
}
