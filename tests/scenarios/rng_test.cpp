#include "scenarios/rng.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <set>
#include <string>

namespace seatbench::scenarios {
namespace {

using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;

constexpr int kSamples = 1'000'000;

TEST_CASE("SplitMix64 matches the reference sequence", "[scenarios][rng]") {
  // splitmix64 with state 0: successive outputs of the generator are SplitMix64(k * golden)
  constexpr std::uint64_t kGolden = 0x9e3779b97f4a7c15ULL;
  CHECK(SplitMix64(0) == 0xe220a8397b1dcdafULL);
  CHECK(SplitMix64(kGolden) == 0x6e789e6aa1b965f4ULL);
  CHECK(SplitMix64(2 * kGolden) == 0x06c45d188009454fULL);
}

TEST_CASE("Fnv1a64 matches the published test vectors", "[scenarios][rng]") {
  CHECK(Fnv1a64("") == 0xcbf29ce484222325ULL);
  CHECK(Fnv1a64("a") == 0xaf63dc4c8601ec8cULL);
  CHECK(Fnv1a64("foobar") == 0x85944171f73967e8ULL);
}

TEST_CASE("DeriveSeed is deterministic and separates names and repetitions", "[scenarios][rng]") {
  CHECK(DeriveSeed(42, "paper_road", 0) == DeriveSeed(42, "paper_road", 0));
  std::set<std::uint64_t> seeds;
  for (const std::string name : {"paper_road", "iso_c_harmonic", "iso_c_filtered", "hil_sine"}) {
    for (std::uint64_t repetition = 0; repetition < 16; ++repetition) {
      seeds.insert(DeriveSeed(42, name, repetition));
    }
  }
  CHECK(seeds.size() == std::size_t{4} * 16);
  CHECK(DeriveSeed(42, "paper_road", 0) != DeriveSeed(43, "paper_road", 0));
  // a name is not confused with a repetition number
  CHECK(DeriveSeed(1, "a", 0) != DeriveSeed(1, "", 0));
}

TEST_CASE("Uniform01 lies in the half-open unit interval with mean 1/2 and variance 1/12",
          "[scenarios][rng]") {
  Rng rng(12345);
  double sum = 0.0;
  double sum_sq = 0.0;
  double lowest = 1.0;
  double highest = 0.0;
  for (int k = 0; k < kSamples; ++k) {
    const double u = rng.Uniform01();
    REQUIRE(u >= 0.0);
    REQUIRE(u < 1.0);
    lowest = std::min(lowest, u);
    highest = std::max(highest, u);
    sum += u;
    sum_sq += u * u;
  }
  const double mean = sum / kSamples;
  const double variance = sum_sq / kSamples - mean * mean;
  // standard errors: mean 0.29/1000 = 2.9e-4, variance 0.075/1000 = 7.5e-5
  CHECK_THAT(mean, WithinAbs(0.5, 1.5e-3));
  CHECK_THAT(variance, WithinAbs(1.0 / 12.0, 4e-4));
  CHECK(lowest < 1e-5);
  CHECK(highest > 1.0 - 1e-5);
}

TEST_CASE("Uniform scales onto the interval from a to b", "[scenarios][rng]") {
  Rng rng(7);
  for (int k = 0; k < 10000; ++k) {
    const double u = rng.Uniform(-3.0, 5.0);
    REQUIRE(u >= -3.0);
    REQUIRE(u < 5.0);
  }
}

TEST_CASE("StandardNormal has mean 0 and variance 1 and normal tails", "[scenarios][rng]") {
  Rng rng(2024);
  double sum = 0.0;
  double sum_sq = 0.0;
  double sum_4 = 0.0;
  int beyond_2 = 0;
  for (int k = 0; k < kSamples; ++k) {
    const double x = rng.StandardNormal();
    REQUIRE(std::isfinite(x));
    sum += x;
    sum_sq += x * x;
    sum_4 += x * x * x * x;
    if (std::abs(x) > 2.0) ++beyond_2;
  }
  const double mean = sum / kSamples;
  const double variance = sum_sq / kSamples - mean * mean;
  // standard errors: mean 1e-3, variance sqrt(2)/1000 = 1.4e-3, fourth moment sqrt(96)/1000
  CHECK_THAT(mean, WithinAbs(0.0, 5e-3));
  CHECK_THAT(variance, WithinAbs(1.0, 7e-3));
  CHECK_THAT(sum_4 / kSamples, WithinAbs(3.0, 0.05));
  // P(|x| > 2) = 0.04550, standard error 2.1e-4
  CHECK_THAT(static_cast<double>(beyond_2) / kSamples, WithinAbs(0.0455, 1e-3));
}

TEST_CASE("Same seed gives the same sequence and Seed restarts it", "[scenarios][rng]") {
  Rng a(99);
  Rng b(99);
  Rng c(100);
  bool any_different = false;
  for (int k = 0; k < 1000; ++k) {
    const double x = a.StandardNormal();
    REQUIRE(x == b.StandardNormal());
    REQUIRE(a.Uniform01() == b.Uniform01());
    if (x != c.StandardNormal()) any_different = true;
  }
  CHECK(any_different);

  // an odd number of normals leaves a cached value; Seed must drop it
  Rng d(5);
  const double first = d.StandardNormal();
  d.Seed(5);
  CHECK(d.StandardNormal() == first);
  (void)d.StandardNormal();
  (void)d.StandardNormal();
  d.Seed(5);
  CHECK(d.StandardNormal() == first);
}

TEST_CASE("Uniform01 uses the top 53 bits of the engine", "[scenarios][rng]") {
  Rng rng(1);
  std::mt19937_64 engine(1);
  for (int k = 0; k < 100; ++k) {
    CHECK(rng.Uniform01() == static_cast<double>(engine() >> 11) * 0x1.0p-53);
  }
}

}  // namespace
}  // namespace seatbench::scenarios
