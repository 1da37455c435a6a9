#include "analysis/iso2631.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <complex>
#include <numbers>
#include <stdexcept>
#include <vector>

#include "analysis/statistics.hpp"
#include "tests/analysis/test_signals.hpp"

namespace seatbench::analysis {
namespace {

using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;

struct TableValue {
  double f_hz;
  double magnitude;
};

// ISO 2631-1 Table 3 (docs/model.md §8 oracles for Wk)
constexpr TableValue kWkTable[] = {{1.0, 0.482}, {2.0, 0.531}, {4.0, 0.967},
                                   {6.3, 1.054}, {12.5, 0.902}, {31.5, 0.405}};
constexpr TableValue kWdTable[] = {{1.0, 1.011}, {2.0, 0.890}, {4.0, 0.512}, {8.0, 0.253}};

TEST_CASE("Wk and Wd analogue magnitudes match ISO 2631-1 Table 3", "[analysis][iso2631]") {
  for (const TableValue& v : kWkTable) {
    INFO("Wk at " << v.f_hz << " Hz");
    CHECK_THAT(std::abs(AnalogResponse(Weighting::kWk, v.f_hz)), WithinRel(v.magnitude, 0.02));
    CHECK_THAT(std::abs(AnalogResponse(Weighting::kWk, v.f_hz)), WithinRel(v.magnitude, 0.002));
  }
  for (const TableValue& v : kWdTable) {
    INFO("Wd at " << v.f_hz << " Hz");
    CHECK_THAT(std::abs(AnalogResponse(Weighting::kWd, v.f_hz)), WithinRel(v.magnitude, 0.002));
  }
}

TEST_CASE("the digital Wk at 1 kHz matches the table", "[analysis][iso2631]") {
  for (const TableValue& v : kWkTable) {
    INFO("Wk at " << v.f_hz << " Hz");
    CHECK_THAT(std::abs(DigitalResponse(Weighting::kWk, v.f_hz, 1000.0)), WithinRel(v.magnitude, 0.02));
  }
}

TEST_CASE("the digital weightings track the analogue ones", "[analysis][iso2631]") {
  const auto w = GENERATE(Weighting::kWk, Weighting::kWd);
  const auto fs_hz = GENERATE(500.0, 1000.0, 10000.0);
  for (double f_hz = 0.1; f_hz <= 80.0; f_hz *= 1.25) {
    INFO(WeightingName(w) << " at " << f_hz << " Hz, fs " << fs_hz << " Hz");
    const std::complex<double> h_a = AnalogResponse(w, f_hz);
    const std::complex<double> h_d = DigitalResponse(w, f_hz, fs_hz);
    const double tolerance = fs_hz >= 1000.0 ? 0.01 : 0.04;
    CHECK_THAT(std::abs(h_d), WithinRel(std::abs(h_a), tolerance));
  }
  CHECK_THROWS_AS(DigitalResponse(w, 1.0, 200.0), std::invalid_argument);
  CHECK_THROWS_AS(ApplyWeighting(w, std::vector<double>(10, 0.0), 200.0), std::invalid_argument);
}

TEST_CASE("weighting long sines reproduces the table, VDV, crest factor and MTVV", "[analysis][iso2631]") {
  const double fs_hz = 1000.0;
  const double amplitude = 0.8;
  const double settle_s = 10.0;
  const double duration_s = 30.0;
  const double t_s = duration_s - settle_s;
  for (const TableValue& v : kWkTable) {
    INFO("Wk sine at " << v.f_hz << " Hz");
    const std::vector<double> x = test::Sine(amplitude, v.f_hz, fs_hz, duration_s);
    const WeightedMetrics m = ComputeWeightedMetrics(x, fs_hz, Weighting::kWk, settle_s);
    const double gain = std::abs(DigitalResponse(Weighting::kWk, v.f_hz, fs_hz));
    CHECK_THAT(m.a_w_m_per_s2 / (amplitude / std::numbers::sqrt2), WithinRel(v.magnitude, 0.02));
    CHECK_THAT(m.a_w_m_per_s2, WithinRel(amplitude * gain / std::numbers::sqrt2, 1e-3));
    CHECK_THAT(m.vdv_m_per_s1_75, WithinRel(amplitude * gain * std::pow(3.0 * t_s / 8.0, 0.25), 0.01));
    CHECK_THAT(m.crest_factor, WithinRel(std::numbers::sqrt2, 0.01));
    CHECK_THAT(m.mtvv_m_per_s2, WithinRel(m.a_w_m_per_s2, 0.02));
    CHECK_THAT(m.mtvv_ratio, WithinRel(1.0, 0.02));
    CHECK_THAT(m.vdv_ratio, WithinRel(std::pow(3.0 / 8.0, 0.25) * std::sqrt(2.0), 0.01));
    CHECK_FALSE(m.additional_methods_advised);
  }
}

TEST_CASE("Wd weighting of a sine", "[analysis][iso2631]") {
  const double fs_hz = 1000.0;
  for (const TableValue& v : kWdTable) {
    INFO("Wd sine at " << v.f_hz << " Hz");
    const std::vector<double> x = test::Sine(1.0, v.f_hz, fs_hz, 30.0);
    const WeightedMetrics m = ComputeWeightedMetrics(x, fs_hz, Weighting::kWd, 10.0);
    CHECK_THAT(m.a_w_m_per_s2 * std::numbers::sqrt2, WithinRel(v.magnitude, 0.02));
  }
}

TEST_CASE("a gravity offset leaves no trace in the weighted signal", "[analysis][iso2631]") {
  const std::vector<double> a_w = ApplyWeighting(Weighting::kWk, std::vector<double>(5000, 9.81), 1000.0);
  REQUIRE(a_w.size() == 5000);
  for (const double v : a_w) CHECK_THAT(v, WithinAbs(0.0, 1e-12));
}

TEST_CASE("shocks advise the additional methods", "[analysis][iso2631]") {
  const double fs_hz = 1000.0;
  std::vector<double> x = test::Sine(0.1, 4.0, fs_hz, 60.0);
  // one half-second 4 Hz burst of 5 m/s² in the middle
  for (std::size_t i = 30000; i < 30500; ++i) x[i] *= 50.0;
  const WeightedMetrics m = ComputeWeightedMetrics(x, fs_hz, Weighting::kWk, 5.0);
  CHECK(m.mtvv_ratio > 1.5);
  CHECK(m.vdv_ratio > 1.75);
  CHECK(m.crest_factor > 9.0);
  CHECK(m.additional_methods_advised);
  CHECK(m.mtvv_m_per_s2 > m.a_w_m_per_s2);
}

TEST_CASE("running RMS", "[analysis][iso2631]") {
  const std::vector<double> constant(3000, -0.5);
  const std::vector<double> r = RunningRms(constant, 1000.0);
  REQUIRE(r.size() == 2001);
  for (const double v : r) CHECK_THAT(v, WithinRel(0.5, 1e-12));
  // shorter than τ: one window over everything
  const std::vector<double> short_run = RunningRms(std::vector<double>{3.0, 4.0}, 1000.0);
  REQUIRE(short_run.size() == 1);
  CHECK_THAT(short_run[0], WithinRel(std::sqrt(12.5), 1e-15));
  // a step: the window ramps from 0 to the full level over τ
  std::vector<double> step(2000, 0.0);
  for (std::size_t i = 1000; i < step.size(); ++i) step[i] = 1.0;
  const std::vector<double> ramp = RunningRms(step, 1000.0, 0.5);
  REQUIRE(ramp.size() == 1501);
  CHECK(ramp[500] == 0.0);
  CHECK_THAT(ramp[750], WithinRel(std::sqrt(0.5), 1e-12));
  CHECK_THAT(ramp[1000], WithinRel(1.0, 1e-12));
  CHECK_THROWS_AS(RunningRms(constant, 1000.0, 0.0), std::invalid_argument);
  CHECK_THROWS_AS(RunningRms(std::vector<double>{}, 1000.0), std::invalid_argument);
}

TEST_CASE("weighted metrics reject bad records", "[analysis][iso2631]") {
  const std::vector<double> x(1000, 0.0);
  CHECK_THROWS_AS(ComputeWeightedMetrics(std::vector<double>{}, 1000.0), std::invalid_argument);
  CHECK_THROWS_AS(ComputeWeightedMetrics(x, 100.0), std::invalid_argument);
  CHECK_THROWS_AS(ComputeWeightedMetrics(x, 1000.0, Weighting::kWk, 1.0), std::invalid_argument);
  const WeightedMetrics zero = ComputeWeightedMetrics(x, 1000.0);
  CHECK(zero.a_w_m_per_s2 == 0.0);
  CHECK(zero.crest_factor == 0.0);
  CHECK(zero.mtvv_ratio == 0.0);
  CHECK_FALSE(zero.additional_methods_advised);
  CHECK(zero.comfort_class == "not uncomfortable");
}

TEST_CASE("comfort class boundaries (ISO 2631-1 Annex C, lower-bound reading)", "[analysis][iso2631]") {
  CHECK(ComfortClass(0.0) == "not uncomfortable");
  CHECK(ComfortClass(0.3149) == "not uncomfortable");
  CHECK(ComfortClass(0.315) == "a little uncomfortable");
  CHECK(ComfortClass(0.4999) == "a little uncomfortable");
  CHECK(ComfortClass(0.5) == "fairly uncomfortable");
  CHECK(ComfortClass(0.7999) == "fairly uncomfortable");
  CHECK(ComfortClass(0.8) == "uncomfortable");
  CHECK(ComfortClass(1.2499) == "uncomfortable");
  CHECK(ComfortClass(1.25) == "very uncomfortable");
  CHECK(ComfortClass(1.9999) == "very uncomfortable");
  CHECK(ComfortClass(2.0) == "extremely uncomfortable");
  CHECK(ComfortClass(10.0) == "extremely uncomfortable");
  CHECK_THROWS_AS(ComfortClass(-0.1), std::invalid_argument);
  CHECK_THROWS_AS(ComfortClass(std::nan("")), std::invalid_argument);
}

TEST_CASE("the comfort class index counts the class boundaries reached", "[analysis][iso2631]") {
  CHECK(ComfortClassIndex(0.0) == 0);
  CHECK(ComfortClassIndex(0.3149) == 0);
  CHECK(ComfortClassIndex(0.315) == 1);
  CHECK(ComfortClassIndex(0.5) == 2);
  CHECK(ComfortClassIndex(0.8) == 3);
  CHECK(ComfortClassIndex(1.25) == 4);
  CHECK(ComfortClassIndex(2.0) == 5);
  CHECK(ComfortClassIndex(10.0) == 5);
  for (const double a_w : {0.1, 0.4, 0.6, 1.0, 1.5, 3.0}) {
    INFO("a_w " << a_w);
    CHECK(ComfortClassName(ComfortClassIndex(a_w)) == ComfortClass(a_w));
  }
  CHECK_THROWS_AS(ComfortClassIndex(-1.0), std::invalid_argument);
  CHECK_THROWS_AS(ComfortClassName(-1), std::invalid_argument);
  CHECK_THROWS_AS(ComfortClassName(6), std::invalid_argument);
}

TEST_CASE("SEAT is the seat-to-body ratio of a_w in percent", "[analysis][iso2631]") {
  CHECK_THAT(SeatEffectiveAmplitudeTransmissibility(0.45, 0.9), WithinRel(50.0, 1e-15));
  CHECK_THAT(SeatEffectiveAmplitudeTransmissibility(1.2, 1.0), WithinRel(120.0, 1e-15));
  CHECK(SeatEffectiveAmplitudeTransmissibility(1.0, 0.0) == 0.0);
}

TEST_CASE("weighted metrics are bitwise deterministic", "[analysis][iso2631]") {
  const double fs_hz = 1000.0;
  std::vector<double> x = test::Noise(1.0, 40000, 7);
  const std::vector<double> tone = test::Sine(0.5, 5.0, fs_hz, 40.0);
  for (std::size_t i = 0; i < x.size(); ++i) x[i] += tone[i];
  const WeightedMetrics a = ComputeWeightedMetrics(x, fs_hz, Weighting::kWk, 1.0);
  const WeightedMetrics b = ComputeWeightedMetrics(x, fs_hz, Weighting::kWk, 1.0);
  CHECK(a.a_w_m_per_s2 == b.a_w_m_per_s2);
  CHECK(a.mtvv_m_per_s2 == b.mtvv_m_per_s2);
  CHECK(a.vdv_m_per_s1_75 == b.vdv_m_per_s1_75);
  CHECK(a.crest_factor == b.crest_factor);
  CHECK(a.mtvv_ratio == b.mtvv_ratio);
  CHECK(a.vdv_ratio == b.vdv_ratio);
  CHECK(a.additional_methods_advised == b.additional_methods_advised);
  CHECK(a.comfort_class == b.comfort_class);
  CHECK(ApplyWeighting(Weighting::kWd, x, fs_hz) == ApplyWeighting(Weighting::kWd, x, fs_hz));
}

}  // namespace
}  // namespace seatbench::analysis
