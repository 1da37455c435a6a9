#include "damper/inverse_model.hpp"

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

#include "scenarios/rng.hpp"

namespace seatbench::damper {
namespace {

using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;

constexpr double kInversePhiMax = 2.5;

// a fine scan of the forward force over [0, φ_max]
struct Scan {
  std::vector<double> phi;
  std::vector<double> force;
};

Scan ScanForce(const MrTanhDamper& damper, double x, double xd, double xdd, int n = 5000) {
  Scan s;
  for (int i = 0; i <= n; ++i) {
    const double phi = kInversePhiMax * i / n;
    s.phi.push_back(phi);
    s.force.push_back(damper.Force(phi, x, xd, xdd));
  }
  return s;
}

// number of crossings of the level f by the scanned force
int Crossings(const Scan& s, double f) {
  int n = 0;
  for (std::size_t i = 1; i < s.force.size(); ++i) {
    if ((s.force[i - 1] < f) != (s.force[i] < f)) ++n;
  }
  return n;
}

TEST_CASE("Exact inverse round trip: F(phi) at a random phi gives phi back", "[damper][inverse]") {
  const MrTanhDamper damper(MrDamperParams{});
  InverseModel inverse(damper, InverseKind::kExact);
  REQUIRE(inverse.kind() == InverseKind::kExact);
  scenarios::Rng rng(41);
  constexpr int kTrials = 20000;
  double worst_phi_error = 0.0;
  double worst_force_error = 0.0;
  int non_monotone = 0;
  for (int trial = 0; trial < kTrials; ++trial) {
    const double x = rng.Uniform(-0.03, 0.03);
    const double xd = rng.Uniform(-0.5, 0.5);
    const double xdd = rng.Uniform(-20.0, 20.0);
    const double phi_star = rng.Uniform(0.0, kInversePhiMax);
    const double f_star = damper.Force(phi_star, x, xd, xdd);
    const double phi = inverse.Voltage(f_star, x, xd, xdd);
    REQUIRE(phi >= 0.0);
    REQUIRE(phi <= kInversePhiMax);
    const double force_error = std::abs(damper.Force(phi, x, xd, xdd) - f_star);
    worst_force_error = std::max(worst_force_error, force_error);
    // the force need not be monotone in φ (k_d falls with φ while c_po and f_y rise): where the
    // level F* is crossed more than once another root is as good as φ*
    const double slope = (damper.Force(std::min(phi_star + 1e-4, kInversePhiMax), x, xd, xdd) -
                          damper.Force(std::max(phi_star - 1e-4, 0.0), x, xd, xdd));
    const bool unique = Crossings(ScanForce(damper, x, xd, xdd, 500), f_star) <= 1 &&
                        std::abs(slope) > 1e-6;
    if (unique) {
      INFO("x = " << x << ", xd = " << xd << ", xdd = " << xdd << ", phi* = " << phi_star
                  << ", phi = " << phi);
      worst_phi_error = std::max(worst_phi_error, std::abs(phi - phi_star));
      CHECK(std::abs(phi - phi_star) <= 1e-6);
    } else {
      ++non_monotone;
    }
    INFO("x = " << x << ", xd = " << xd << ", xdd = " << xdd << ", phi* = " << phi_star
                << ", phi = " << phi << ", force error " << force_error << " N");
    // the root tolerance 1e-7 V times a force slope of at most a few kN/V
    CHECK(force_error <= 1e-3);
  }
  // measured: worst |φ − φ*| = 5.0e-8 V where the root is unique, worst |F(φ) − F*| = 4.5e-5 N,
  // and 119 of the 20000 draws have several roots (or a flat force)
  INFO("worst |phi - phi*| = " << worst_phi_error << " V where the root is unique, worst |F(phi) - F*| = "
       << worst_force_error << " N, " << non_monotone << " draws with several roots");
  CHECK(worst_phi_error <= 1e-6);
  CHECK(non_monotone < kTrials / 20);
  // every F* is reachable by construction: no fallback
  CHECK(inverse.fallback_count() == 0);
  CHECK(inverse.call_count() == kTrials);
}

TEST_CASE("Exact inverse saturates out of reach and counts a fallback", "[damper][inverse]") {
  const MrTanhDamper damper(MrDamperParams{});
  InverseModel inverse(damper, InverseKind::kExact);
  SECTION("force rising with voltage (compression rate)") {
    const double x = 0.0, xd = 0.2, xdd = 0.0;
    const double f_lo = damper.Force(0.0, x, xd, xdd);
    const double f_hi = damper.Force(kInversePhiMax, x, xd, xdd);
    REQUIRE(f_hi > f_lo);
    CHECK(inverse.Voltage(f_hi + 100.0, x, xd, xdd) == kInversePhiMax);
    CHECK(inverse.fallback_count() == 1);
    CHECK(inverse.Voltage(f_lo - 100.0, x, xd, xdd) == 0.0);
    CHECK(inverse.fallback_count() == 2);
    // just inside the range: no fallback
    const double phi = inverse.Voltage(0.5 * (f_lo + f_hi), x, xd, xdd);
    CHECK(phi > 0.0);
    CHECK(phi < kInversePhiMax);
    CHECK(inverse.fallback_count() == 2);
    CHECK(inverse.call_count() == 3);
    inverse.ResetCounters();
    CHECK(inverse.fallback_count() == 0);
    CHECK(inverse.call_count() == 0);
  }
  SECTION("force falling with voltage (rebound rate)") {
    const double x = 0.0, xd = -0.2, xdd = 0.0;
    const double f_at_0 = damper.Force(0.0, x, xd, xdd);
    const double f_at_max = damper.Force(kInversePhiMax, x, xd, xdd);
    REQUIRE(f_at_max < f_at_0);
    // a pushing force is out of reach of a semi-active damper in rebound: minimum damping
    CHECK(inverse.Voltage(500.0, x, xd, xdd) == 0.0);
    CHECK(inverse.Voltage(f_at_max - 1000.0, x, xd, xdd) == kInversePhiMax);
    CHECK(inverse.fallback_count() == 2);
  }
}

TEST_CASE("Exact inverse where the force has an interior maximum in voltage",
          "[damper][inverse]") {
  // large stroke, creeping velocity: k_d x falls with φ, f_y tanh rises at low φ
  const MrTanhDamper damper(MrDamperParams{});
  const double x = 0.03, xd = 0.001, xdd = 0.0;
  const Scan s = ScanForce(damper, x, xd, xdd);
  const auto top = std::max_element(s.force.begin(), s.force.end());
  const double phi_top = s.phi[static_cast<std::size_t>(top - s.force.begin())];
  const double f_top = *top;
  INFO("interior maximum F = " << f_top << " N at phi = " << phi_top << " V; F(0) = "
                               << s.force.front() << ", F(2.5) = " << s.force.back());
  REQUIRE(phi_top > 0.1);
  REQUIRE(phi_top < kInversePhiMax - 0.1);
  InverseModel inverse(damper, InverseKind::kExact);
  SECTION("above the maximum: the closest voltage is the maximiser") {
    const double phi = inverse.Voltage(f_top + 5.0, x, xd, xdd);
    INFO("returned phi = " << phi << " V, F = " << damper.Force(phi, x, xd, xdd));
    CHECK(inverse.fallback_count() == 1);
    CHECK_THAT(damper.Force(phi, x, xd, xdd), WithinAbs(f_top, 1e-3));
  }
  SECTION("just below the maximum: both roots are reachable") {
    const double f_des = f_top - 0.05;
    REQUIRE(Crossings(s, f_des) == 2);
    const double phi = inverse.Voltage(f_des, x, xd, xdd);
    INFO("returned phi = " << phi << " V, F = " << damper.Force(phi, x, xd, xdd));
    CHECK(inverse.fallback_count() == 0);
    CHECK_THAT(damper.Force(phi, x, xd, xdd), WithinAbs(f_des, 1e-6));
  }
}

// eq. 34–36 taken literally, with the Table 1 numbers written out; the index reading of λ2
// puts λ2's own row coefficient inside each tanh
struct Quadratic {
  double a, b, c;
};

Quadratic PaperAbc(double f_des, double x, double xd, double xdd, double offset = 0.0) {
  const double sgn = xdd > 0.0 ? 1.0 : (xdd < 0.0 ? -1.0 : 0.0);
  const double v = xd + 1.6e-5 * sgn;
  return {-68.2 * x + 162.1 * xd - 0.2071 * xdd - 51.7 * std::tanh(v * -11.6907),
          -1156.5 * x + 711.0 * xd + 0.4785 * xdd + 439.7 * std::tanh(v * 11.1987),
          10236.7 * x + 871.9 * xd + 0.6638 * xdd + 134.8 * std::tanh(v * 137.7681) + offset -
              f_des};
}

double PaperRoot(const Quadratic& q) {
  return (-q.b + std::sqrt(q.b * q.b - 4.0 * q.a * q.c)) / (2.0 * q.a);
}

// eq. 7 at the ends of the range, with the Table 1 values evaluated by hand
double HandForce(bool at_max, double x, double xd, double xdd) {
  const double sgn = xdd > 0.0 ? 1.0 : (xdd < 0.0 ? -1.0 : 0.0);
  const double v = xd + 1.6e-5 * sgn;
  return at_max ? 6919.2 * x + 3662.525 * xd + 0.565675 * xdd + 910.925 * std::tanh(v * 92.697975)
                : 10236.7 * x + 871.9 * xd + 0.6638 * xdd + 134.8 * std::tanh(v * 137.7681);
}

double CloserEnd(double f_des, double x, double xd, double xdd) {
  return std::abs(HandForce(true, x, xd, xdd) - f_des) <
                 std::abs(HandForce(false, x, xd, xdd) - f_des)
             ? kInversePhiMax
             : 0.0;
}

TEST_CASE("LocalMin finds the minimum within its tolerance, stops early, and needs few evaluations",
          "[damper][inverse]") {
  const auto never = [](double) { return false; };
  SECTION("smooth: a shifted quartic well, far fewer evaluations than golden section") {
    int calls = 0;
    const auto f = [&](double x) {
      ++calls;
      return std::pow(x - 0.7312, 2) * (1.0 + 0.3 * x) + 0.1 * std::pow(x - 0.7312, 4);
    };
    const Minimum m = LocalMin(f, 0.0, 2.5, 1e-7, never);
    CHECK_THAT(m.x, WithinAbs(0.7312, 1e-7));
    // golden section needs log(2.5/1e-7)/log(1.618) + 2 = 37 evaluations
    CHECK(calls <= 15);
  }
  SECTION("a kink (|x - c|): golden-section steps still reach the tolerance") {
    const Minimum m = LocalMin([](double x) { return std::abs(x - 1.234567); }, 0.0, 2.5, 1e-7, never);
    CHECK_THAT(m.x, WithinAbs(1.234567, 1e-7));
  }
  SECTION("at an end of the interval") {
    const Minimum m = LocalMin([](double x) { return x; }, 0.5, 1.0, 1e-7, never);
    CHECK_THAT(m.x, WithinAbs(0.5, 1e-7));
  }
  SECTION("stop returns the first point that satisfies it") {
    const Minimum m = LocalMin([](double x) { return std::pow(x - 2.0, 2) - 0.25; }, 0.0, 2.5, 1e-7,
                               [](double v) { return v <= 0.0; });
    CHECK(m.f <= 0.0);
    CHECK(std::abs(m.x - 2.0) <= 0.5);
  }
}

TEST_CASE("paper_quadratic inverse is eq. 34-36 taken literally", "[damper][inverse]") {
  const MrTanhDamper damper(MrDamperParams{});
  InverseModel inverse(damper, InverseKind::kPaperQuadratic);
  struct Case {
    double f_des, x, xd, xdd, phi;  // phi: the root, computed with the same formulas offline
  };
  const Case cases[] = {
      {600.0, 0.005, 0.1, 2.0, 0.704159},
      {800.0, 0.0, 0.2, 0.0, 0.771485},
      {800.0, -0.01, 0.05, -3.0, 2.09947},
  };
  for (const Case& k : cases) {
    const Quadratic q = PaperAbc(k.f_des, k.x, k.xd, k.xdd);
    const double expected = PaperRoot(q);
    INFO("F = " << k.f_des << ", x = " << k.x << ", xd = " << k.xd << ", xdd = " << k.xdd
                << ": a = " << q.a << ", b = " << q.b << ", c = " << q.c);
    CHECK_THAT(expected, WithinAbs(k.phi, 1e-5));
    CHECK_THAT(inverse.Voltage(k.f_des, k.x, k.xd, k.xdd), WithinRel(expected, 1e-12));
  }
  CHECK(inverse.fallback_count() == 0);
  // the first case by hand: a = −0.341 + 16.21 − 0.4142 + 51.7 tanh(0.100016 · 11.6907)
  const Quadratic q = PaperAbc(600.0, 0.005, 0.1, 2.0);
  CHECK_THAT(q.a, WithinRel(58.0574, 1e-5));
  CHECK_THAT(q.b, WithinRel(421.37, 1e-5));
  CHECK_THAT(q.c, WithinRel(-325.499, 1e-5));

  SECTION("the offset force enters c") {
    MrDamperParams p;
    p.include_offset_force = true;
    InverseModel with_offset(MrTanhDamper(p), InverseKind::kPaperQuadratic);
    const double phi = with_offset.Voltage(680.0, 0.005, 0.1, 2.0);
    CHECK_THAT(phi, WithinRel(PaperRoot(PaperAbc(680.0, 0.005, 0.1, 2.0, 80.0)), 1e-12));
    CHECK_THAT(phi, WithinRel(inverse.Voltage(600.0, 0.005, 0.1, 2.0), 1e-12));
  }
}

TEST_CASE("paper_quadratic degenerate cases fall back to the closer end", "[damper][inverse]") {
  const MrTanhDamper damper(MrDamperParams{});
  InverseModel inverse(damper, InverseKind::kPaperQuadratic);
  struct Case {
    const char* what;
    double f_des, x, xd, xdd;
  };
  const Case cases[] = {
      {"negative discriminant", 800.0, 0.01, -0.1, 1.0},
      {"root below 0 V, other end", -2000.0, 0.01, -0.1, 1.0},
      {"root below 0 V", 200.0, 0.005, 0.1, 2.0},
      {"root below 0 V, pulling", -300.0, 0.0, 0.2, 0.0},
      {"root above phi_max", 1000.0, -0.01, 0.05, -3.0},
      {"a = 0: stroke at rest", 100.0, 0.0, 0.0, 0.0},
  };
  std::int64_t expected_fallbacks = 0;
  for (const Case& k : cases) {
    const Quadratic q = PaperAbc(k.f_des, k.x, k.xd, k.xdd);
    const double disc = q.b * q.b - 4.0 * q.a * q.c;
    INFO(k.what << ": a = " << q.a << ", b = " << q.b << ", c = " << q.c << ", disc = " << disc);
    // the case is what it claims
    const bool degenerate = q.a == 0.0 || disc < 0.0 || PaperRoot(q) < 0.0 ||
                            PaperRoot(q) > kInversePhiMax;
    REQUIRE(degenerate);
    const double phi = inverse.Voltage(k.f_des, k.x, k.xd, k.xdd);
    ++expected_fallbacks;
    CHECK(phi == CloserEnd(k.f_des, k.x, k.xd, k.xdd));
    CHECK(inverse.fallback_count() == expected_fallbacks);
  }
  // both ends are chosen at least once
  CHECK(CloserEnd(800.0, 0.01, -0.1, 1.0) != CloserEnd(-2000.0, 0.01, -0.1, 1.0));
  CHECK(inverse.call_count() == expected_fallbacks);
}

TEST_CASE("Inverse kinds have their registry names", "[damper][inverse]") {
  CHECK(plant::EnumToString(InverseKind::kExact) == "exact");
  CHECK(plant::EnumToString(InverseKind::kPaperQuadratic) == "paper_quadratic");
  InverseKind k = InverseKind::kExact;
  CHECK(plant::EnumFromString("paper_quadratic", k));
  CHECK(k == InverseKind::kPaperQuadratic);
  CHECK_FALSE(plant::EnumFromString("quadratic", k));
}

}  // namespace
}  // namespace seatbench::damper
