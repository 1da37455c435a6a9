#include <catch2/catch.hpp>
#include <cmath>
#include <complex>
#include <cstddef>
#include <numbers>
#include <string>
#include <vector>

#include "scenarios/rng.hpp"
#include "scenarios/road.hpp"

namespace seatbench::scenarios {
namespace {

using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;

// in-place iterative radix-2 FFT (size a power of two); kept here so the test does not depend
// on analysis/ (FFTW)
void Fft(std::vector<std::complex<double>>& data) {
  const std::size_t n = data.size();
  for (std::size_t i = 1, j = 0; i < n; ++i) {
    std::size_t bit = n >> 1;
    for (; j & bit; bit >>= 1) j ^= bit;
    j ^= bit;
    if (i < j) std::swap(data[i], data[j]);
  }
  for (std::size_t length = 2; length <= n; length <<= 1) {
    const double angle = -2.0 * std::numbers::pi / static_cast<double>(length);
    const std::complex<double> step(std::cos(angle), std::sin(angle));
    for (std::size_t start = 0; start < n; start += length) {
      std::complex<double> w(1.0, 0.0);
      for (std::size_t k = 0; k < length / 2; ++k) {
        const std::complex<double> even = data[start + k];
        const std::complex<double> odd = data[start + k + length / 2] * w;
        data[start + k] = even + odd;
        data[start + k + length / 2] = even - odd;
        w *= step;
      }
    }
  }
}

struct Spectrum {
  double dn_cycle_per_m;
  std::vector<double> psd_m3;  // one-sided, bin k at k·dn
};

// Welch estimate: Hann window, 50 % overlap, one-sided density in m²/(cycle/m)
Spectrum WelchPsd(const std::vector<double>& x, double dx_m, std::size_t segment) {
  std::vector<double> window(segment);
  double window_power = 0.0;
  for (std::size_t j = 0; j < segment; ++j) {
    window[j] = 0.5 * (1.0 - std::cos(2.0 * std::numbers::pi * static_cast<double>(j) /
                                      static_cast<double>(segment)));
    window_power += window[j] * window[j];
  }
  Spectrum spectrum{1.0 / (static_cast<double>(segment) * dx_m),
                    std::vector<double>(segment / 2 + 1, 0.0)};
  std::vector<std::complex<double>> buffer(segment);
  std::size_t segments = 0;
  for (std::size_t start = 0; start + segment <= x.size(); start += segment / 2) {
    for (std::size_t j = 0; j < segment; ++j) buffer[j] = window[j] * x[start + j];
    Fft(buffer);
    for (std::size_t k = 0; k <= segment / 2; ++k) spectrum.psd_m3[k] += std::norm(buffer[k]);
    ++segments;
  }
  REQUIRE(segments >= 10);
  for (std::size_t k = 0; k <= segment / 2; ++k) {
    const double one_sided = (k == 0 || k == segment / 2) ? 1.0 : 2.0;
    spectrum.psd_m3[k] *= one_sided * dx_m / (window_power * static_cast<double>(segments));
  }
  return spectrum;
}

struct PsdCheck {
  double mean_level_error_db;  // mean over bands of 10 log10(estimate / ISO)
  double worst_band_error_db;
  double slope;  // least-squares log-log slope over the bands
};

// compares a spatial PSD with G_d(n0)(n/n0)^−2 in third-octave bands over 0.05–1 cycle/m:
// bins are averaged in linear power (a line spectrum is then measured by its band power), and
// each band is placed at the frequency where the ISO curve equals its band mean, so a perfect
// n^−2 spectrum has slope −2 exactly
PsdCheck CompareWithIso(const Spectrum& spectrum, IsoClass iso_class) {
  std::vector<double> log_n;
  std::vector<double> log_psd;
  double error_sum_db = 0.0;
  double worst_db = 0.0;
  constexpr int kBands = 13;  // 0.05 · 2^(13/3) = 1.008 cycle/m
  for (int b = 0; b < kBands; ++b) {
    const double lower = 0.05 * std::pow(2.0, b / 3.0);
    const double upper = 0.05 * std::pow(2.0, (b + 1) / 3.0);
    double estimate = 0.0;
    double target = 0.0;
    int bins = 0;
    for (std::size_t k = 1; k < spectrum.psd_m3.size(); ++k) {
      const double n = static_cast<double>(k) * spectrum.dn_cycle_per_m;
      if (n < lower || n >= upper) continue;
      estimate += spectrum.psd_m3[k];
      target += IsoDisplacementPsdM3(iso_class, n);
      ++bins;
    }
    REQUIRE(bins >= 2);
    const double error_db = 10.0 * std::log10(estimate / target);
    error_sum_db += error_db;
    if (std::abs(error_db) > std::abs(worst_db)) worst_db = error_db;
    const double n_effective = kIsoN0CyclePerM * std::sqrt(IsoClassGd(iso_class) * bins / target);
    log_n.push_back(std::log10(n_effective));
    log_psd.push_back(std::log10(estimate / bins));
  }
  double mean_x = 0.0;
  double mean_y = 0.0;
  for (int b = 0; b < kBands; ++b) {
    mean_x += log_n[b] / kBands;
    mean_y += log_psd[b] / kBands;
  }
  double sxy = 0.0;
  double sxx = 0.0;
  for (int b = 0; b < kBands; ++b) {
    sxy += (log_n[b] - mean_x) * (log_psd[b] - mean_y);
    sxx += (log_n[b] - mean_x) * (log_n[b] - mean_x);
  }
  return {error_sum_db / kBands, worst_db, sxy / sxx};
}

enum class Generator { kFilteredNoise, kHarmonic };

// spatial PSD of a 10 km profile generated at a spatial step of 0.02 m and decimated to 0.1 m
// (Nyquist 5 cycle/m, above the 2.83 cycle/m of the harmonics; the OU aliasing adds < 0.15 dB
// at 1 cycle/m); 2048-point segments give 0.0049 cycle/m bins and 96 averages
PsdCheck MeasureIsoPsd(const IsoRoadParams& params, Generator generator, std::uint64_t seed) {
  constexpr double kLength = 10'000.0;
  constexpr std::size_t kDecimation = 5;
  constexpr double kDx = 0.1;
  const double dt_s = kDx / (static_cast<double>(kDecimation) * params.speed_m_per_s);
  const double duration_s = kLength / params.speed_m_per_s;
  const RoadProfile road = generator == Generator::kHarmonic
                               ? GenerateIsoRoadHarmonic(params, duration_s, dt_s, seed)
                               : GenerateIsoRoadFilteredNoise(params, duration_s, dt_s, seed);
  std::vector<double> decimated;
  decimated.reserve(road.z0_m.size() / kDecimation + 1);
  for (std::size_t k = 0; k < road.z0_m.size(); k += kDecimation) {
    decimated.push_back(road.z0_m[k]);
  }
  return CompareWithIso(WelchPsd(decimated, kDx, 2048), params.iso_class);
}

const char* GeneratorName(Generator generator) {
  return generator == Generator::kHarmonic ? "harmonic" : "filtered noise";
}

TEST_CASE("ISO 8608 class levels are geometric means four apart", "[scenarios][iso]") {
  CHECK(IsoClassGd(IsoClass::kA) == 16e-6);
  CHECK(IsoClassGd(IsoClass::kC) == 256e-6);
  CHECK(IsoClassGd(IsoClass::kH) == 262144e-6);
  for (int c = 1; c < 8; ++c) {
    CHECK_THAT(IsoClassGd(static_cast<IsoClass>(c)) / IsoClassGd(static_cast<IsoClass>(c - 1)),
               WithinRel(4.0, 1e-12));
  }
  CHECK_THAT(IsoDisplacementPsdM3(IsoClass::kB, 0.1), WithinRel(64e-6, 1e-12));
  CHECK_THAT(IsoDisplacementPsdM3(IsoClass::kB, 1.0), WithinRel(0.64e-6, 1e-12));
}

TEST_CASE("ISO PSD level and -2 slope for every class and generator", "[scenarios][iso][accuracy]") {
  const int class_index = GENERATE(range(0, 8));
  const Generator generator = GENERATE(Generator::kFilteredNoise, Generator::kHarmonic);
  IsoRoadParams params;
  params.iso_class = static_cast<IsoClass>(class_index);
  const std::string name = std::string(plant::EnumToString(params.iso_class));
  const PsdCheck check =
      MeasureIsoPsd(params, generator, DeriveSeed(2024, "iso_" + name, class_index));
  INFO("class " << name << ", " << GeneratorName(generator) << ": mean level error "
                << check.mean_level_error_db << " dB, worst band " << check.worst_band_error_db
                << " dB, slope " << check.slope);
  CHECK_THAT(check.mean_level_error_db, WithinAbs(0.0, 1.0));
  CHECK_THAT(check.worst_band_error_db, WithinAbs(0.0, 2.0));
  CHECK_THAT(check.slope, WithinAbs(-2.0, 0.1));
}

TEST_CASE("ISO roads are the same spatial profile at every speed", "[scenarios][iso]") {
  const Generator generator = GENERATE(Generator::kFilteredNoise, Generator::kHarmonic);
  // sampled at the same spatial step, a seed gives one profile z(x) whatever the speed
  constexpr double kDx = 0.02;
  constexpr double kLength = 2000.0;
  const auto generate = [&](double speed) {
    IsoRoadParams params;
    params.speed_m_per_s = speed;
    const double dt_s = kDx / speed;
    return generator == Generator::kHarmonic
               ? GenerateIsoRoadHarmonic(params, kLength / speed, dt_s, 77)
               : GenerateIsoRoadFilteredNoise(params, kLength / speed, dt_s, 77);
  };
  const RoadProfile slow = generate(5.0);
  const RoadProfile fast = generate(30.0);
  REQUIRE(slow.z0_m.size() == fast.z0_m.size());
  double max_difference = 0.0;
  double max_value = 0.0;
  for (std::size_t k = 0; k < slow.z0_m.size(); ++k) {
    max_difference = std::max(max_difference, std::abs(slow.z0_m[k] - fast.z0_m[k]));
    max_value = std::max(max_value, std::abs(slow.z0_m[k]));
  }
  INFO(GeneratorName(generator) << ": max difference " << max_difference << " m");
  CHECK(max_difference < 1e-9 * max_value);

  // and the PSD check holds away from the default speed
  IsoRoadParams params;
  params.speed_m_per_s = 30.0;
  const PsdCheck check = MeasureIsoPsd(params, generator, 78);
  INFO("v = 30 m/s, " << GeneratorName(generator) << ": mean level error "
                      << check.mean_level_error_db << " dB, slope " << check.slope);
  CHECK_THAT(check.mean_level_error_db, WithinAbs(0.0, 1.0));
  CHECK_THAT(check.slope, WithinAbs(-2.0, 0.1));
}

TEST_CASE("ISO harmonic grid with linear spacing keeps level and slope", "[scenarios][iso]") {
  IsoRoadParams params;
  params.log_spacing = false;
  const PsdCheck check = MeasureIsoPsd(params, Generator::kHarmonic, 5);
  INFO("linear spacing: mean level error " << check.mean_level_error_db << " dB, slope "
                                           << check.slope);
  CHECK_THAT(check.mean_level_error_db, WithinAbs(0.0, 1.0));
  CHECK_THAT(check.slope, WithinAbs(-2.0, 0.1));
}

TEST_CASE("ISO harmonic grid band edges and widths integrate G_d exactly", "[scenarios][iso]") {
  IsoRoadParams params;
  const IsoHarmonicGrid grid = MakeIsoHarmonicGrid(params);
  REQUIRE(grid.n_cycle_per_m.size() == 200);
  double width = 0.0;
  for (const double dn : grid.dn_cycle_per_m) width += dn;
  CHECK_THAT(width, WithinRel(2.83 - 0.011, 1e-12));
  CHECK(grid.n_cycle_per_m.front() > 0.011);
  CHECK(grid.n_cycle_per_m.back() < 2.83);
  // geometric centres integrate n^−2 exactly: Σ G Δn = G_d n0² (1/n_low − 1/n_high)
  const double integral = IsoClassGd(params.iso_class) * 0.01 * (1.0 / 0.011 - 1.0 / 2.83);
  CHECK_THAT(IsoRoadHarmonicVariance(params), WithinRel(integral, 1e-10));
  params.log_spacing = false;
  const IsoHarmonicGrid linear = MakeIsoHarmonicGrid(params);
  CHECK_THAT(linear.dn_cycle_per_m[0], WithinRel((2.83 - 0.011) / 200.0, 1e-12));
  CHECK_THAT(linear.n_cycle_per_m[0], WithinRel(0.011 + 0.5 * (2.83 - 0.011) / 200.0, 1e-12));
  // the midpoint rule misses part of the steep low end
  INFO("linear spacing: Σ G Δn / ∫ G dn = " << IsoRoadHarmonicVariance(params) / integral);
  CHECK(IsoRoadHarmonicVariance(params) < integral);
}

TEST_CASE("ISO harmonic profile variance equals the sum of G_d(n_i) dn_i", "[scenarios][iso][accuracy]") {
  const bool log_spacing = GENERATE(true, false);
  const std::uint64_t seed = GENERATE(1, 2, 3);
  IsoRoadParams params;
  params.log_spacing = log_spacing;
  // 50 km at 0.1 m: the closest harmonics (3e-4 cycle/m apart at the low end of the log grid)
  // beat over 3 km, so a long record keeps the cross terms well inside the 2 % tolerance
  const RoadProfile road = GenerateIsoRoadHarmonic(params, 2500.0, 0.005, seed);
  double sum_sq = 0.0;
  for (const double z : road.z0_m) sum_sq += z * z;
  const double ratio =
      sum_sq / static_cast<double>(road.z0_m.size()) / IsoRoadHarmonicVariance(params);
  INFO("log spacing " << log_spacing << ", seed " << seed << ": variance ratio " << ratio);
  CHECK_THAT(ratio, WithinAbs(1.0, 0.02));
}

TEST_CASE("ISO harmonic profile matches direct evaluation of the cosine sum", "[scenarios][iso]") {
  IsoRoadParams params;
  params.harmonic_count = 37;  // not a multiple of the 4 lanes
  constexpr double kDt = 1e-4;
  constexpr std::uint64_t kSeed = 9;
  const RoadProfile road = GenerateIsoRoadHarmonic(params, 5.0, kDt, kSeed);
  const IsoHarmonicGrid grid = MakeIsoHarmonicGrid(params);
  Rng rng(kSeed);
  std::vector<double> phase(grid.n_cycle_per_m.size());
  for (double& p : phase) p = rng.Uniform(0.0, 2.0 * std::numbers::pi);
  double max_error = 0.0;
  double max_value = 0.0;
  for (std::size_t k = 0; k < road.z0_m.size(); k += 97) {
    const double x_m = params.speed_m_per_s * static_cast<double>(k) * kDt;
    double z = 0.0;
    for (std::size_t i = 0; i < phase.size(); ++i) {
      const double n = grid.n_cycle_per_m[i];
      z += std::sqrt(2.0 * IsoDisplacementPsdM3(params.iso_class, n) * grid.dn_cycle_per_m[i]) *
           std::cos(2.0 * std::numbers::pi * n * x_m + phase[i]);
    }
    max_error = std::max(max_error, std::abs(z - road.z0_m[k]));
    max_value = std::max(max_value, std::abs(z));
  }
  INFO("max |error| " << max_error << " m of max |z| " << max_value << " m");
  CHECK(max_error < 1e-11 * max_value);
}

TEST_CASE("ISO filtered-noise variance is pi n0^2 G_d / (2 n_low)", "[scenarios][iso]") {
  IsoRoadParams params;  // class C
  CHECK_THAT(IsoRoadFilteredNoiseStd(params), WithinRel(std::sqrt(3.6557e-4), 1e-4));
  // 20 x 1500 s at 20 m/s: same OU rate as the paper road, standard error 0.7 %
  double sum_sq = 0.0;
  std::size_t count = 0;
  for (int s = 0; s < 20; ++s) {
    const RoadProfile road =
        GenerateIsoRoadFilteredNoise(params, 1500.0, 0.01, DeriveSeed(5, "iso_ou", s));
    for (const double z : road.z0_m) sum_sq += z * z;
    count += road.z0_m.size();
  }
  const double sigma = IsoRoadFilteredNoiseStd(params);
  const double ratio = sum_sq / static_cast<double>(count) / (sigma * sigma);
  INFO("variance ratio " << ratio);
  CHECK_THAT(ratio, WithinAbs(1.0, 0.03));
}

}  // namespace
}  // namespace seatbench::scenarios
