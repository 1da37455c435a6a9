#include "analysis/inference.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <stdexcept>
#include <vector>

namespace seatbench::analysis {
namespace {

using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;

TEST_CASE("Student t quantiles match the tables", "[analysis][inference]") {
  // two-sided 95 % critical values
  CHECK_THAT(StudentTQuantile(0.975, 1.0), WithinRel(12.706204736, 1e-8));
  CHECK_THAT(StudentTQuantile(0.975, 4.0), WithinRel(2.776445105, 1e-8));
  CHECK_THAT(StudentTQuantile(0.975, 30.0), WithinRel(2.042272456, 1e-8));
  CHECK_THAT(StudentTQuantile(0.025, 9.0), WithinRel(-2.262157163, 1e-8));
  // one degree of freedom is the Cauchy distribution: F(t) = 1/2 + atan(t)/π
  CHECK_THAT(StudentTCdf(0.7, 1.0), WithinRel(0.5 + std::atan(0.7) / M_PI, 1e-12));
  CHECK(StudentTCdf(0.0, 5.0) == 0.5);
}

TEST_CASE("95 % confidence interval of a known sample", "[analysis][inference]") {
  const std::vector<double> x{1.0, 2.0, 3.0, 4.0, 5.0};  // mean 3, s = √2.5
  const MeanInterval ci = MeanConfidenceInterval(x, 0.95);
  CHECK(ci.mean == 3.0);
  CHECK(ci.n == 5);
  CHECK_THAT(ci.half_width, WithinRel(2.776445105 * std::sqrt(2.5 / 5.0), 1e-8));
  CHECK_THAT(ci.lower, WithinRel(3.0 - ci.half_width, 1e-15));
  CHECK_THAT(ci.upper, WithinRel(3.0 + ci.half_width, 1e-15));
  const MeanInterval one = MeanConfidenceInterval(std::vector<double>{7.0});
  CHECK(one.mean == 7.0);
  CHECK(std::isnan(one.half_width));
  CHECK_THROWS_AS(MeanConfidenceInterval(std::vector<double>{}), std::invalid_argument);
}

TEST_CASE("paired t-test on a known sample", "[analysis][inference]") {
  // differences 1, 2, 3, 4, 5 → mean 3, se √0.5, t = 3/√0.5, 4 dof
  const std::vector<double> a{11.0, 12.0, 13.0, 14.0, 15.0};
  const std::vector<double> b{10.0, 10.0, 10.0, 10.0, 10.0};
  const PairedTest t = PairedTTest(a, b);
  CHECK(t.mean_difference == 3.0);
  CHECK_THAT(t.t, WithinRel(3.0 / std::sqrt(0.5), 1e-12));
  CHECK(t.dof == 4.0);
  // p = 2 (1 − F(4.2426, 4)) = 0.013236
  CHECK_THAT(t.p_value, WithinRel(0.0132356, 1e-4));
  CHECK(PairedTTest(b, b).p_value == 1.0);
  CHECK(PairedTTest(a, a).t == 0.0);
  CHECK_THROWS_AS(PairedTTest(a, std::vector<double>{1.0}), std::invalid_argument);
}

TEST_CASE("Holm adjustment keeps the input order and is monotone", "[analysis][inference]") {
  const std::vector<double> p{0.04, 0.01, 0.03, 0.20};
  const std::vector<double> adjusted = HolmAdjust(p);
  // sorted 0.01·4 = 0.04, 0.03·3 = 0.09, 0.04·2 = 0.08 → 0.09, 0.20·1 = 0.20
  REQUIRE(adjusted.size() == 4);
  CHECK_THAT(adjusted[1], WithinAbs(0.04, 1e-15));
  CHECK_THAT(adjusted[2], WithinAbs(0.09, 1e-15));
  CHECK_THAT(adjusted[0], WithinAbs(0.09, 1e-15));
  CHECK_THAT(adjusted[3], WithinAbs(0.20, 1e-15));
  CHECK(HolmAdjust(std::vector<double>{0.6, 0.7})[0] == 1.0);
}

TEST_CASE("quantiles interpolate between order statistics", "[analysis][inference]") {
  const std::vector<double> x{5.0, 1.0, 4.0, 2.0, 3.0};
  CHECK(Quantile(x, 0.0) == 1.0);
  CHECK(Quantile(x, 0.5) == 3.0);
  CHECK(Quantile(x, 1.0) == 5.0);
  CHECK_THAT(Quantile(x, 0.05), WithinRel(1.2, 1e-12));  // h = 0.2
  CHECK_THAT(Quantile(x, 0.95), WithinRel(4.8, 1e-12));
  CHECK(Quantile(std::vector<double>{7.0}, 0.3) == 7.0);
  CHECK_THROWS_AS(Quantile(std::vector<double>{}, 0.5), std::invalid_argument);
}

}  // namespace
}  // namespace seatbench::analysis
