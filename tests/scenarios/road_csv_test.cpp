#include <unistd.h>

#include <catch2/catch.hpp>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

#include "scenarios/road.hpp"

namespace seatbench::scenarios {
namespace {

using Catch::Matchers::Contains;
using Catch::Matchers::WithinAbs;

// a CSV file in the temporary directory, removed when the test ends
class TempCsv {
 public:
  TempCsv(const std::string& name, const std::string& text)
      : path_(std::filesystem::temp_directory_path() /
              ("seatbench_scenarios_" + std::to_string(::getpid()) + "_" + name + ".csv")) {
    std::ofstream(path_) << text;
  }
  ~TempCsv() { std::filesystem::remove(path_); }
  TempCsv(const TempCsv&) = delete;
  TempCsv& operator=(const TempCsv&) = delete;
  std::string path() const { return path_.string(); }

 private:
  std::filesystem::path path_;
};

TEST_CASE("Road CSV with time_s round-trips a generated profile", "[scenarios][csv]") {
  const RoadProfile original = GenerateSineRoad(SineRoadParams{}, 2.0, 1e-3);
  std::string text = "# HIL sine\ntime_s,z0_m\n";
  char line[64];
  for (std::size_t k = 0; k < original.z0_m.size(); ++k) {
    std::snprintf(line, sizeof line, "%.17g,%.17g\n", static_cast<double>(k) * 1e-3,
                  original.z0_m[k]);
    text += line;
  }
  const TempCsv file("round_trip", text);
  // same step: identical to rounding
  const RoadProfile same = ReadRoadCsv(file.path(), 1e-3, std::nullopt);
  REQUIRE(same.z0_m.size() == original.z0_m.size());
  for (std::size_t k = 0; k < same.z0_m.size(); ++k) {
    REQUIRE_THAT(same.z0_m[k], WithinAbs(original.z0_m[k], 1e-15));
  }
  // resampled onto the plant step: linear interpolation between the file's rows
  const RoadProfile fine = ReadRoadCsv(file.path(), 1e-4, std::nullopt);
  CHECK(fine.z0_m.size() == 20'001);
  CHECK_THAT(fine.DurationS(), WithinAbs(2.0, 1e-12));
  for (std::size_t k = 0; k < fine.z0_m.size(); k += 7) {
    REQUIRE_THAT(fine.z0_m[k], WithinAbs(original.At(static_cast<double>(k) * 1e-4), 1e-12));
  }
}

TEST_CASE("Road CSV with distance_m uses the speed and ignores extra columns", "[scenarios][csv]") {
  const TempCsv file("distance",
                     "distance_m, note ,z0_m\r\n10,a,0.0\r\n\r\n12,b,0.02\r\n14,c,0.0\r\n");
  const RoadProfile road = ReadRoadCsv(file.path(), 0.05, 10.0);
  // shifted to x = 10 m → t = 0, 4 m at 10 m/s = 0.4 s
  REQUIRE(road.z0_m.size() == 9);
  CHECK_THAT(road.z0_m[0], WithinAbs(0.0, 1e-15));
  CHECK_THAT(road.z0_m[2], WithinAbs(0.01, 1e-15));
  CHECK_THAT(road.z0_m[4], WithinAbs(0.02, 1e-15));
  CHECK_THAT(road.z0_m[8], WithinAbs(0.0, 1e-15));
  CHECK_THROWS_WITH(ReadRoadCsv(file.path(), 0.05, std::nullopt),
                    Contains("distance_m") && Contains("speed_m_per_s"));
  CHECK_THROWS_WITH(ReadRoadCsv(file.path(), 0.05, -3.0), Contains("speed_m_per_s = -3"));
}

TEST_CASE("Road CSV errors name the file and line and column", "[scenarios][csv]") {
  SECTION("missing file") {
    CHECK_THROWS_AS(ReadRoadCsv("/nonexistent/road.csv", 1e-3, std::nullopt), std::invalid_argument);
    CHECK_THROWS_WITH(ReadRoadCsv("/nonexistent/road.csv", 1e-3, std::nullopt),
                      Contains("/nonexistent/road.csv"));
  }
  SECTION("non-numeric value") {
    const TempCsv file("bad_value", "time_s,z0_m\n0,0\n0.1,0.01\n0.2,abc\n0.3,0\n");
    CHECK_THROWS_AS(ReadRoadCsv(file.path(), 1e-3, std::nullopt), std::invalid_argument);
    CHECK_THROWS_WITH(
        ReadRoadCsv(file.path(), 1e-3, std::nullopt),
        Contains(file.path()) && Contains("line 4") && Contains("'z0_m'") && Contains("'abc'"));
  }
  SECTION("trailing garbage and non-finite values") {
    const TempCsv garbage("garbage", "time_s,z0_m\n0,0\n0.1x,0.01\n");
    CHECK_THROWS_WITH(ReadRoadCsv(garbage.path(), 1e-3, std::nullopt),
                      Contains("line 3") && Contains("'time_s'"));
    const TempCsv nan("nan", "time_s,z0_m\n0,0\n0.1,nan\n");
    CHECK_THROWS_WITH(ReadRoadCsv(nan.path(), 1e-3, std::nullopt), Contains("line 3"));
  }
  SECTION("short row") {
    const TempCsv file("short_row", "time_s,z0_m\n0,0\n0.1\n");
    CHECK_THROWS_WITH(ReadRoadCsv(file.path(), 1e-3, std::nullopt), Contains("line 3"));
  }
  SECTION("missing column") {
    const TempCsv no_z("no_z", "time_s,z_m\n0,0\n0.1,0.01\n");
    CHECK_THROWS_AS(ReadRoadCsv(no_z.path(), 1e-3, std::nullopt), std::invalid_argument);
    CHECK_THROWS_WITH(ReadRoadCsv(no_z.path(), 1e-3, std::nullopt),
                      Contains(no_z.path()) && Contains("'z0_m'"));
    const TempCsv no_time("no_time", "t,z0_m\n0,0\n0.1,0.01\n");
    CHECK_THROWS_WITH(ReadRoadCsv(no_time.path(), 1e-3, std::nullopt),
                      Contains("'time_s'") && Contains("'distance_m'"));
  }
  SECTION("non-increasing time") {
    const TempCsv file("non_monotone", "time_s,z0_m\n0,0\n0.2,0.01\n0.2,0.02\n0.3,0\n");
    CHECK_THROWS_WITH(ReadRoadCsv(file.path(), 1e-3, std::nullopt),
                      Contains("line 4") && Contains("does not increase") && Contains("line 3"));
  }
  SECTION("too few rows and bad step") {
    const TempCsv file("one_row", "time_s,z0_m\n0,0\n");
    CHECK_THROWS_WITH(ReadRoadCsv(file.path(), 1e-3, std::nullopt), Contains("two data rows"));
    CHECK_THROWS_WITH(ReadRoadCsv(file.path(), 0.0, std::nullopt), Contains("dt_s = 0"));
    const TempCsv empty("empty", "# nothing\n\n");
    CHECK_THROWS_WITH(ReadRoadCsv(empty.path(), 1e-3, std::nullopt), Contains("no header"));
  }
}

TEST_CASE("Road CSV from a stream, and a profile beyond 1e8 samples is refused", "[scenarios][csv]") {
  std::istringstream ok("time_s,z0_m\n0,0\n0.002,0.002\n");
  const RoadProfile road = ReadRoadCsv(ok, "mem.csv", 1e-3, std::nullopt);
  REQUIRE(road.z0_m.size() == 3);
  CHECK_THAT(road.z0_m[1], WithinAbs(0.001, 1e-15));
  // 1e10 samples would exhaust memory; 1e303 does not fit a size_t
  for (const char* end : {"1e7", "1e300"}) {
    std::istringstream in(std::string("time_s,z0_m\n0,0\n") + end + ",0\n");
    CHECK_THROWS_WITH(ReadRoadCsv(in, "long.csv", 1e-3, std::nullopt),
                      Contains("'long.csv'") && Contains("at most 1e+08"));
  }
}

}  // namespace
}  // namespace seatbench::scenarios
