#pragma once
// Travel limits of the seat suspension (docs/model.md §12.1): a free stroke |x| ≤ x_free and,
// beyond it, an elastomer bump stop that pushes back on the stroke like the damper:
//   δ = |x| − x_free > 0:  F_es = sign(x) · max(0, k δ + k3 δ³ + c · r(δ) · δ̇),  δ̇ = sign(x) ẋ
//   r(δ) = min(1, δ / δ_r)   (δ_r = damping_ramp_m; r = 1 when δ_r = 0)
// It only pushes (the max). docs/model.md §12.1 writes the damping as c δ̇ and asks for a force that
// is zero and continuous at contact; c δ̇ alone jumps to c times the entry speed at δ = 0⁺,
// so the damping is ramped in over the first δ_r of penetration (as Hunt–Crossley's δⁿ δ̇
// does): the force is then continuous everywhere. damping_ramp_m = 0 gives docs/model.md's literal
// form. Off by default: the paper models no travel limit.
#include "plant/parameter.hpp"

namespace seatbench::plant {

struct EndStopParams {
  bool enabled = false;
  double free_stroke_m = 0.04;
  double k_n_per_m = 1e5;
  double k3_n_per_m3 = 1e9;
  double c_n_s_per_m = 500.0;
  double damping_ramp_m = 0.005;

  template <class V>
  void VisitFields(V& v) {
    constexpr auto A = Provenance::kAssumed;
    v("enabled", enabled,
      FieldMeta{.unit = "",
                .provenance = A,
                .min = 0.0,
                .max = 1.0,
                .doc = "end stops beyond the free stroke (off: no travel limit, as in the paper)"});
    v("free_stroke_m", free_stroke_m,
      FieldMeta{.unit = "m",
                .provenance = A,
                .min = 0.0,
                .max = 1.0,
                .min_open = true,
                .doc = "free stroke each way before a bump stop (docs/model.md §12.1; mechanical seat suspensions "
                "have 75-100 mm total travel)"});
    v("k_n_per_m", k_n_per_m,
      FieldMeta{.unit = "N/m", .provenance = A, .min = 0.0, .max = kInf, .doc = "bump-stop linear stiffness (docs/model.md §12.1)"});
    v("k3_n_per_m3", k3_n_per_m3,
      FieldMeta{.unit = "N/m^3",
                .provenance = A,
                .min = 0.0,
                .max = kInf,
                .doc = "bump-stop cubic stiffness, the elastomer's progression (docs/model.md §12.1)"});
    v("c_n_s_per_m", c_n_s_per_m,
      FieldMeta{.unit = "N*s/m", .provenance = A, .min = 0.0, .max = kInf, .doc = "bump-stop contact damping (docs/model.md §12.1)"});
    v("damping_ramp_m", damping_ramp_m,
      FieldMeta{.unit = "m",
                .provenance = A,
                .min = 0.0,
                .max = 1.0,
                .doc = "penetration over which the contact damping ramps in, keeping the force continuous "
                "at contact (0: docs/model.md §12.1's c*ddelta/dt from the first contact)"});
  }

  void Validate() const;
};

// a force on the stroke and its slopes in the stroke x and its rate ẋ
struct StrokeForceSlope {
  double f_n = 0.0;
  double df_dx_n_per_m = 0.0;
  double df_dxd_n_s_per_m = 0.0;
};

// δ = |x| − x_free: how far the stroke is into a stop (≤ 0: free)
inline double EndStopPenetration(const EndStopParams& p, double stroke_m) noexcept {
  return (stroke_m < 0.0 ? -stroke_m : stroke_m) - p.free_stroke_m;
}

// the bump-stop force resisting the stroke (same sign convention as F_d: it acts as −F_es
// on the seat and +F_es on the body), 0 in the free stroke, with its slopes in the stroke and its
// rate (the exponential integrator's Newton iteration)
inline StrokeForceSlope EndStopForceWithSlope(const EndStopParams& p, double stroke_m,
                                               double stroke_rate_m_per_s) noexcept {
  const double delta = EndStopPenetration(p, stroke_m);
  if (delta <= 0.0) return {0.0, 0.0, 0.0};
  const double sign = stroke_m < 0.0 ? -1.0 : 1.0;
  const bool ramping = delta < p.damping_ramp_m;
  const double ramp = ramping ? delta / p.damping_ramp_m : 1.0;
  const double push = p.k_n_per_m * delta + p.k3_n_per_m3 * delta * delta * delta +
                      p.c_n_s_per_m * ramp * sign * stroke_rate_m_per_s;
  if (!(push > 0.0)) return {0.0, 0.0, 0.0};
  // F = sign·push with δ' = sign·x': ∂F/∂x = ∂push/∂δ, ∂F/∂ẋ = c·ramp
  const double dramp = ramping ? 1.0 / p.damping_ramp_m : 0.0;
  const double dpush = p.k_n_per_m + 3.0 * p.k3_n_per_m3 * delta * delta + p.c_n_s_per_m * dramp * sign * stroke_rate_m_per_s;
  return {sign * push, dpush, p.c_n_s_per_m * ramp};
}

inline double EndStopForce(const EndStopParams& p, double stroke_m, double stroke_rate_m_per_s) noexcept {
  return EndStopForceWithSlope(p, stroke_m, stroke_rate_m_per_s).f_n;
}

// the largest stiffness slope the stops reach at `penetration_m` (for the RK4 step check)
inline double EndStopStiffness(const EndStopParams& p, double penetration_m) noexcept {
  return p.k_n_per_m + 3.0 * p.k3_n_per_m3 * penetration_m * penetration_m;
}

}  // namespace seatbench::plant
