// The switching function of the sliding-mode laws (sgn or sat(s/Φ), docs/model.md §5) and the
// Mamdani gain of fuzzy_smc (eq. 24, Assumed system of controllers/fuzzy_smc.hpp).
#include <catch2/catch.hpp>
#include <cmath>

#include "controllers/fuzzy_smc.hpp"
#include "controllers/tracking.hpp"

namespace seatbench::controllers {
namespace {

using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;

TEST_CASE("switching: sgn(s) and sat(s / boundary_layer)", "[switching]") {
  SwitchingParams sgn;
  CHECK(Switch(sgn, 0.5) == 1.0);
  CHECK(Switch(sgn, 1e-300) == 1.0);
  CHECK(Switch(sgn, -1e-300) == -1.0);
  CHECK(Switch(sgn, -7.0) == -1.0);
  CHECK(Switch(sgn, 0.0) == 0.0);

  SwitchingParams sat;
  sat.switching = SwitchingKind::kSaturation;
  sat.boundary_layer = 0.01;
  CHECK_THAT(Switch(sat, 0.005), WithinRel(0.5, 1e-15));
  CHECK_THAT(Switch(sat, -0.0025), WithinRel(-0.25, 1e-15));
  CHECK(Switch(sat, 0.0) == 0.0);
  CHECK(Switch(sat, 0.01) == 1.0);
  CHECK(Switch(sat, 0.02) == 1.0);
  CHECK(Switch(sat, -0.5) == -1.0);
  // odd, and continuous at the layer's edge
  for (const double s : {1e-4, 3e-3, 9.99e-3, 0.05}) {
    CHECK(Switch(sat, -s) == -Switch(sat, s));
  }
  CHECK_THAT(Switch(sat, 0.01 * (1.0 - 1e-12)), WithinAbs(1.0, 1e-11));
}

// centroid of one output triangle clipped at strength 1, on the 51-point grid over
// [0, ε_max] that the system uses: the lowest set VS (peak 0, foot ε_max/4) gives
//   Σ y_g μ(y_g) / Σ μ(y_g),  y_g = ε_max g / 50,  μ = 1 − y/(ε_max/4) for g = 0..12
double LowestSetCentroid(double epsilon_max) {
  double num = 0.0, den = 0.0;
  for (int g = 0; g <= 12; ++g) {
    const double y = epsilon_max * g / 50.0;
    const double mu = 1.0 - y / (epsilon_max / 4.0);
    num += y * mu;
    den += mu;
  }
  return num / den;
}

TEST_CASE("fuzzy gain: range, closed-form corners, monotone and symmetric", "[fuzzy]") {
  constexpr double kMax = 6.0;
  const FuzzyGain gain(kMax);

  SECTION("corners: one rule firing with strength 1") {
    // ZE, ZE → VS: centroid of the VS triangle on the grid (0.4615·ε_max/6; ε_max/12 in the
    // continuous limit)
    CHECK_THAT(gain.Evaluate(0.0, 0.0), WithinRel(LowestSetCentroid(kMax), 1e-12));
    // PB, PB (agree) → VL, the mirror image of VS on the symmetric grid
    CHECK_THAT(gain.Evaluate(1.0, 1.0), WithinRel(kMax - LowestSetCentroid(kMax), 1e-12));
    // PB, ZE → level 2, M: a symmetric triangle, centroid at its peak ε_max/2
    CHECK_THAT(gain.Evaluate(1.0, 0.0), WithinRel(kMax / 2.0, 1e-12));
    // PB, NB (disagree: moving towards the surface) → level 0
    CHECK_THAT(gain.Evaluate(1.0, -1.0), WithinRel(LowestSetCentroid(kMax), 1e-12));
    // inputs beyond ±1 saturate
    CHECK(gain.Evaluate(5.0, 3.0) == gain.Evaluate(1.0, 1.0));
  }

  SECTION("output within [0, eps_max] and symmetric in sign") {
    for (double s = -1.5; s <= 1.5; s += 0.0625) {
      for (double sd = -1.5; sd <= 1.5; sd += 0.0625) {
        INFO("s " << s << ", sdot " << sd);
        const double e = gain.Evaluate(s, sd);
        CHECK(e >= 0.0);
        CHECK(e <= kMax);
        CHECK_THAT(gain.Evaluate(-s, -sd), WithinAbs(e, 1e-12));
      }
    }
  }

  SECTION("larger |s| with s and sdot agreeing gives a larger gain") {
    for (const double sd : {0.0, 0.25, 0.5, 1.0}) {
      double previous = -1.0;
      for (double s = 0.0; s <= 1.0 + 1e-12; s += 0.05) {
        INFO("s " << s << ", sdot " << sd);
        const double e = gain.Evaluate(s, sd);
        CHECK(e >= previous - 1e-12);
        previous = e;
      }
      CHECK(gain.Evaluate(1.0, sd) > gain.Evaluate(0.0, sd));
    }
    // and larger |sdot| at a fixed s
    CHECK(gain.Evaluate(0.5, 1.0) > gain.Evaluate(0.5, 0.5));
    CHECK(gain.Evaluate(0.5, 0.5) > gain.Evaluate(0.5, 0.0));
  }

  SECTION("disagreeing signs (approaching the surface) give a smaller gain") {
    for (const double s : {0.25, 0.5, 1.0}) {
      for (const double sd : {0.25, 0.5, 1.0}) {
        INFO("s " << s << ", sdot " << sd);
        CHECK(gain.Evaluate(s, -sd) < gain.Evaluate(s, sd));
        CHECK(gain.Evaluate(-s, sd) < gain.Evaluate(-s, -sd));
      }
    }
  }

  SECTION("the output scales with eps_max") {
    const FuzzyGain doubled(2.0 * kMax);
    for (const double s : {-0.7, 0.0, 0.3, 1.0}) {
      CHECK_THAT(doubled.Evaluate(s, 0.4), WithinRel(2.0 * gain.Evaluate(s, 0.4), 1e-12));
    }
  }
}

}  // namespace
}  // namespace seatbench::controllers
