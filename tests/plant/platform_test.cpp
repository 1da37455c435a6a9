// The seat on a test-rig platform (Base::kPlatform, docs/model.md §12.3): m_s ẍ = −F_susp − m_s a_p
// in stroke coordinates, the platform's displacement and velocity integrated from a_p.
#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>

#include "plant/quarter_seat_model.hpp"
#include "plant/reference_model.hpp"
#include "plant/rk4.hpp"

namespace seatbench::plant {
namespace {

using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;

TEST_CASE("platform: the seat row is the 1-DOF seat on a moving base, the platform follows a_p") {
  PlantParams p;
  const QuarterSeatModel model(p, {}, Base::kPlatform);
  State z;
  z << 0.01, -0.2, 0.003, 0.05, 0.0, 0.0;
  const double a_p = 1.7;
  AppliedForces f;
  f.stroke_force_n = 25.0;
  f.stroke_inertia_kg = 3.0;
  f.seat_force_n = -4.0;
  const State d = model.Derivative(z, a_p, f);
  const double x = z[kZs] - z[kZv];
  const double xd = z[kVs] - z[kVv];
  // (m_s + m_f) z̈_s = −(c_s ẋ + k_s x + F_d') + F_seat + m_f a_p  (F_d = F_d' + m_f ẍ, ẍ = z̈_s − a_p)
  const double expected = (-(p.c_s_n_s_per_m * xd + p.k_s_n_per_m * x + 25.0) - 4.0 + 3.0 * a_p) / (p.m_s_kg + 3.0);
  CHECK_THAT(d[kVs], WithinRel(expected, 1e-14));
  CHECK(d[kZs] == z[kVs]);
  CHECK(d[kZv] == z[kVv]);
  CHECK(d[kVv] == a_p);
  CHECK(d[kZt] == 0.0);
  CHECK(d[kVt] == 0.0);
  // the fluid inertia's reaction: ẍ = z̈_s − a_p, and F_d' + m_f ẍ is what the seat feels
  const double xdd = d[kVs] - d[kVv];
  CHECK_THAT(p.m_s_kg * d[kVs], WithinRel(-(p.c_s_n_s_per_m * xd + p.k_s_n_per_m * x + 25.0 + 3.0 * xdd) - 4.0, 1e-12));
}

TEST_CASE("platform: A and B agree with Derivative, and the modes are the seat's alone") {
  const PlantParams p;
  const QuarterSeatModel model(p, {}, Base::kPlatform);
  State z;
  z << 0.02, 0.1, -0.01, 0.3, 0.0, 0.0;
  AppliedForces f;
  f.stroke_force_n = 12.0;
  const double a_p = -0.8;
  Eigen::Vector2d u(12.0, a_p);
  const State linear = model.A() * z + model.B() * u;
  const State direct = model.Derivative(z, a_p, f);
  for (int i = 0; i < 6; ++i) CHECK_THAT(linear[i], WithinAbs(direct[i], 1e-12));
  // the modes are the seat's on a fixed base (m ẍ + c ẋ + k x = 0) plus four zeros (the
  // platform's integrators): the RK4 stability limit is that of the seat block alone
  Eigen::Matrix<double, 6, 6> seat_only = Eigen::Matrix<double, 6, 6>::Zero();
  seat_only(kZs, kVs) = 1.0;
  seat_only(kVs, kZs) = -p.k_s_n_per_m / p.m_s_kg;
  seat_only(kVs, kVs) = -p.c_s_n_s_per_m / p.m_s_kg;
  CHECK_THAT(MaxStableRk4Step(model.A()), WithinRel(MaxStableRk4Step(seat_only), 1e-9));
}

TEST_CASE("platform: steady sine transmissibility of the linear seat matches the closed form") {
  // m ẍ + c ẋ + k x = −m a_p with a_p = A sin ωt: |z̈_s / a_p| = √((k² + c²ω²) / ((k − mω²)² + c²ω²))
  PlantParams p;
  const QuarterSeatModel model(p, {}, Base::kPlatform);
  const double m = p.m_s_kg, k = p.k_s_n_per_m, c = p.c_s_n_s_per_m;
  for (const double f_hz : {0.8, 1.78, 4.0}) {
    const double w = 2.0 * std::numbers::pi * f_hz;
    const double amp = 1.0;
    const double dt = 1e-4;
    // start on the platform's own sine motion (velocity −A/ω cos ωt at t = 0) so it does not drift
    State z = State::Zero();
    z[kVv] = -amp / w;
    z[kVs] = -amp / w;
    const int periods = 40;
    const int steps = static_cast<int>(std::lround(periods / f_hz / dt));
    double peak = 0.0;
    for (int i = 0; i < steps; ++i) {
      const double t = i * dt;
      z = Rk4Step<6>(z, dt, [&](const State& s, double tau) {
        return model.Derivative(s, amp * std::sin(w * (t + tau)), {});
      });
      if (t > 0.5 * periods / f_hz) {
        peak = std::max(peak, std::abs(model.Derivative(z, amp * std::sin(w * (t + dt)), {})[kVs]));
      }
    }
    const double expected = std::sqrt((k * k + c * c * w * w) / ((k - m * w * w) * (k - m * w * w) + c * c * w * w));
    INFO("f = " << f_hz << " Hz");
    CHECK_THAT(peak / amp, WithinRel(expected, 2e-3));
  }
}

TEST_CASE("platform: the reference model's seat rides the same platform") {
  const PlantParams p;
  ReferenceParams rp;
  const ReferenceModel reference(p, rp, Base::kPlatform);
  State zr;
  zr << 0.01, 0.2, 0.0, 0.1, 0.0, 0.0;
  const State d = reference.Derivative(zr, 2.0);
  CHECK(d[kVv] == 2.0);
  CHECK(d[kVt] == 0.0);
  const double c_sh = reference.SkyhookCoefficient(zr);
  const double xd = zr[kVs] - zr[kVv];
  CHECK_THAT(d[kVs], WithinRel((-(p.c_s_n_s_per_m * xd + p.k_s_n_per_m * zr[kZs]) - c_sh * zr[kVs]) / p.m_s_kg, 1e-14));
  // the exact stepper of the held-c_sh linear model agrees with RK4 on the platform too
  const ReferenceStepper stepper(reference, 1e-3);
  const State exact = stepper.Step(zr, 2.0, 2.5, c_sh);
  const State rk4 = reference.Step(zr, 2.0, 2.5, 1e-3, c_sh);
  for (int i = 0; i < 6; ++i) CHECK_THAT(exact[i], WithinAbs(rk4[i], 1e-10));
}

}  // namespace
}  // namespace seatbench::plant
