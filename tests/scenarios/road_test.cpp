#include "scenarios/road.hpp"

#include <catch2/catch.hpp>
#include <chrono>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <vector>

#include "scenarios/rng.hpp"

namespace seatbench::scenarios {
namespace {

using Catch::Matchers::Contains;
using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;

double MeanSquare(const std::vector<double>& x) {
  double sum = 0.0;
  for (const double v : x) sum += v * v;
  return sum / static_cast<double>(x.size());
}

// zero-crossing times (linear interpolation) of the samples in [t_begin, t_end]
std::vector<double> ZeroCrossings(const RoadProfile& road, double t_begin, double t_end) {
  std::vector<double> crossings;
  const auto first = static_cast<std::size_t>(t_begin / road.dt_s);
  const auto last = std::min(road.z0_m.size() - 1, static_cast<std::size_t>(t_end / road.dt_s));
  for (std::size_t k = first; k < last; ++k) {
    const double a = road.z0_m[k];
    const double b = road.z0_m[k + 1];
    if ((a < 0.0 && b >= 0.0) || (a >= 0.0 && b < 0.0)) {
      crossings.push_back((static_cast<double>(k) + a / (a - b)) * road.dt_s);
    }
  }
  return crossings;
}

struct LocalFrequency {
  double frequency_hz;
  double mid_s;  // middle of the first and last crossing
};

// frequency from the zero crossings in a window: half a period between neighbours
LocalFrequency MeasureFrequency(const RoadProfile& road, double t_begin, double t_end) {
  const std::vector<double> crossings = ZeroCrossings(road, t_begin, t_end);
  REQUIRE(crossings.size() >= 3);
  const double span_s = crossings.back() - crossings.front();
  return {0.5 * static_cast<double>(crossings.size() - 1) / span_s,
          0.5 * (crossings.front() + crossings.back())};
}

TEST_CASE("RoadSampleCount covers the duration including its end", "[scenarios][road]") {
  CHECK(RoadSampleCount(50.0, 1e-4) == 500'001);
  CHECK(RoadSampleCount(1.0, 1e-3) == 1'001);
  CHECK(RoadSampleCount(1.0, 0.3) == 5);  // 0, 0.3, 0.6, 0.9, 1.2
  CHECK_THROWS_WITH(RoadSampleCount(0.0, 1e-4), Contains("duration_s = 0"));
  CHECK_THROWS_WITH(RoadSampleCount(-1.0, 1e-4), Contains("duration_s = -1"));
  CHECK_THROWS_WITH(RoadSampleCount(1.0, 0.0), Contains("dt_s = 0"));
  CHECK_THROWS_WITH(RoadSampleCount(std::nan(""), 1e-4), Contains("duration_s"));
  CHECK_THROWS_WITH(RoadSampleCount(1e9, 1e-4), Contains("limit"));
}

TEST_CASE("RoadProfile::At interpolates linearly and holds the ends", "[scenarios][road]") {
  const RoadProfile road{0.5, {0.0, 1.0, 3.0}};
  CHECK(road.DurationS() == 1.0);
  CHECK(road.At(0.0) == 0.0);
  CHECK_THAT(road.At(0.25), WithinAbs(0.5, 1e-15));
  CHECK_THAT(road.At(0.75), WithinAbs(2.0, 1e-15));
  CHECK(road.At(1.0) == 3.0);
  CHECK(road.At(-1.0) == 0.0);
  CHECK(road.At(7.0) == 3.0);
  CHECK(RoadProfile{}.At(1.0) == 0.0);
}

TEST_CASE("Paper road stationary standard deviation is 9.56 mm at q = 1", "[scenarios][road]") {
  const PaperRoadParams params;
  // π · 1 · 0.1² · 3.2e-5 · 20 / 0.22 = 9.139e-5 m²
  CHECK_THAT(PaperRoadStationaryStd(params), WithinAbs(9.56e-3, 5e-6));
  PaperRoadParams half = params;
  half.intensity_q = 0.5;
  CHECK_THAT(PaperRoadStationaryStd(half),
             WithinRel(PaperRoadStationaryStd(params) / std::sqrt(2.0), 1e-12));
  // the spatial variance does not depend on speed: f0 = 0.011 v cancels v
  PaperRoadParams slow = params;
  slow.speed_m_per_s = 5.0;
  CHECK_THAT(PaperRoadStationaryStd(slow), WithinRel(PaperRoadStationaryStd(params), 1e-12));
}

TEST_CASE("Paper road variance matches pi q n0^2 G_q v / f0", "[scenarios][road]") {
  const auto q = GENERATE(1.0, 0.5);
  PaperRoadParams params;
  params.intensity_q = q;
  const double sigma_m = PaperRoadStationaryStd(params);
  // the discretisation is exact for any dt, so a coarse step gives long records cheaply:
  // 20 seeds x 1500 s. The relative standard error of the variance of an OU process with rate
  // a = 2π·0.011·20 = 1.38 1/s over T = 30 000 s is sqrt(2/(a T)) = 0.7 %; the 3 % tolerance
  // is 4.3 standard errors.
  constexpr int kSeeds = 20;
  double sum_sq = 0.0;
  std::size_t count = 0;
  for (int s = 0; s < kSeeds; ++s) {
    const RoadProfile road =
        GeneratePaperRoad(params, 1500.0, 0.01, DeriveSeed(7, "paper_road", s));
    for (const double z : road.z0_m) sum_sq += z * z;
    count += road.z0_m.size();
  }
  const double ratio = sum_sq / static_cast<double>(count) / (sigma_m * sigma_m);
  INFO("q = " << q << ", variance ratio " << ratio);
  CHECK_THAT(ratio, WithinAbs(1.0, 0.03));
}

TEST_CASE("Paper road at the plant step has the exact OU innovations", "[scenarios][road]") {
  const PaperRoadParams params;
  constexpr double kDt = 1e-4;
  const RoadProfile road = GeneratePaperRoad(params, 50.0, kDt, 11);
  REQUIRE(road.z0_m.size() == 500'001);
  CHECK(road.dt_s == kDt);
  const double a = 2.0 * std::numbers::pi * 0.011 * 20.0;
  const double decay = std::exp(-a * kDt);
  const double sigma_m = PaperRoadStationaryStd(params);
  // z[k+1] − e^{−a dt} z[k] are iid N(0, σ²(1 − e^{−2a dt})): 5e5 of them, standard error 0.2 %
  double sum_sq = 0.0;
  for (std::size_t k = 0; k + 1 < road.z0_m.size(); ++k) {
    const double innovation = road.z0_m[k + 1] - decay * road.z0_m[k];
    sum_sq += innovation * innovation;
  }
  const double expected = sigma_m * sigma_m * (1.0 - std::exp(-2.0 * a * kDt));
  CHECK_THAT(sum_sq / static_cast<double>(road.z0_m.size() - 1), WithinRel(expected, 0.01));
}

TEST_CASE("Paper road starts in the stationary distribution", "[scenarios][road]") {
  const PaperRoadParams params;
  const double sigma_m = PaperRoadStationaryStd(params);
  // z[0] over 4000 seeds: standard error of the variance sqrt(2/4000) = 2.2 %
  constexpr int kSeeds = 4000;
  double sum_sq = 0.0;
  for (int s = 0; s < kSeeds; ++s) {
    const RoadProfile road = GeneratePaperRoad(params, 0.01, 0.01, DeriveSeed(3, "start", s));
    sum_sq += road.z0_m[0] * road.z0_m[0];
  }
  CHECK_THAT(sum_sq / kSeeds / (sigma_m * sigma_m), WithinAbs(1.0, 0.1));
}

TEST_CASE("Paper road is reproducible from its seed", "[scenarios][road]") {
  const PaperRoadParams params;
  const RoadProfile a = GeneratePaperRoad(params, 2.0, 1e-4, 42);
  const RoadProfile b = GeneratePaperRoad(params, 2.0, 1e-4, 42);
  const RoadProfile c = GeneratePaperRoad(params, 2.0, 1e-4, 43);
  CHECK(a.z0_m == b.z0_m);
  CHECK(a.z0_m != c.z0_m);
}

TEST_CASE("Sine road is the HIL input 0.03 sin(4 pi t)", "[scenarios][road]") {
  const SineRoadParams params;
  const RoadProfile road = GenerateSineRoad(params, 50.0, 1e-4);
  REQUIRE(road.z0_m.size() == 500'001);
  CHECK(road.z0_m[0] == 0.0);
  CHECK_THAT(road.z0_m[1250], WithinAbs(0.03, 1e-12));  // quarter period 0.125 s
  CHECK_THAT(road.At(0.375), WithinAbs(-0.03, 1e-12));
  CHECK_THAT(road.z0_m[12345], WithinAbs(0.03 * std::sin(4.0 * std::numbers::pi * 1.2345), 1e-12));
  // RMS of A sin is A/√2 over whole periods
  CHECK_THAT(std::sqrt(MeanSquare(road.z0_m)), WithinRel(0.03 / std::sqrt(2.0), 1e-5));
  CHECK_THAT(MeasureFrequency(road, 10.0, 20.0).frequency_hz, WithinRel(2.0, 1e-6));
}

TEST_CASE("Chirp instantaneous frequency at start and middle and end", "[scenarios][road]") {
  ChirpParams params;
  constexpr double kDuration = 20.0;
  CHECK_THAT(ChirpInstantaneousFrequencyHz(params, kDuration, 0.0), WithinRel(0.5, 1e-12));
  CHECK_THAT(ChirpInstantaneousFrequencyHz(params, kDuration, kDuration), WithinRel(20.0, 1e-12));
  // logarithmic: the geometric mean at half time
  CHECK_THAT(ChirpInstantaneousFrequencyHz(params, kDuration, 10.0),
             WithinRel(std::sqrt(0.5 * 20.0), 1e-12));
  params.logarithmic = false;
  CHECK_THAT(ChirpInstantaneousFrequencyHz(params, kDuration, 0.0), WithinRel(0.5, 1e-12));
  CHECK_THAT(ChirpInstantaneousFrequencyHz(params, kDuration, 10.0), WithinRel(10.25, 1e-12));
  CHECK_THAT(ChirpInstantaneousFrequencyHz(params, kDuration, kDuration), WithinRel(20.0, 1e-12));
}

TEST_CASE("Chirp profile follows its instantaneous frequency", "[scenarios][road]") {
  const bool logarithmic = GENERATE(true, false);
  ChirpParams params;
  params.logarithmic = logarithmic;
  constexpr double kDuration = 40.0;
  const RoadProfile road = GenerateChirpRoad(params, kDuration, 1e-4);
  CHECK(road.z0_m[0] == 0.0);
  double peak = 0.0;
  for (const double z : road.z0_m) peak = std::max(peak, std::abs(z));
  CHECK_THAT(peak, WithinRel(params.amplitude_m, 1e-4));
  // local frequency from zero crossings in windows near start, middle and end, compared with
  // f at the window's middle: exact for the linear sweep, and for the exponential sweep the
  // window average exceeds it by sinh(c)/c − 1 < 0.6 %, c = ln(40)·half_window/T
  for (const double t : {3.0, 20.0, 38.0}) {
    const double half_window = t < 10.0 ? 2.0 : 0.4;
    const LocalFrequency measured = MeasureFrequency(road, t - half_window, t + half_window);
    INFO("logarithmic " << logarithmic << ", t = " << measured.mid_s << " s, measured "
                        << measured.frequency_hz << " Hz");
    CHECK_THAT(measured.frequency_hz,
               WithinRel(ChirpInstantaneousFrequencyHz(params, kDuration, measured.mid_s), 0.01));
  }
  // total zero crossings = 2 ∫ f dt
  const double cycles = logarithmic ? 0.5 * kDuration * (40.0 - 1.0) / std::log(40.0)
                                    : 0.5 * (0.5 + 20.0) * kDuration;
  const auto crossings = static_cast<double>(ZeroCrossings(road, 0.0, kDuration).size());
  CHECK_THAT(crossings, WithinAbs(2.0 * cycles, 2.0));
}

TEST_CASE("Bump has height h and lasts L/v", "[scenarios][road]") {
  const double height = GENERATE(0.05, -0.02);
  BumpParams params;
  params.height_m = height;
  constexpr double kDt = 1e-4;
  const RoadProfile road = GenerateBumpRoad(params, 3.0, kDt);
  double extreme = 0.0;
  std::size_t first = road.z0_m.size();
  std::size_t last = 0;
  for (std::size_t k = 0; k < road.z0_m.size(); ++k) {
    const double z = road.z0_m[k];
    if (std::abs(z) > std::abs(extreme)) extreme = z;
    if (std::abs(z) > 1e-12) {
      first = std::min(first, k);
      last = k;
    }
  }
  CHECK_THAT(extreme, WithinRel(height, 1e-6));
  // non-zero span L/v = 0.2 s, starting at start_s = 1 s
  CHECK_THAT(static_cast<double>(last - first) * kDt, WithinAbs(0.2, 2.0 * kDt));
  CHECK_THAT(static_cast<double>(first) * kDt, WithinAbs(1.0, 2.0 * kDt));
  CHECK_THAT(road.At(1.1), WithinRel(height, 1e-6));
  CHECK(road.z0_m.front() == 0.0);
  CHECK(road.z0_m.back() == 0.0);
}

TEST_CASE("Parameter validation names the field and value and range", "[scenarios][road]") {
  PaperRoadParams paper;
  paper.speed_m_per_s = -1.0;
  CHECK_THROWS_AS(paper.Validate(), std::invalid_argument);
  CHECK_THROWS_WITH(paper.Validate(),
                    Contains("paper_road.speed_m_per_s = -1") && Contains("(0, 200]"));
  CHECK_THROWS_WITH(GeneratePaperRoad(paper, 1.0, 1e-4, 1), Contains("paper_road.speed_m_per_s"));
  paper = PaperRoadParams{};
  paper.gq_n0_m3 = std::nan("");
  CHECK_THROWS_WITH(paper.Validate(), Contains("paper_road.gq_n0_m3"));
  paper = PaperRoadParams{};
  paper.n_low_per_m = 0.2;
  CHECK_THROWS_WITH(paper.Validate(),
                    Contains("paper_road.n_low_per_m") && Contains("paper_road.n0_per_m"));
  CHECK_THROWS_WITH(GeneratePaperRoad(PaperRoadParams{}, 0.0, 1e-4, 1), Contains("duration_s"));
  CHECK_THROWS_WITH(GeneratePaperRoad(PaperRoadParams{}, 1.0, -1e-4, 1), Contains("dt_s"));
  CHECK_NOTHROW(PaperRoadParams{}.Validate());

  SineRoadParams sine;
  sine.frequency_hz = 0.0;
  CHECK_THROWS_WITH(sine.Validate(), Contains("sine_road.frequency_hz = 0"));
  sine.frequency_hz = 600.0;
  CHECK_THROWS_WITH(GenerateSineRoad(sine, 1.0, 1e-3), Contains("Nyquist"));
  CHECK_THROWS_WITH(GenerateSineRoad(SineRoadParams{}, 0.0, 1e-4), Contains("duration_s"));

  IsoRoadParams iso;
  iso.harmonic_count = 0;
  CHECK_THROWS_WITH(iso.Validate(), Contains("iso_road.harmonic_count = 0"));
  iso = IsoRoadParams{};
  iso.n_low_cycle_per_m = 3.0;
  CHECK_THROWS_WITH(iso.Validate(), Contains("iso_road.n_low_cycle_per_m") &&
                                        Contains("iso_road.n_high_cycle_per_m"));
  iso = IsoRoadParams{};
  iso.speed_m_per_s = 0.0;
  CHECK_THROWS_WITH(GenerateIsoRoadFilteredNoise(iso, 1.0, 1e-4, 1),
                    Contains("iso_road.speed_m_per_s = 0"));
  CHECK_THROWS_WITH(GenerateIsoRoadHarmonic(IsoRoadParams{}, 1.0, 0.01, 1), Contains("Nyquist"));

  ChirpParams chirp;
  chirp.f_start_hz = -0.5;
  CHECK_THROWS_WITH(chirp.Validate(), Contains("chirp_road.f_start_hz = -0.5"));
  CHECK_THROWS_WITH(GenerateChirpRoad(ChirpParams{}, 1.0, 0.05), Contains("Nyquist"));

  BumpParams bump;
  bump.length_m = 0.0;
  CHECK_THROWS_WITH(bump.Validate(), Contains("bump_road.length_m = 0"));
  CHECK_THROWS_WITH(GenerateBumpRoad(BumpParams{}, 1.1, 1e-4), Contains("after duration_s"));
}

TEST_CASE("IsoClass names round-trip through EnumNames", "[scenarios][road]") {
  CHECK(plant::EnumToString(IsoClass::kA) == "A");
  CHECK(plant::EnumToString(IsoClass::kH) == "H");
  IsoClass parsed = IsoClass::kA;
  CHECK(plant::EnumFromString("E", parsed));
  CHECK(parsed == IsoClass::kE);
  CHECK_FALSE(plant::EnumFromString("Z", parsed));
  CHECK(plant::EnumChoices<IsoClass>() == "A, B, C, D, E, F, G, H");
}

}  // namespace
}  // namespace seatbench::scenarios
