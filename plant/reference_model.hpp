#pragma once
// Approximate skyhook reference model (paper eq. 8–9, docs/model.md §4): the plant's three
// masses, springs and dampers without the MR damper, plus a skyhook damper on the seat
//   m_s z̈_rs = −c_s(ż_rs − ż_rv) − k_s(z_rs − z_rv) − c_sh ż_rs,
//   c_sh = c_sky if ż_rs(ż_rs − ż_rv) ≥ 0, else 0.
// Rows 2–3 are the plant's with F_d = 0. Step() is one RK4 step; ReferenceStepper steps
// the same equations exactly.
#include <array>

#include "plant/quarter_seat_model.hpp"
#include "plant/rk4.hpp"

namespace seatbench::plant {

class ReferenceModel {
 public:
  // on a platform (Base::kPlatform) the reference seat rides the same platform
  ReferenceModel(const PlantParams& plant, const ReferenceParams& params, Base base = Base::kTyreOnRoad);

  // eq. 9: the skyhook coefficient switched on the reference state
  double SkyhookCoefficient(const State& zr) const noexcept {
    return zr[kVs] * (zr[kVs] - zr[kVv]) >= 0.0 ? params_.c_sky_n_s_per_m : 0.0;
  }

  // eq. 8 with a given skyhook coefficient c_sh; `input` is the base input (road height
  // or platform acceleration, as for QuarterSeatModel)
  State Derivative(const State& zr, double input, double c_sh_n_s_per_m) const noexcept {
    AppliedForces f;
    f.seat_force_n = -c_sh_n_s_per_m * zr[kVs];
    return model_.Derivative(zr, input, f);
  }

  // eq. 8 with c_sh switched continuously on the state (eq. 9)
  State Derivative(const State& zr, double input) const noexcept {
    return Derivative(zr, input, SkyhookCoefficient(zr));
  }

  // one RK4 step with the road interpolated linearly from z0_start to z0_end and c_sh
  // held. The simulation loop holds c_sh over each controller period, switched at the
  // sample like everything else the controller sees, so that the N of the tracking laws
  // (docs/model.md §5) carries the reference's actual skyhook force.
  State Step(const State& zr, double z0_start_m, double z0_end_m, double dt_s,
             double c_sh_n_s_per_m) const noexcept {
    return Rk4Step<6>(zr, dt_s, [&](const State& s, double tau) {
      return Derivative(s, z0_start_m + (z0_end_m - z0_start_m) * (tau / dt_s), c_sh_n_s_per_m);
    });
  }

  const ReferenceParams& params() const { return params_; }

  // eq. 8 as Ż = A Z + b z0 for a held c_sh
  Eigen::Matrix<double, 6, 6> A(double c_sh_n_s_per_m) const;
  Eigen::Matrix<double, 6, 1> RoadInput() const;

 private:
  QuarterSeatModel model_;
  ReferenceParams params_;
};

// The exact step of eq. 8 for one step size h. For a held c_sh the model is linear, and
// with the road linear over the step (what the plant's RK4 sees: z0 interpolated from
// z0_start to z0_end)
//   Z(h) = Φ Z + Γ0 z0_start + Γ1 (z0_end − z0_start),
// where [[Φ, Γ0, Γ1], [0, 1, 1], [0, 0, 1]] = exp([[A h, b h, 0], [0, 0, 1], [0, 0, 0]]).
// One (Φ, Γ0, Γ1) per value eq. 9 switches between (0 and c_sky), computed once.
class ReferenceStepper {
 public:
  ReferenceStepper(const ReferenceModel& model, double h_s);

  // Z(h) for one c_sh, Φ Z + Γ0 z0_start + Γ1 (z0_end − z0_start), each row summed in
  // column order (SimulateBatch's lanes do the same operations)
  struct Discrete {
    double c_sh_n_s_per_m;
    Eigen::Matrix<double, 6, 6> phi;
    State gamma0, gamma1;

    State Apply(const State& zr, double z0_start_m, double z0_end_m) const noexcept {
      const double rise = z0_end_m - z0_start_m;
      State out;
      for (int i = 0; i < 6; ++i) {
        double sum = phi(i, 0) * zr[0];
        for (int j = 1; j < 6; ++j) sum = sum + phi(i, j) * zr[j];
        out[i] = (sum + gamma0[i] * z0_start_m) + gamma1[i] * rise;
      }
      return out;
    }
  };

  // the exact step for c_sh, a value of SkyhookCoefficient() (nullptr for any other)
  const Discrete* Find(double c_sh_n_s_per_m) const noexcept {
    for (const Discrete& d : discrete_) {
      if (c_sh_n_s_per_m == d.c_sh_n_s_per_m) return &d;
    }
    return nullptr;
  }

  // c_sh is a value of SkyhookCoefficient(); any other value takes one RK4 step (Step)
  State Step(const State& zr, double z0_start_m, double z0_end_m, double c_sh_n_s_per_m) const noexcept {
    if (const Discrete* d = Find(c_sh_n_s_per_m)) return d->Apply(zr, z0_start_m, z0_end_m);
    return model_.Step(zr, z0_start_m, z0_end_m, h_s_, c_sh_n_s_per_m);
  }

  double h_s() const { return h_s_; }

 private:
  ReferenceModel model_;
  double h_s_;
  std::array<Discrete, 2> discrete_;
};

}  // namespace seatbench::plant
