// Matrix runs: determinism, seeds, reductions against passive and the tables.
#include <catch2/catch.hpp>

#include "bench/studies/matrix.hpp"
#include "bench/report/tables.hpp"

using namespace seatbench::bench;
using Catch::Matchers::Contains;

namespace {

Config ShortMatrixConfig(std::uint64_t seed) {
  Config c;
  c.spec.sim.duration_s = 4.0;
  c.seed = seed;
  return c;
}

MatrixSpec Small() {
  MatrixSpec m = DefaultMatrix();
  m.controllers = {"passive", "backstepping_smc"};
  m.scenarios = {"paper_road"};
  return m;
}

}  // namespace

TEST_CASE("the same seed gives bitwise-identical metrics, another seed differs", "[matrix][determinism]") {
  const auto a = RunMatrix(ShortMatrixConfig(11), Small());
  const auto b = RunMatrix(ShortMatrixConfig(11), Small());
  const auto c = RunMatrix(ShortMatrixConfig(12), Small());
  REQUIRE(a.size() == 2);
  REQUIRE(b.size() == 2);
  for (std::size_t i = 0; i < a.size(); ++i) {
    CHECK(a[i].metrics == b[i].metrics);
    CHECK(a[i].seed == b[i].seed);
    CHECK(a[i].metrics.at("seat_accel_rms_m_per_s2") != c[i].metrics.at("seat_accel_rms_m_per_s2"));
  }
}

TEST_CASE("all controllers of a matrix see the same road", "[matrix]") {
  MatrixSpec m = Small();
  m.keep_series = true;
  const auto runs = RunMatrix(ShortMatrixConfig(3), m);
  REQUIRE(runs.size() == 2);
  CHECK(runs[0].seed == runs[1].seed);
  CHECK(runs[0].series.road_m == runs[1].series.road_m);
}

TEST_CASE("passive is added as the reference and has zero reduction", "[matrix]") {
  MatrixSpec m = Small();
  m.controllers = {"smc"};
  const auto runs = RunMatrix(ShortMatrixConfig(3), m);
  REQUIRE(runs.size() == 2);
  CHECK(runs[0].controller == "passive");
  CHECK(runs[0].metrics.at("seat_vel_rms_m_per_s_reduction_pct") == 0.0);
  const double expected = 100.0 *
                          (runs[0].metrics.at("seat_vel_rms_m_per_s") - runs[1].metrics.at("seat_vel_rms_m_per_s")) /
                          runs[0].metrics.at("seat_vel_rms_m_per_s");
  CHECK_THAT(runs[1].metrics.at("seat_vel_rms_m_per_s_reduction_pct"), Catch::Matchers::WithinRel(expected, 1e-12));
}

TEST_CASE("unknown names fail before anything runs", "[matrix][bad-input]") {
  MatrixSpec m = Small();
  m.controllers = {"passive", "lqr_magic"};
  CHECK_THROWS_WITH(RunMatrix(ShortMatrixConfig(1), m), Contains("lqr_magic") && Contains("smc"));
  m = Small();
  m.scenarios = {"moon_road"};
  CHECK_THROWS_WITH(RunMatrix(ShortMatrixConfig(1), m), Contains("moon_road") && Contains("paper_road"));
}

TEST_CASE("tables and the paper comparison have every controller and a ranking verdict", "[matrix][report]") {
  MatrixSpec m = DefaultMatrix();
  m.scenarios = {"paper_road"};
  const auto runs = RunMatrix(ShortMatrixConfig(5), m);
  const std::string tables = PaperTables(runs);
  for (const char* c : {"passive", "smc", "fuzzy_smc", "skyhook_backstepping", "backstepping_smc"}) {
    CHECK_THAT(tables, Contains(std::string("| ") + c + " |"));
  }
  CHECK_THAT(tables, Contains("Table 3") && Contains("Table 4") && Contains("Table 5"));
  const std::string rep = ReproduceTables(runs, "paper_road");
  CHECK_THAT(rep, Contains("0.1642"));  // the paper's passive velocity RMS beside ours
  CHECK_THAT(rep, Contains("Ranking") && (Contains("holds") || Contains("does not hold")));
}

TEST_CASE("the time left after --resume counts only this process's runs", "[matrix][resume]") {
  // 10 of 20 runs kept from the interrupted job; this process finished the 11th in 2 s
  seatbench::bench::RemainingTime left;
  CHECK_FALSE(left(11, 20, 2.0).has_value());  // one run of this process: no estimate yet
  CHECK(left(12, 20, 4.0) == 8 * 2.0);
  // a fresh job: every run is this process's
  seatbench::bench::RemainingTime fresh;
  CHECK_FALSE(fresh(1, 4, 3.0).has_value());
  CHECK(fresh(2, 4, 4.0) == 4.0);
}

TEST_CASE("the time left is estimated only from 2 runs and 5 % of them or 5 s of wall time", "[matrix][progress]") {
  // 1 000 runs in bursts of 32 (a batch per thread): the first burst after 1 s gives no estimate
  seatbench::bench::RemainingTime left;
  for (std::size_t done = 1; done <= 32; ++done) CHECK_FALSE(left(done, 1000, 1.0).has_value());
  CHECK_FALSE(left(49, 1000, 2.0).has_value());   // 4.9 % in 2 s
  CHECK(left(50, 1000, 2.0) == 2.0 / 50 * 950);   // 5 %
  // a job of many short runs: 5 s of wall time are enough
  seatbench::bench::RemainingTime many;
  CHECK_FALSE(many(1, 100000, 0.1).has_value());
  CHECK_FALSE(many(20, 100000, 4.9).has_value());
  CHECK(many(21, 100000, 5.0) == 5.0 / 21 * (100000 - 21));
}
