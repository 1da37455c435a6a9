#include "damper/mr_tanh_damper.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "scenarios/rng.hpp"

namespace seatbench::damper {
namespace {

using Catch::Matchers::Contains;
using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;

// eq. 7 written out from given coefficients
double Eq7(double k_d, double c_po, double m_f, double f_y, double lambda2, double offset,
           double x, double xd, double xdd) {
  const double sgn = xdd > 0.0 ? 1.0 : (xdd < 0.0 ? -1.0 : 0.0);
  return offset + k_d * x + c_po * xd + m_f * xdd + f_y * std::tanh((xd + 1.6e-5 * sgn) * lambda2);
}

TEST_CASE("Coefficients at 0 V and 2.5 V equal Table 1", "[damper][forward]") {
  const MrTanhDamper damper(MrDamperParams{});
  SECTION("0 V: the constant terms") {
    const TanhCoefficients c = damper.At(0.0);
    CHECK_THAT(c.k_d_n_per_m, WithinRel(10236.7, 1e-14));
    CHECK_THAT(c.c_po_n_s_per_m, WithinRel(871.9, 1e-14));
    CHECK_THAT(c.m_f_kg, WithinRel(0.6638, 1e-14));
    CHECK_THAT(c.f_y_n, WithinRel(134.8, 1e-14));
    CHECK_THAT(c.lambda2_s_per_m, WithinRel(137.7681, 1e-14));
  }
  SECTION("2.5 V") {
    const TanhCoefficients c = damper.At(2.5);
    // k_d = −68.2·6.25 − 1156.5·2.5 + 10236.7 = −426.25 − 2891.25 + 10236.7
    CHECK_THAT(c.k_d_n_per_m, WithinRel(6919.2, 1e-12));
    // c_po = 162.1·6.25 + 711.0·2.5 + 871.9 = 1013.125 + 1777.5 + 871.9
    CHECK_THAT(c.c_po_n_s_per_m, WithinRel(3662.525, 1e-12));
    // m_f = −0.2071·6.25 + 0.4785·2.5 + 0.6638 = −1.294375 + 1.19625 + 0.6638
    CHECK_THAT(c.m_f_kg, WithinRel(0.565675, 1e-12));
    // f_y = −51.7·6.25 + 439.7·2.5 + 134.8 = −323.125 + 1099.25 + 134.8
    CHECK_THAT(c.f_y_n, WithinRel(910.925, 1e-12));
    // λ2 = −11.6907·6.25 + 11.1987·2.5 + 137.7681 = −73.066875 + 27.99675 + 137.7681
    CHECK_THAT(c.lambda2_s_per_m, WithinRel(92.697975, 1e-12));
  }
  SECTION("1 V: the sum of each row") {
    const TanhCoefficients c = damper.At(1.0);
    CHECK_THAT(c.k_d_n_per_m, WithinRel(-68.2 - 1156.5 + 10236.7, 1e-12));
    CHECK_THAT(c.c_po_n_s_per_m, WithinRel(162.1 + 711.0 + 871.9, 1e-12));
    CHECK_THAT(c.m_f_kg, WithinRel(-0.2071 + 0.4785 + 0.6638, 1e-12));
    CHECK_THAT(c.f_y_n, WithinRel(-51.7 + 439.7 + 134.8, 1e-12));
    CHECK_THAT(c.lambda2_s_per_m, WithinRel(-11.6907 + 11.1987 + 137.7681, 1e-12));
  }
  CHECK(damper.params().lambda1_m_per_s == 1.6e-5);
  CHECK(damper.params().f0_n == 80.0);
  CHECK(damper.phi_max_v() == 2.5);
  CHECK_FALSE(damper.params().include_offset_force);
}

TEST_CASE("Force is eq. 7", "[damper][forward]") {
  const MrTanhDamper damper(MrDamperParams{});
  SECTION("hand cases at 0 V and 2.5 V") {
    struct Case {
      double x, xd, xdd;
    };
    const Case cases[] = {{0.01, 0.1, 2.0},   {-0.02, 0.3, -5.0}, {0.005, -0.002, 1.0},
                          {0.0, 1e-5, -3.0},  {0.0, 0.0, 0.0},    {-0.01, -0.5, 0.0}};
    for (const Case& s : cases) {
      INFO("x = " << s.x << ", xd = " << s.xd << ", xdd = " << s.xdd);
      CHECK_THAT(damper.Force(0.0, s.x, s.xd, s.xdd),
                 WithinRel(Eq7(10236.7, 871.9, 0.6638, 134.8, 137.7681, 0.0, s.x, s.xd, s.xdd),
                           1e-12));
      CHECK_THAT(damper.Force(2.5, s.x, s.xd, s.xdd),
                 WithinRel(Eq7(6919.2, 3662.525, 0.565675, 910.925, 92.697975, 0.0, s.x, s.xd,
                               s.xdd),
                           1e-12));
    }
    // at rest the force is zero (no offset) and the sgn(0) = 0 branch adds no λ1
    CHECK(damper.Force(1.3, 0.0, 0.0, 0.0) == 0.0);
  }
  SECTION("random voltages and strokes") {
    scenarios::Rng rng(31);
    for (int trial = 0; trial < 500; ++trial) {
      const double phi = rng.Uniform(0.0, 2.5);
      const double x = rng.Uniform(-0.03, 0.03);
      const double xd = rng.Uniform(-0.5, 0.5);
      const double xdd = rng.Uniform(-20.0, 20.0);
      const double p2 = phi * phi;
      const double expected =
          Eq7(-68.2 * p2 - 1156.5 * phi + 10236.7, 162.1 * p2 + 711.0 * phi + 871.9,
              -0.2071 * p2 + 0.4785 * phi + 0.6638, -51.7 * p2 + 439.7 * phi + 134.8,
              -11.6907 * p2 + 11.1987 * phi + 137.7681, 0.0, x, xd, xdd);
      const double scale = 1e4 * std::abs(x) + 4e3 * std::abs(xd) + std::abs(xdd) + 1e3;
      CHECK_THAT(damper.Force(phi, x, xd, xdd), WithinAbs(expected, 1e-12 * scale));
      // the part without inertia, with the accel sign passed in, completes Force
      const TanhCoefficients c = damper.At(phi);
      CHECK_THAT(damper.ForceWithoutInertia(c, x, xd, MrTanhDamper::Sign(xdd)) + c.m_f_kg * xdd,
                 WithinAbs(damper.Force(phi, x, xd, xdd), 1e-12 * scale));
    }
  }
  SECTION("lambda1 shifts the tanh by the acceleration sign") {
    // at ẋ = 0 the tanh term is f_y tanh(±λ1 λ2): ±0.2976 N at 0 V
    const double f_up = damper.Force(0.0, 0.0, 0.0, 1e-9);
    const double f_down = damper.Force(0.0, 0.0, 0.0, -1e-9);
    CHECK_THAT(f_up, WithinRel(134.8 * std::tanh(1.6e-5 * 137.7681) + 0.6638e-9, 1e-9));
    CHECK_THAT(f_down, WithinRel(-f_up, 1e-6));
  }
}

TEST_CASE("include_offset_force adds f0 = 80 N", "[damper][forward]") {
  MrDamperParams p;
  const MrTanhDamper without(p);
  p.include_offset_force = true;
  const MrTanhDamper with(p);
  scenarios::Rng rng(32);
  for (int trial = 0; trial < 100; ++trial) {
    const double phi = rng.Uniform(0.0, 2.5);
    const double x = rng.Uniform(-0.03, 0.03);
    const double xd = rng.Uniform(-0.5, 0.5);
    const double xdd = rng.Uniform(-20.0, 20.0);
    CHECK_THAT(with.Force(phi, x, xd, xdd) - without.Force(phi, x, xd, xdd),
               WithinAbs(80.0, 1e-10));
  }
  CHECK(with.Force(0.0, 0.0, 0.0, 0.0) == 80.0);
}

// ∮ F dx over one cycle of x = X sin ωt, by the trapezoidal rule on ∫ F ẋ dt
double CycleWork(const MrTanhDamper& damper, double phi, double amplitude_m, double freq_hz) {
  constexpr int kSteps = 20000;
  const double omega = 2.0 * std::numbers::pi * freq_hz;
  const double period = 1.0 / freq_hz;
  const double h = period / kSteps;
  double work = 0.0;
  for (int i = 0; i < kSteps; ++i) {
    // midpoint rule: accurate for the periodic integrand
    const double t = (i + 0.5) * h;
    const double x = amplitude_m * std::sin(omega * t);
    const double xd = amplitude_m * omega * std::cos(omega * t);
    const double xdd = -amplitude_m * omega * omega * std::sin(omega * t);
    work += damper.Force(phi, x, xd, xdd) * xd * h;
  }
  return work;
}

TEST_CASE("The damper dissipates over a sine stroke cycle", "[damper][forward]") {
  const MrTanhDamper damper(MrDamperParams{});
  // spring (k_d x) and inertia (m_f ẍ) do no work over a cycle; the viscous part does
  // π c_po ω X², and the tanh part at most 4 f_y X (a Coulomb friction of f_y)
  for (const double amplitude : {0.002, 0.01, 0.03}) {
    for (const double freq : {0.5, 2.0, 8.0}) {
      double previous = 0.0;
      for (const double phi : {0.0, 0.5, 1.0, 1.5, 2.0, 2.5}) {
        const TanhCoefficients c = damper.At(phi);
        const double work = CycleWork(damper, phi, amplitude, freq);
        const double viscous = std::numbers::pi * c.c_po_n_s_per_m * 2.0 * std::numbers::pi *
                               freq * amplitude * amplitude;
        INFO("X = " << amplitude << " m, f = " << freq << " Hz, phi = " << phi
                    << " V: cycle work " << work << " J, viscous part " << viscous << " J");
        CHECK(work > 0.0);
        CHECK(work > viscous);
        CHECK(work <= viscous + 4.0 * c.f_y_n * amplitude * (1.0 + 1e-9));
        // once the tanh is saturated, more voltage gives more damping (c_po and f_y rise with
        // φ over [0, 2.5] V). Not below: the pre-yield slope f_y λ2 peaks near 2 V because
        // λ2 falls, so at creeping speeds 2.5 V dissipates less than 2 V (3.22 J vs 3.34 J at
        // X = 2 mm, 0.5 Hz).
        if (amplitude * 2.0 * std::numbers::pi * freq >= 0.1) CHECK(work > previous);
        previous = work;
      }
    }
  }
}

TEST_CASE("MrDamperParams validation", "[damper][params]") {
  CHECK_NOTHROW(MrTanhDamper(MrDamperParams{}));
  SECTION("phi_max_v must be positive") {
    for (const double phi_max : {0.0, -1.0}) {
      MrDamperParams p;
      p.phi_max_v = phi_max;
      CHECK_THROWS_AS(MrTanhDamper(p), std::invalid_argument);
      CHECK_THROWS_WITH(MrTanhDamper(p), Contains("damper.phi_max_v") && Contains("(0, 24]"));
    }
  }
  SECTION("lambda1 must not be negative") {
    MrDamperParams p;
    p.lambda1_m_per_s = -1e-5;
    CHECK_THROWS_WITH(MrTanhDamper(p), Contains("lambda1_m_per_s"));
  }
  SECTION("non-finite coefficient") {
    MrDamperParams p;
    p.kd1_n_per_m_v = std::nan("");
    CHECK_THROWS_WITH(MrTanhDamper(p), Contains("kd1_n_per_m_v"));
  }
  SECTION("coefficients that turn negative inside [0, phi_max]") {
    MrDamperParams p;
    // c_po(φ) = −711 φ + 871.9: positive at 0 V, c_po(2.5) = −905.6
    p.cpo1_n_s_per_m_v = -711.0;
    p.cpo2_n_s_per_m_v2 = 0.0;
    CHECK_THROWS_AS(MrTanhDamper(p), std::invalid_argument);
    CHECK_THROWS_WITH(MrTanhDamper(p), Contains("c_po") && Contains("phi_max_v"));

    p = MrDamperParams{};
    p.mf2_kg_per_v2 = -0.5;  // m_f(2.5) = −3.125 + 1.196 + 0.664 < 0
    CHECK_THROWS_WITH(MrTanhDamper(p), Contains("m_f"));

    p = MrDamperParams{};
    p.fy0_n = -1.0;  // negative at 0 V already
    CHECK_THROWS_WITH(MrTanhDamper(p), Contains("f_y") && Contains("phi = 0 V"));

    p = MrDamperParams{};
    p.lambda2_2_s_per_m_v2 = -30.0;  // λ2(2.5) = −187.5 + 28.0 + 137.8 < 0
    CHECK_THROWS_WITH(MrTanhDamper(p), Contains("lambda2"));

    // the same curve is fine if the range stops before it turns negative
    p.phi_max_v = 2.0;  // λ2(2) = −120 + 22.4 + 137.8 > 0
    CHECK_NOTHROW(MrTanhDamper(p));
  }
  SECTION("a dip below zero between the validator's samples is caught") {
    // c_po(φ) = 1000 (φ − 1.2345)² − 0.1: negative only for |φ − 1.2345| < 0.01 V
    MrDamperParams p;
    p.cpo2_n_s_per_m_v2 = 1000.0;
    p.cpo1_n_s_per_m_v = -2.0 * 1000.0 * 1.2345;
    p.cpo0_n_s_per_m = 1000.0 * 1.2345 * 1.2345 - 0.1;
    CHECK_THROWS_WITH(MrTanhDamper(p), Contains("c_po"));
  }
}

TEST_CASE("damper::Tanh is within 3e-16 of tanh everywhere, odd, and saturates", "[damper][forward]") {
  // long double tanh as the reference (64-bit mantissa on x86-64)
  double worst = 0.0;
  double worst_at = 0.0;
  for (int i = -200000; i <= 200000; ++i) {
    // dense near 0 (where the formula cancels) and out to ±25 (beyond the ±1 cut)
    const double y = 25.0 * std::pow(static_cast<double>(i) / 200000.0, 3);
    const auto err = static_cast<double>(
        std::abs(static_cast<long double>(Tanh(y)) - std::tanh(static_cast<long double>(y))));
    if (err > worst) {
      worst = err;
      worst_at = y;
    }
    REQUIRE(Tanh(-y) == -Tanh(y));
  }
  INFO("worst absolute error " << worst << " at y = " << worst_at);
  CHECK(worst <= 3e-16);
  CHECK(Tanh(0.0) == 0.0);
  CHECK(Tanh(19.5) == 1.0);
  CHECK(Tanh(-std::numeric_limits<double>::infinity()) == -1.0);
  CHECK(std::isnan(Tanh(std::numeric_limits<double>::quiet_NaN())));
}

}  // namespace
}  // namespace seatbench::damper
