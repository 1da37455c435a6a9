// The forward damper models (modified tanh, Bouc–Wen, Bingham): finite, dissipative over a
// sine cycle, more dissipative with voltage, force range at a state.
#include <catch2/catch.hpp>

#include "plant/rk4.hpp"
#include <cmath>
#include <numbers>

#include "damper/bingham_damper.hpp"
#include "damper/bouc_wen_damper.hpp"
#include "damper/mr_tanh_damper.hpp"
#include "damper/rig_synth.hpp"
#include "scenarios/rng.hpp"

namespace seatbench::damper {
namespace {

using Catch::Matchers::Contains;
using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;

// energy dissipated over the last whole cycle of a noise-free sine at voltage φ:
// ∮ F dx = ∫ F ẋ dt (trapezoid)
double CycleEnergyJ(const DamperModelParams& model, double phi_v, bool* finite) {
  scenarios::Rng rng(1);
  SynthExcitation e;
  e.amplitude_m = 0.01;
  e.frequency_hz = 2.0;
  e.duration_s = 1.0;  // two cycles after the warm-up
  e.sample_rate_hz = 4000.0;
  SynthVoltage v;
  v.levels_v = {phi_v};
  const RigSeries s = SynthesizeRig(model, e, v, SynthNoise{}, RandomSourceOf(rng));
  *finite = true;
  double energy = 0.0;
  const std::size_t first = s.size() / 2;
  for (std::size_t i = first; i + 1 < s.size(); ++i) {
    *finite = *finite && std::isfinite(s.force_n[i]);
    energy += 0.5 * (s.force_n[i] * s.xd_m_per_s[i] + s.force_n[i + 1] * s.xd_m_per_s[i + 1]) /
              e.sample_rate_hz;
  }
  return energy;
}

TEST_CASE("every forward model is finite and dissipates energy over a sine cycle",
          "[damper][forward_models]") {
  const auto model = GENERATE(DamperModelParams{MrDamperParams{}}, DamperModelParams{BoucWenParams{}},
                              DamperModelParams{BinghamParams{}});
  INFO("model " << ModelName(model));
  double previous = 0.0;
  for (const double phi : {0.0, 1.0, 2.0, 2.5}) {
    bool finite = false;
    const double energy = CycleEnergyJ(model, phi, &finite);
    INFO("phi " << phi << " V: " << energy << " J per cycle");
    CHECK(finite);
    CHECK(energy > 0.0);
    // a higher field dissipates more
    CHECK(energy > previous);
    previous = energy;
  }
}

TEST_CASE("Bingham dissipation over a sine has its closed form", "[damper][forward_models]") {
  // ∮ (f_c sgn ẋ + c ẋ) dx over x = A sin ωt: 4 f_c A + π c ω A²
  const BinghamParams p;
  bool finite = false;
  const double phi = 1.0;
  const double fc = p.fc0_n + p.fc1_n_per_v * phi;
  const double c = p.c00_n_s_per_m + p.c01_n_s_per_m_v * phi;
  const double a = 0.01, omega = 2 * std::numbers::pi * 2.0;
  const double expected = 4 * fc * a + std::numbers::pi * c * omega * a * a;
  CHECK_THAT(CycleEnergyJ(BinghamParams{}, phi, &finite), WithinRel(expected, 2e-3));
}

TEST_CASE("the force range brackets the force at every voltage", "[damper][forward_models]") {
  const MrTanhDamper tanh_damper(MrDamperParams{});
  const BoucWenDamper bouc_wen(BoucWenParams{});
  const BinghamDamper bingham(BinghamParams{});
  const BoucWenDamper::State state(2e-3, 1e-3, 1.0);
  for (const double xd : {-0.3, -0.01, 0.0, 0.004, 0.2}) {
    const double x = 0.005, xdd = -3.0;
    const ForceRange rt = tanh_damper.ForceRangeAt(x, xd, xdd);
    const ForceRange rb = bingham.ForceRangeAt(xd);
    const ForceRange rw = bouc_wen.ForceRangeAt(state, x, xd);
    for (int k = 0; k <= 100; ++k) {
      const double phi = 2.5 * k / 100;
      const double ft = tanh_damper.Force(phi, x, xd, xdd);
      CHECK(ft >= rt.min_n - 1e-9);
      CHECK(ft <= rt.max_n + 1e-9);
      const double fb = bingham.Force(phi, xd);
      CHECK(fb >= rb.min_n - 1e-9);
      CHECK(fb <= rb.max_n + 1e-9);
      BoucWenDamper::State at = state;
      at[2] = phi;
      const double fw = bouc_wen.Force(at, x, xd);
      CHECK(fw >= rw.min_n - 1e-9);
      CHECK(fw <= rw.max_n + 1e-9);
    }
    // the range is attained
    CHECK_THAT(rb.max_n - rb.min_n,
               WithinRel(std::abs(bingham.Force(2.5, xd) - bingham.Force(0.0, xd)), 1e-12));
  }
}

TEST_CASE("Bouc-Wen: the hysteresis variable stays bounded and RK4 has converged",
          "[damper][forward_models]") {
  BoucWenParams p;
  const BoucWenDamper fine_model([] {
    BoucWenParams q;
    q.max_substep_s = 2.5e-6;
    return q;
  }());
  const BoucWenDamper model(p);
  // |z| ≤ (A / (β + γ))^(1/n) from any rest start
  const double z_max = std::pow(p.a / (p.beta_per_m2 + p.gamma_per_m2), 1.0 / p.n);
  const double omega = 2 * std::numbers::pi * 4.0, amp = 0.02, dt = 1e-3;
  BoucWenDamper::State s = model.RestState(0.0, 2.0), s_fine = fine_model.RestState(0.0, 2.0);
  double max_diff = 0.0, max_force = 0.0;
  for (int k = 0; k < 500; ++k) {
    const double t = k * dt;
    auto kin = [&](double tau) {
      return std::pair{amp * std::sin(omega * (t + tau)), amp * omega * std::cos(omega * (t + tau))};
    };
    s = model.Step(s, dt, 2.0, kin);
    s_fine = fine_model.Step(s_fine, dt, 2.0, kin);
    CHECK(std::abs(s[0]) <= z_max * (1 + 1e-9));
    const auto [x, xd] = kin(dt);
    const double f = model.Force(s, x, xd);
    max_force = std::max(max_force, std::abs(f));
    max_diff = std::max(max_diff, std::abs(f - fine_model.Force(s_fine, x, xd)));
  }
  CHECK(max_diff < 1e-6 * max_force);
  // the voltage filter settles at the command
  CHECK_THAT(s[2], WithinAbs(2.0, 1e-12));
}

TEST_CASE("Bouc-Wen with n != 2: the plant's substep rule (h * FastestRate <= 1) matches a 100x finer RK4",
          "[damper][forward_models][bouc_wen]") {
  const double n = GENERATE(1.0, 1.5, 3.0, 4.0);
  BoucWenParams p;
  p.n = n;
  // the hysteresis loop keeps its size: (A/(γ+β))^(1/n) as at n = 2
  p.gamma_per_m2 = p.beta_per_m2 = 0.5 * p.a * std::pow(std::sqrt(p.a / 7.26e6), -n);
  BoucWenParams fine_p = p;
  fine_p.max_substep_s = 1e-6;
  const BoucWenDamper model(p), fine_model(fine_p);
  const double omega = 2 * std::numbers::pi * 4.0, amp = 0.02, dt = 1e-3;
  BoucWenDamper::State s = model.RestState(0.0, 2.0), s_fine = fine_model.RestState(0.0, 2.0);
  double max_diff = 0.0, max_force = 0.0;
  int most_parts = 1;
  for (int k = 0; k < 500; ++k) {
    const double t = k * dt;
    auto kin = [&](double tau) {
      return std::pair{amp * std::sin(omega * (t + tau)), amp * omega * std::cos(omega * (t + tau))};
    };
    const auto [x0, xd0] = kin(0.0);
    const int parts = std::max(1, static_cast<int>(std::ceil(dt * model.FastestRate(s, x0, xd0))));
    most_parts = std::max(most_parts, parts);
    const double h = dt / parts;
    for (int i = 0; i < parts; ++i) {
      s = plant::Rk4Step<3>(s, h, [&](const BoucWenDamper::State& q, double tau) {
        const auto [x, xd] = kin(i * h + tau);
        return model.Derivative(q, x, xd, 2.0);
      });
    }
    s_fine = fine_model.Step(s_fine, dt, 2.0, kin);
    const auto [x, xd] = kin(dt);
    const double f = model.Force(s, x, xd);
    max_force = std::max(max_force, std::abs(f));
    max_diff = std::max(max_diff, std::abs(f - fine_model.Force(s_fine, x, xd)));
  }
  INFO("n = " << n << ": up to " << most_parts << " parts per 1 ms, max diff " << max_diff << " N of " << max_force);
  CHECK(most_parts > 1);  // the rule splits
  CHECK(max_diff < 1e-3 * max_force);
}

TEST_CASE("Bouc-Wen command path: a second pole and a falling rate of its own", "[damper][forward_models][bouc_wen]") {
  // ẇ = −η2 (w − φ), u̇ = −η (u − w): from rest at 0 V, a step to 2 V gives the two-pole
  // response u = φ (1 − (η2 e^(−η t) − η e^(−η2 t)) / (η2 − η))
  BoucWenParams p;
  p.eta_per_s = 100.0;
  p.eta2_per_s = 300.0;
  p.max_substep_s = 1e-5;
  const BoucWenDamper two(p);
  const auto still = [](double) { return std::pair{0.0, 0.0}; };
  BoucWenDamper::State s = two.RestState(0.0, 0.0);
  double w = 0.0;
  const double t = 0.01;
  for (int k = 0; k < 10; ++k) s = two.Step(s, t / 10, 2.0, w, still);
  const double exact = 2.0 * (1.0 - (300.0 * std::exp(-100.0 * t) - 100.0 * std::exp(-300.0 * t)) / 200.0);
  CHECK_THAT(s[2], WithinRel(exact, 1e-6));
  CHECK_THAT(w, WithinRel(2.0 * (1.0 - std::exp(-300.0 * t)), 1e-12));
  // the field falls at eta_discharge_per_s and rises at eta_per_s
  p.eta2_per_s = 0.0;
  p.eta_discharge_per_s = 25.0;
  const BoucWenDamper dir(p);
  BoucWenDamper::State up = dir.RestState(0.0, 0.0), down = dir.RestState(0.0, 2.0);
  for (int k = 0; k < 10; ++k) {
    up = dir.Step(up, t / 10, 2.0, still);
    down = dir.Step(down, t / 10, 0.0, still);
  }
  CHECK_THAT(up[2], WithinRel(2.0 * (1.0 - std::exp(-100.0 * t)), 1e-6));
  CHECK_THAT(down[2], WithinRel(2.0 * std::exp(-25.0 * t), 1e-6));
}

TEST_CASE("model parameters are validated naming the field", "[damper][forward_models]") {
  BoucWenParams bw;
  bw.eta_per_s = 0.0;
  CHECK_THROWS_WITH(BoucWenDamper(bw), Contains("bouc_wen.eta_per_s"));
  BinghamParams bi;
  bi.fc1_n_per_v = -100.0;
  CHECK_THROWS_WITH(BinghamDamper(bi), Contains("Coulomb force"));
}

}  // namespace
}  // namespace seatbench::damper
