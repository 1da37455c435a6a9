#pragma once
// Modified Bouc–Wen MR damper (Spencer, Dyke, Sain & Carlson 1997; docs/model.md §3.3):
//   F  = c1 ẏ + k1 (x − x0)
//   ż  = −γ |ẋ − ẏ| z |z|^(n−1) − β (ẋ − ẏ) |z|^n + A (ẋ − ẏ)
//   ẏ  = (α z + c0 ẋ + k0 (x − y)) / (c0 + c1)
//   α = αa + αb u,  c1 = c1a + c1b u,  c0 = c0a + c0b u,  u̇ = −η± (u − w)
// with x the stroke, φ the command voltage and the internal state (z, y, u). The field u
// follows w: the command itself (w = φ), or behind a second pole ẇ = −η2 (w − φ) (current
// driver and coil, η2 = eta2_per_s > 0); it rises at η+ = eta_per_s and falls at
// η− = eta_discharge_per_s (the same when 0). Values are the
// SI conversions of the commonly cited table (Assumed until checked against the original).
// The state is integrated by RK4: Derivative()/Force() let a plant loop carry the state in
// its own integrator, Step() integrates it standalone (synthetic rig data).
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <utility>

#include "damper/force_range.hpp"
#include "plant/parameter.hpp"
#include "plant/rk4.hpp"

namespace seatbench::damper {

struct BoucWenParams {
  double c0a_n_s_per_m = 2100.0;
  double c0b_n_s_per_m_v = 350.0;
  double k0_n_per_m = 4690.0;
  double c1a_n_s_per_m = 28300.0;
  double c1b_n_s_per_m_v = 295.0;
  double k1_n_per_m = 500.0;
  double x0_m = 0.143;
  double alpha_a_n_per_m = 14000.0;
  double alpha_b_n_per_m_v = 69500.0;
  double gamma_per_m2 = 3.63e6;
  double beta_per_m2 = 3.63e6;
  double a = 301.0;
  double n = 2.0;
  double eta_per_s = 190.0;
  double eta_discharge_per_s = 0.0;  // 0: eta_per_s
  double eta2_per_s = 0.0;           // 0: no second pole
  double phi_max_v = 2.5;
  // longest RK4 substep of Step(); the hysteresis variable's rate ≈ 2(γ+β)|ẋ−ẏ||z|, up to
  // ~1e5 1/s at 1 m/s with these values, needs ≤ 2.8e-5 s
  double max_substep_s = 1e-5;

  template <class V>
  void VisitFields(V& v) {
    using plant::FieldMeta;
    using plant::kInf;
    constexpr auto A = plant::Provenance::kAssumed;
    auto pos = [](std::string_view unit, std::string_view doc) {
      return FieldMeta{.unit = unit, .provenance = plant::Provenance::kAssumed, .min = 0.0, .max = kInf, .doc = doc};
    };
    v("c0a_n_s_per_m", c0a_n_s_per_m, pos("N*s/m", "viscous damping at large velocity, 0 V"));
    v("c0b_n_s_per_m_v", c0b_n_s_per_m_v, pos("N*s/(m*V)", "its voltage slope"));
    v("k0_n_per_m", k0_n_per_m, pos("N/m", "stiffness at large velocity"));
    v("c1a_n_s_per_m", c1a_n_s_per_m,
      FieldMeta{.unit = "N*s/m", .provenance = A, .min = 0.0, .max = kInf, .min_open = true, .doc = "low-velocity roll-off damping, 0 V"});
    v("c1b_n_s_per_m_v", c1b_n_s_per_m_v, pos("N*s/(m*V)", "its voltage slope"));
    v("k1_n_per_m", k1_n_per_m, pos("N/m", "accumulator stiffness"));
    v("x0_m", x0_m, FieldMeta{.unit = "m", .provenance = A, .min = -kInf, .max = kInf, .doc = "accumulator initial displacement"});
    v("alpha_a_n_per_m", alpha_a_n_per_m, pos("N/m", "Bouc-Wen gain, 0 V"));
    v("alpha_b_n_per_m_v", alpha_b_n_per_m_v, pos("N/(m*V)", "its voltage slope"));
    v("gamma_per_m2", gamma_per_m2, pos("1/m^2", "hysteresis shape gamma"));
    v("beta_per_m2", beta_per_m2, pos("1/m^2", "hysteresis shape beta"));
    v("a", a, pos("", "hysteresis gain A"));
    v("n", n, FieldMeta{.unit = "", .provenance = A, .min = 1.0, .max = 10.0, .doc = "hysteresis exponent"});
    v("eta_per_s", eta_per_s,
      FieldMeta{.unit = "1/s", .provenance = A, .min = 0.0, .max = kInf, .min_open = true,
                .doc = "voltage filter rate (while the field rises, when eta_discharge_per_s is set)"});
    v("eta_discharge_per_s", eta_discharge_per_s,
      FieldMeta{.unit = "1/s", .provenance = A, .min = 0.0, .max = kInf,
                .doc = "voltage filter rate while the field falls (0: eta_per_s)"});
    v("eta2_per_s", eta2_per_s,
      FieldMeta{.unit = "1/s", .provenance = A, .min = 0.0, .max = kInf,
                .doc = "second command pole dw/dt = -eta2 (w - phi) before the filter (0: none)"});
    v("phi_max_v", phi_max_v, FieldMeta{.unit = "V", .provenance = A, .min = 0.0, .max = 24.0, .min_open = true, .doc = "highest command voltage"});
    v("max_substep_s", max_substep_s,
      FieldMeta{.unit = "s", .provenance = A, .min = 0.0, .max = 1e-3, .min_open = true, .doc = "longest RK4 substep of the standalone integrator"});
  }
  void Validate() const;
};

class BoucWenDamper {
 public:
  // internal state [z_m, y_m, u_v]: Bouc–Wen variable, internal displacement, filtered voltage
  using State = Eigen::Vector3d;

  // validates the parameters (throws std::invalid_argument)
  explicit BoucWenDamper(const BoucWenParams& params);
  const BoucWenParams& params() const { return p_; }

  // at rest at stroke x with the voltage filter settled at φ
  State RestState(double x_m, double phi_v) const noexcept { return State(0.0, x_m, phi_v); }

  // d(state)/dt at stroke x, ẋ and the voltage w the field follows (the command φ, or the
  // second pole's output)
  State Derivative(const State& s, double x_m, double xd_m_per_s, double w_v) const noexcept {
    const double ydot = InternalVelocity(s, s[2], x_m, xd_m_per_s);
    const double rel = xd_m_per_s - ydot;
    const double z = s[0];
    const double az = std::abs(z);
    const double zn1 = p_.n == 2.0 ? az : std::pow(az, p_.n - 1.0);
    const double zdot = -p_.gamma_per_m2 * std::abs(rel) * z * zn1 - p_.beta_per_m2 * rel * zn1 * az +
                        p_.a * rel;
    const double eta = w_v < s[2] ? eta_down_ : p_.eta_per_s;
    return State(zdot, ydot, -eta * (s[2] - w_v));
  }

  // the second pole's output at tau after w0 with the command φ held (exact); φ without it
  double CommandStage(double w0_v, double phi_v, double tau_s) const noexcept {
    return p_.eta2_per_s > 0.0 ? phi_v + (w0_v - phi_v) * std::exp(-p_.eta2_per_s * tau_s) : phi_v;
  }

  // the force resisting the stroke (includes the accumulator preload −k1·x0)
  double Force(const State& s, double x_m, double xd_m_per_s) const noexcept {
    return ForceAt(s, s[2], x_m, xd_m_per_s);
  }

  // |z| stays below (A/(γ+β))^(1/n) once inside (the hysteresis loop's saturation)
  double SaturationZ() const noexcept { return z_sat_; }

  // a bound of the fastest rate (1/s) of the internal state at s, stroke x and ẋ: the
  // hysteretic decay n(γ+β)|ẋ−ẏ||z|^(n−1) plus the coupling through ẏ, (A + (γ+β)|z|^n)·α/(c0+c1),
  // plus k0/(c0+c1), with |z| taken at least at SaturationZ() (any n ≥ 1: |z|^(n−1) is then
  // bounded below by the loop's own scale, and above by the state); and the filter rates
  double FastestRate(const State& s, double x_m, double xd_m_per_s) const noexcept {
    const double u = std::max(s[2], 0.0);
    const double rel = std::abs(xd_m_per_s - InternalVelocity(s, u, x_m, xd_m_per_s));
    const double zb = std::max(std::abs(s[0]), SaturationZ());
    const double zn1 = p_.n == 2.0 ? zb : std::pow(zb, p_.n - 1.0);
    const double gb = p_.gamma_per_m2 + p_.beta_per_m2;
    const double c = Damping(u);
    const double hysteretic = p_.n * gb * rel * zn1 + (p_.a + gb * zn1 * zb) * Alpha(u) / c + p_.k0_n_per_m / c;
    return std::max({hysteretic, p_.eta_per_s, eta_down_, p_.eta2_per_s});
  }

  // the model at rest (z = 0, pre-yield) linearised at field state u, in the variables
  // [x, ẋ, z, y]: d[z, y]/dt = rates · v and F = force · v (F without the preload −k1·x0)
  struct Linear {
    Eigen::Matrix<double, 2, 4> rates;
    Eigen::Matrix<double, 1, 4> force;
  };
  Linear LinearAtRest(double u_v) const noexcept {
    const double c = Damping(u_v);
    const double c0 = p_.c0a_n_s_per_m + p_.c0b_n_s_per_m_v * u_v;
    const double c1 = p_.c1a_n_s_per_m + p_.c1b_n_s_per_m_v * u_v;
    Eigen::Matrix<double, 1, 4> ydot;
    ydot << p_.k0_n_per_m / c, c0 / c, Alpha(u_v) / c, -p_.k0_n_per_m / c;
    Linear l;
    l.rates.row(0) = -p_.a * ydot;
    l.rates(0, 1) += p_.a;
    l.rates.row(1) = ydot;
    l.force = c1 * ydot;
    l.force(0) += p_.k1_n_per_m;
    return l;
  }

  // min and max of the force over the field state u ∈ [0, φ_max] with z, y held
  ForceRange ForceRangeAt(const State& s, double x_m, double xd_m_per_s) const noexcept {
    return ForceRangeOver([&](double u) { return ForceAt(s, u, x_m, xd_m_per_s); }, p_.phi_max_v);
  }

  // the state after dt at command voltage φ; kinematics(tau) gives {x, ẋ} at time tau ∈ [0, dt]
  // after the step start. RK4 with equal substeps no longer than max_substep_s. w_v is the
  // second pole's output (in: at the step start, out: at its end); without the pole, the
  // overload without it.
  template <class Kinematics>
  State Step(const State& s, double dt_s, double phi_v, double& w_v, Kinematics&& kinematics) const {
    const int substeps = std::max(1, static_cast<int>(std::ceil(dt_s / p_.max_substep_s - 1e-9)));
    const double h = dt_s / substeps;
    const double w0 = w_v;
    State state = s;
    for (int i = 0; i < substeps; ++i) {
      const double t0 = i * h;
      state = plant::Rk4Step<3>(state, h, [&](const State& q, double tau) {
        const auto [x, xd] = kinematics(t0 + tau);
        return Derivative(q, x, xd, CommandStage(w0, phi_v, t0 + tau));
      });
    }
    w_v = CommandStage(w0, phi_v, dt_s);
    return state;
  }
  template <class Kinematics>
  State Step(const State& s, double dt_s, double phi_v, Kinematics&& kinematics) const {
    double w = phi_v;
    return Step(s, dt_s, phi_v, w, std::forward<Kinematics>(kinematics));
  }

 private:
  double Alpha(double u) const noexcept { return p_.alpha_a_n_per_m + p_.alpha_b_n_per_m_v * u; }
  // c0 + c1
  double Damping(double u) const noexcept {
    return p_.c0a_n_s_per_m + p_.c1a_n_s_per_m + (p_.c0b_n_s_per_m_v + p_.c1b_n_s_per_m_v) * u;
  }
  double InternalVelocity(const State& s, double u, double x, double xd) const noexcept {
    const double c0 = p_.c0a_n_s_per_m + p_.c0b_n_s_per_m_v * u;
    const double c1 = p_.c1a_n_s_per_m + p_.c1b_n_s_per_m_v * u;
    return (Alpha(u) * s[0] + c0 * xd + p_.k0_n_per_m * (x - s[1])) / (c0 + c1);
  }
  double ForceAt(const State& s, double u, double x, double xd) const noexcept {
    const double c1 = p_.c1a_n_s_per_m + p_.c1b_n_s_per_m_v * u;
    return c1 * InternalVelocity(s, u, x, xd) + p_.k1_n_per_m * (x - p_.x0_m);
  }

  BoucWenParams p_;
  double z_sat_;
  double eta_down_;  // the rate while the field falls
};

}  // namespace seatbench::damper
