#include "scenarios/iso7096.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <complex>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "analysis/biquad.hpp"
#include "analysis/statistics.hpp"
#include "analysis/welch_psd.hpp"

namespace seatbench::scenarios {
namespace {

using Catch::Matchers::Contains;
using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;

// the long record of the statistical test: fs = 500 Hz (28x the highest band edge, so the
// bilinear warping is below 0.2 % of frequency in the band), 4800 s
constexpr double kRecordDtS = 2e-3;
constexpr double kRecordDurationS = 4800.0;
// dropped before the PSD and rms: the filters start at rest and settle within seconds
constexpr double kRecordSettleS = 20.0;
// Welch segment: df = 0.0305 Hz. The Hann window biases the estimate by about
// ½ (P''/P) df²/3; on the 4- and 8-pole flanks where the target is within 10 dB of the plateau,
// (ln P)' ≈ 5 /Hz and P''/P ≤ 35 /Hz², so the bias stays below 0.6 % (0.02 dB)
constexpr std::size_t kWelchSegment = 16384;
// neighbouring bins averaged per PSD comparison (0.49 Hz)
constexpr std::size_t kBinsPerGroup = 16;

// bilinear warping at fs >= 500 Hz, see "the analytic scale gives ..."
constexpr double kExactRmsTolerance = 1e-3;

std::vector<EmClass> AllEmClasses() {
  std::vector<EmClass> out;
  out.reserve(std::size(plant::EnumNames<EmClass>::kTable));
  for (const auto& entry : plant::EnumNames<EmClass>::kTable) out.push_back(entry.first);
  return out;
}

// trapezoidal integral from 0 (the platform starts at rest), as the plant's RK4 does over a
// linearly interpolated a_p
std::vector<double> IntegrateFromRest(std::span<const double> x, double dt_s) {
  std::vector<double> out(x.size(), 0.0);
  for (std::size_t k = 1; k < x.size(); ++k) out[k] = out[k - 1] + 0.5 * dt_s * (x[k - 1] + x[k]);
  return out;
}

// expected relative scatter of a band rms measured over t_s seconds: for a Gaussian process
// of one-sided PSD P, var(mean square)/(mean square)² = 1/(T B), B = (∫P df)² / ∫P² df, and the
// rms scatters by half of that relative standard deviation
double ExpectedRmsScatter(const Iso7096Params& params, double t_s) {
  const std::vector<analysis::AnalogBiquad> band = Iso7096BandPassSections(params.em_class);
  double sum = 0.0;
  double sum_sq = 0.0;
  const double df_hz = 1e-3;
  for (double f_hz = df_hz; f_hz < 60.0; f_hz += df_hz) {
    const double p =
        Iso7096TargetPsd(params, f_hz) * std::norm(analysis::AnalogCascadeResponse(band, f_hz));
    sum += p * df_hz;
    sum_sq += p * p * df_hz;
  }
  return 0.5 / std::sqrt(t_s * sum * sum / sum_sq);
}

TEST_CASE("the EM class table is docs/model.md §12.3's", "[scenarios][iso7096]") {
  const EmClassSpec& em5 = GetEmClassSpec(EmClass::kEm5);
  CHECK(em5.high_pass_order == 4);
  CHECK(em5.high_pass_hz == 1.5);
  CHECK(em5.low_pass_order == 1);
  CHECK(em5.low_pass_hz == 3.5);
  CHECK(em5.plateau_m2_per_s4_per_hz == 1.11);
  CHECK(em5.rms_m_per_s2 == 1.94);
  CHECK(EmRmsBandHz(EmClass::kEm5) == std::pair{0.89, 17.78});
  CHECK(EmRmsBandHz(EmClass::kEm7) == std::pair{0.89, 11.22});
  CHECK(EmSeatLimit(EmClass::kEm6) == 0.7);
  for (const EmClass c : AllEmClasses()) {
    CHECK(GetEmClassSpec(c).high_pass_order >= 2);  // stationary platform displacement
    if (c != EmClass::kEm6) CHECK_FALSE(EmSeatLimit(c).has_value());
  }
  // the target PSD is the plateau where the shaping filters pass (EM7's narrow band excepted)
  CHECK_THAT(Iso7096TargetPsd({EmClass::kEm5, 1.0}, 2.5),
             WithinRel(1.11 / (1.0 + std::pow(1.5 / 2.5, 8)) / (1.0 + std::pow(2.5 / 3.5, 2)),
                       1e-12));
  CHECK_THAT(Iso7096TargetPsd({EmClass::kEm5, 2.0}, 2.5),
             WithinRel(4.0 * Iso7096TargetPsd({EmClass::kEm5, 1.0}, 2.5), 1e-12));
}

TEST_CASE("an EM platform input has its class's PSD and band rms and a stationary displacement",
          "[scenarios][iso7096][accuracy]") {
  const EmClass em_class = GENERATE(from_range(AllEmClasses()));
  const Iso7096Params params{em_class, 1.0};
  const EmClassSpec& spec = GetEmClassSpec(em_class);
  const std::string name(plant::EnumToString(em_class));
  INFO(name);
  const std::uint64_t seed = 7096 + static_cast<std::uint64_t>(em_class);
  const RoadProfile road = GenerateIso7096Platform(params, kRecordDurationS, kRecordDtS, seed);
  REQUIRE(road.base == plant::Base::kPlatform);
  REQUIRE(road.z0_m.size() == RoadSampleCount(kRecordDurationS, kRecordDtS));
  const auto settle = static_cast<std::size_t>(kRecordSettleS / kRecordDtS);
  const std::span<const double> a_p(road.z0_m);
  const std::span<const double> settled = a_p.subspan(settle);
  const double record_s = static_cast<double>(settled.size()) * kRecordDtS;

  // Welch PSD against |H_HP H_LP|² × plateau over the bins within 10 dB of the plateau, in
  // groups of kBinsPerGroup neighbours. Expected scatter: 292 Hann segments at 50 % overlap give
  // a per-bin relative standard deviation √(1.06/292) = 0.060; adjacent Hann bins are correlated
  // (power correlation 4/9, 1/36 two bins apart), so a mean of 16 has 0.34 of that, 0.021
  // (0.09 dB). Besides the scatter the generated level differs from the table's plateau by the
  // rms-implied offset (Iso7096GeneratedPlateau: at most +0.39 dB, EM7), and a record's band
  // power by its own scatter (twice the rms scatter below, up to 1.2 %, 0.05 dB).
  const analysis::WelchPsd welch(kWelchSegment);
  const analysis::Psd psd = welch.Compute(settled, 1.0 / kRecordDtS);
  std::vector<std::size_t> band_bins;
  std::vector<double> target(psd.frequency_hz.size(), 0.0);
  for (std::size_t k = 2; k < psd.frequency_hz.size(); ++k) {
    target[k] = Iso7096TargetPsd(params, psd.frequency_hz[k]);
    if (target[k] >= 0.1 * spec.plateau_m2_per_s4_per_hz) band_bins.push_back(k);
  }
  REQUIRE(band_bins.size() >= 2 * kBinsPerGroup);
  REQUIRE(band_bins.back() - band_bins.front() + 1 == band_bins.size());  // one contiguous band
  const std::size_t group_count = band_bins.size() / kBinsPerGroup;  // the remainder joins the last
  double worst_db = 0.0;
  for (std::size_t g = 0; g < group_count; ++g) {
    const std::size_t begin = band_bins.front() + g * kBinsPerGroup;
    const std::size_t end = g + 1 == group_count ? band_bins.back() + 1 : begin + kBinsPerGroup;
    double estimate = 0.0;
    double expected = 0.0;
    for (std::size_t k = begin; k < end; ++k) {
      estimate += psd.density[k];
      expected += target[k];
    }
    const double deviation_db = 10.0 * std::log10(estimate / expected);
    if (std::abs(deviation_db) > std::abs(worst_db)) worst_db = deviation_db;
  }
  INFO("PSD band " << psd.frequency_hz[band_bins.front()] << "-"
                   << psd.frequency_hz[band_bins.back()] << " Hz, " << group_count << " groups");
  CHECK_THAT(worst_db, WithinAbs(0.0, 1.0));

  // rms through the 8-pole band-pass, applied digitally from rest over the whole record
  const std::vector<double> band_passed =
      analysis::FilterCascade(Iso7096DigitalBandPass(em_class, kRecordDtS), a_p);
  const double band_rms = analysis::Rms(std::span<const double>(band_passed).subspan(settle));
  const double scatter = ExpectedRmsScatter(params, record_s);
  INFO("expected rms scatter " << 100.0 * scatter << " %");
  REQUIRE(3.0 * scatter < 0.02);  // the record is long enough for a 2 % check
  CHECK_THAT(band_rms, WithinRel(spec.rms_m_per_s2, 0.02));

  // stationary platform displacement: the second half's rms within a factor 2 of the first's
  const std::vector<double> displacement_m =
      IntegrateFromRest(IntegrateFromRest(a_p, kRecordDtS), kRecordDtS);
  const std::span<const double> x(displacement_m);
  const double first_half_rms = analysis::Rms(x.first(x.size() / 2));
  const double second_half_rms = analysis::Rms(x.subspan(x.size() / 2));
  const double half_ratio = second_half_rms / first_half_rms;
  INFO("displacement rms " << first_half_rms << " m, then " << second_half_rms << " m");
  CHECK(half_ratio > 0.5);
  CHECK(half_ratio < 2.0);
}

TEST_CASE("the analytic scale gives the digital chain the rms target", "[scenarios][iso7096]") {
  // exact expected band rms of the generated record: g² Σ h[n]², h the impulse response of the
  // digital shaping and band-pass; it differs from the target only by the bilinear warping of
  // the digital filters against the analogue responses the gain is computed from
  const EmClass em_class = GENERATE(from_range(AllEmClasses()));
  const double dt_s = GENERATE(1e-4, 1e-3, 2e-3);
  const Iso7096Params params{em_class, 1.0};
  std::vector<analysis::Biquad> chain = Iso7096DigitalShaping(em_class, dt_s);
  for (const analysis::Biquad& s : Iso7096DigitalBandPass(em_class, dt_s)) chain.push_back(s);
  // 20 s: the slowest pole (0.89 Hz, Q 1.31) has decayed by e^-43
  std::vector<double> impulse(static_cast<std::size_t>(20.0 / dt_s), 0.0);
  impulse[1] = 1.0;  // impulse[0] = 0: the cascade starts at rest
  double energy = 0.0;
  for (const double h : analysis::FilterCascade(chain, impulse)) energy += h * h;
  const double gain_sq = Iso7096GeneratedPlateau(params) / (2.0 * dt_s);
  CHECK_THAT(std::sqrt(gain_sq * energy),
             WithinRel(GetEmClassSpec(em_class).rms_m_per_s2, kExactRmsTolerance));
}

TEST_CASE("an EM platform input is reproducible from its seed", "[scenarios][iso7096]") {
  const EmClass em_class = GENERATE(from_range(AllEmClasses()));
  const Iso7096Params params{em_class, 1.0};
  const RoadProfile a = GenerateIso7096Platform(params, 10.0, 1e-3, 42);
  const RoadProfile b = GenerateIso7096Platform(params, 10.0, 1e-3, 42);
  const RoadProfile c = GenerateIso7096Platform(params, 10.0, 1e-3, 43);
  CHECK(a.base == plant::Base::kPlatform);
  CHECK(a.dt_s == 1e-3);
  CHECK(a.z0_m.size() == 10001);
  CHECK(a.z0_m.front() == 0.0);  // the filters start at rest
  CHECK(a.z0_m == b.z0_m);
  CHECK(a.z0_m != c.z0_m);
  // the scale is analytic, the same for every realisation: rms_scale multiplies the samples
  const RoadProfile doubled = GenerateIso7096Platform({em_class, 2.0}, 10.0, 1e-3, 42);
  for (std::size_t k = 0; k < a.z0_m.size(); k += 997) {
    CHECK_THAT(doubled.z0_m[k], WithinRel(2.0 * a.z0_m[k], 1e-12));
  }
}

TEST_CASE("bad ISO 7096 input names the field", "[scenarios][iso7096]") {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (const double scale : {0.0, -1.0, 101.0, nan}) {
    CHECK_THROWS_WITH(GenerateIso7096Platform({EmClass::kEm1, scale}, 10.0, 1e-3, 1),
                      Contains("iso7096.rms_scale"));
  }
  CHECK_THROWS_WITH(Iso7096Params({static_cast<EmClass>(9), 1.0}).Validate(),
                    Contains("iso7096.em_class") && Contains("EM1, EM2"));
  CHECK_THROWS_AS(Iso7096TargetPsd({static_cast<EmClass>(-1), 1.0}, 1.0), std::invalid_argument);
  CHECK_THROWS_WITH(GenerateIso7096Platform({}, 0.0, 1e-3, 1), Contains("duration_s"));
  CHECK_THROWS_WITH(GenerateIso7096Platform({}, 10.0, -1e-3, 1), Contains("dt_s"));
  // Nyquist 10 Hz is below EM1's band edge 11.22 Hz
  CHECK_THROWS_WITH(GenerateIso7096Platform({}, 10.0, 0.05, 1),
                    Contains("dt_s") && Contains("11.22"));
  CHECK_THROWS_WITH(Iso7096DigitalBandPass(EmClass::kEm6, 0.03), Contains("dt_s"));
}

}  // namespace
}  // namespace seatbench::scenarios
