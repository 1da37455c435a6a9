// docs/model.md §5: "with an ideal force actuator and no gating, each law's Lyapunov derivative must
// hold along simulated trajectories". Each run: ideal_active, gate off, the HIL sine road
// 0.03 sin(4πt) m, seat started 1 cm off, 5 s, controller period h = 1 ms.
//
// Sampling error. Every law asks for F_k = N_k − m_s ė3*_k at t_k and the force is held over
// [t_k, t_k + h], so on that period ė3(t) = ė3*_k + (N(t) − N_k)/m_s: the closed loop differs
// from the continuous one by N's drift over the period and by the drift of the law's own
// ė3*(z(t)) away from its sampled value. Both are bounded from the samples:
//   |N(t) − N_k|/m_s ≤ Δ_N,k := κ (|N^s_{k+1} − N^s_k|/m_s + max(|σ̄_k|, σ_k)),
// with N^s = N − c_sh ż_rs (smooth inside a period), σ_k the largest change of c_sh ż_rs / m_s
// at the reference's plant steps inside the period (eq. 9's switch makes it jump) and σ̄_k
// the reference's mean skyhook force over the period minus the sampled one (when the on-off
// skyhook chatters inside RK4 stages, see closed_loop.hpp). Endpoint differences bound a
// function that is monotone over the period; κ = 1.5 covers its curvature.
//
// Each law is checked twice: with c_sky = 0 (passive reference, N smooth: the error is the
// pure zero-order-hold O(h)), and with the default on-off skyhook reference c_sky = 2000.
#include <catch2/catch.hpp>
#include <cmath>
#include <string>
#include <vector>

#include "controllers/fuzzy_smc.hpp"
#include "tests/controllers/closed_loop.hpp"

namespace seatbench::controllers::testing {
namespace {

using Catch::Matchers::WithinAbs;

constexpr double kKappa = 1.5;
constexpr double kDuration = 5.0;

// Δ_N,k: bound on sup |N(t) − N_k| / m_s over period k
// |N(t) − N_k| over period k, from the sampled N: the first difference bounds a monotone
// drift; where N turns inside the period (Ṅ ≈ 0) the mean drift is h²N̈/6, which the
// first difference misses and the second difference |N_{k+1} − 2N_k + N_{k−1}| ≈ h²|N̈|
// covers
double NDrift(const ClosedLoopRun& r, std::size_t k) {
  const double m = r.plant.m_s_kg;
  const double curvature =
      k == 0 ? 0.0 : std::abs(r.err[k + 1].n_smooth - 2.0 * r.err[k].n_smooth + r.err[k - 1].n_smooth);
  return kKappa * ((std::abs(r.err[k + 1].n_smooth - r.err[k].n_smooth) + curvature) / m +
                   std::max(std::abs(r.skyhook_mean_error[k]), r.skyhook_variation[k]));
}

void RequireCleanRun(const ClosedLoopRun& r) {
  REQUIRE(r.out.status == bench::RunStatus::kOk);
  REQUIRE(r.obs.size() == static_cast<std::size_t>(std::llround(kDuration / r.h)));
  // the replayed reference is the one the loop stepped (bitwise so far)
  REQUIRE(r.replay_mismatch <= 1e-12);
}

// least-squares slope of ln V over the samples with t in [t0, t1]
double LogSlope(const std::vector<double>& v, double h, double t0, double t1) {
  double n = 0, st = 0, sy = 0, stt = 0, sty = 0;
  for (std::size_t k = 0; k < v.size(); ++k) {
    const double t = static_cast<double>(k) * h;
    if (t < t0 || t > t1) continue;
    const double y = std::log(v[k]);
    n += 1;
    st += t;
    sy += y;
    stt += t * t;
    sty += t * y;
  }
  return (n * sty - st * sy) / (n * stt - st * st);
}

// ---------------------------------------------------------------------------------------------
// skyhook_backstepping (eq. 25): z1 = e1, z2 = e2 + z1, z3 = e3 + 2 z2, V = |z|²/2.
// ż1 = z2 − z1 and ż2 = z3 − z2 − z1 are kinematic; ż3 = ė3 + 2 ż2. With ė3 = ė3*(z) + d,
// ė3* = −3 z3 + z2 + 2 z1 (the law), V̇ = −2V + z3 d. On period k,
//   |d| ≤ D_k := Δ_N,k + κ |ė3*_{k+1} − ė3*_k|, so
//   (a) V_{k+1} − V_k ≤ −2h min(V_k, V_{k+1}) + h max(|z3_k|, |z3_{k+1}|) D_k,
//   (b) d√V/dt ≤ −√V + |d|/√2 gives √V_k ≤ u_k, u_0 = √V_0, u_{k+1} = u_k e^{−h} + h D_k/√2:
//       V(t) ≤ V(0) e^{−2t} plus the floor the sampling error feeds in.
TEST_CASE("skyhook_backstepping: V follows dV/dt = -2V up to the zero-order-hold error",
          "[lyapunov]") {
  const double c_sky = GENERATE(0.0, 2000.0);
  const ClosedLoopRun r = RunIdealActive("skyhook_backstepping", Json::object(), kDuration, c_sky);
  RequireCleanRun(r);
  const std::size_t n = r.obs.size();
  const double h = r.h;
  std::vector<double> v(n), z3(n), target(n);
  for (std::size_t k = 0; k < n; ++k) {
    const Errors& e = r.err[k];
    const double z1 = e.e1;
    const double z2 = e.e2 + z1;
    z3[k] = e.e3 + 2.0 * z2;
    v[k] = 0.5 * (z1 * z1 + z2 * z2 + z3[k] * z3[k]);
    target[k] = -3.0 * z3[k] + z2 + 2.0 * z1;
  }
  INFO("c_sky = " << c_sky << ", V(0) = " << v[0]);
  double floor = 0.0;  // f_k: u_k = √V_0 e^{−t_k} + f_k, f_{k+1} = f_k e^{−h} + h D_k/√2
  double worst_step = -1e300;   // max of (a)'s (ΔV + 2h min V) / (h max|z3| D_k), ≤ 1
  double worst_envelope = 0.0;  // max of (b)'s √V_k / u_k, ≤ 1
  int increases = 0;
  for (std::size_t k = 0; k + 1 < n; ++k) {
    const double d = NDrift(r, k) + kKappa * std::abs(target[k + 1] - target[k]);
    const double feed = h * std::max(std::abs(z3[k]), std::abs(z3[k + 1])) * d;
    const double excess = v[k + 1] - v[k] + 2.0 * h * std::min(v[k], v[k + 1]);
    worst_step = std::max(worst_step, excess / feed);
    floor = floor * std::exp(-h) + h * d / std::sqrt(2.0);
    const double u = std::sqrt(v[0]) * std::exp(-static_cast<double>(k + 1) * h) + floor;
    worst_envelope = std::max(worst_envelope, std::sqrt(v[k + 1]) / u);
    if (v[k + 1] > v[k]) ++increases;
  }
  // measured: worst_step 0.31 (c_sky 0) and 0.66 (2000); worst_envelope 0.99997 (the bound is
  // tight at the start, where V falls as e^{−2t})
  CHECK(worst_step <= 1.0);
  CHECK(worst_envelope <= 1.0);
  if (c_sky == 0.0) {
    // N smooth, the sampling error O(h): V never rises and decays at the predicted rate
    // (measured: no rise in 5000 samples, ln V slope −2.05 s⁻¹, V: 2.5e-4 → 9.6e-9 in 5 s)
    CHECK(increases == 0);
    CHECK_THAT(LogSlope(v, h, 0.0, kDuration), WithinAbs(-2.0, 0.1));
  }
  // with the on-off reference V rises in 1501 of 5000 periods (to 4·V(0) at t = 0.5 s, ln V
  // slope −0.89 s⁻¹): what raises it is σ̄, the reference's own skyhook chattering inside the
  // controller period, which the bound above accounts for and the law cannot see
}

// ---------------------------------------------------------------------------------------------
// backstepping_smc (eq. 14–21): z1 = e1, z2 = e2 + e1, s = e3 + e2 + c1 z2 + z1,
// V3 = (z1² + z2² + s²)/2. ż1 = z2 − z1, ż2 = s − c1 z2 − z1 are kinematic. With the force held
// from t_k and w_k the switching value of s_k (sgn or sat(s_k/Φ)),
//   ṡ = −η w_k − z2(t) + δ(t),  δ = (z2(t) − z2_k) + (c1+1)((e3+e2)(t) − (e3+e2)_k) + (N(t)−N_k)/m_s,
//   V̇3 = −z1² − c1 z2² − η s w_k + s δ,  |δ| ≤ D_k := Δ_N,k + κ(|Δz2| + (c1+1)|Δ(e3+e2)|).
// |ṡ| ≤ η|w_k| + |z2| + D_k, so s keeps its sign over the period while |s_k| is outside the
// sampling band b_k = (η|w_k| + max|z2| + D_k) h, and there
//   V3_{k+1} − V3_k ≤ h (−min z1² − c1 min z2² − η|w_k| min|s| + max|s| D_k)   (mins, maxs over
//   the two ends), which is ≤ 0 — V3 non-increasing — whenever η|w_k| min|s| ≥ max|s| D_k.
// Inside the band s chatters: once there it stays within max_k b_k, so V3 settles on the
// floor ½ (max b)² (with sgn and c_sky = 0: s alternates ±ηh/2, V3 → (ηh)²/8).
struct SlidingTrace {
  std::vector<double> v, s, w, d, band;  // V, s, w_k, D_k, b_k per sample / period
  double gain = 0.0;                     // η or ε
};

struct SlidingReport {
  int outside = 0;           // periods with |s_k| outside the band
  int strict = 0;            // of those, periods where the bound is ≤ 0
  double worst = -1e300;     // max (ΔV − bound) / (h gain |s_k|) outside the band, must be ≤ 0
  std::size_t reach = 0;     // first sample inside the band
  double max_band = 0.0;     // max b_k
  double max_s_after = 0.0;  // max |s_k| from `reach` on
};

// the checks shared by the two sliding-mode laws; `dissipation(k)` is the law's
// −h(min z1² + c1 min z2²) part (0 for smc)
template <class Dissipation>
SlidingReport CheckSliding(const SlidingTrace& t, double h, Dissipation dissipation) {
  SlidingReport rep;
  const std::size_t n = t.v.size();
  rep.reach = n;
  for (std::size_t k = 0; k + 1 < n; ++k) {
    const double s_min = std::min(std::abs(t.s[k]), std::abs(t.s[k + 1]));
    const double s_max = std::max(std::abs(t.s[k]), std::abs(t.s[k + 1]));
    rep.max_band = std::max(rep.max_band, t.band[k]);
    if (std::abs(t.s[k]) <= t.band[k]) {
      if (rep.reach == n) rep.reach = k;
      continue;
    }
    ++rep.outside;
    const double bound = dissipation(k) + h * (-t.gain * std::abs(t.w[k]) * s_min + s_max * t.d[k]);
    const double dv = t.v[k + 1] - t.v[k];
    rep.worst = std::max(rep.worst, (dv - bound) / (h * t.gain * std::abs(t.s[k])));
    if (bound <= 0.0) {
      ++rep.strict;
      if (dv > 0.0) FAIL_CHECK("V rose outside the sampling band at t = " << static_cast<double>(k) * h);
    }
  }
  for (std::size_t k = rep.reach; k < n; ++k)
    rep.max_s_after = std::max(rep.max_s_after, std::abs(t.s[k]));
  return rep;
}

TEST_CASE(
    "backstepping_smc: V3 is non-increasing outside the sampling band and settles on "
    "its floor",
    "[lyapunov]") {
  const double c_sky = GENERATE(0.0, 2000.0);
  const std::string switching = GENERATE(as<std::string>{}, "sgn", "sat");
  constexpr double c1 = 10.0, eta = 3.0, phi = 0.01;  // registry defaults (docs/model.md §10)
  const ClosedLoopRun r =
      RunIdealActive("backstepping_smc", Json{{"switching", switching}, {"boundary_layer", phi}},
                     kDuration, c_sky);
  RequireCleanRun(r);
  INFO("c_sky = " << c_sky << ", switching = " << switching);
  const std::size_t n = r.obs.size();
  const double h = r.h;
  SlidingTrace t;
  t.gain = eta;
  std::vector<double> z1(n), z2(n), q(n);
  for (std::size_t k = 0; k < n; ++k) {
    const Errors& e = r.err[k];
    z1[k] = e.e1;
    z2[k] = e.e2 + e.e1;
    q[k] = e.e3 + e.e2;
    t.s.push_back(e.e3 + e.e2 + c1 * z2[k] + z1[k]);
    t.w.push_back(switching == "sgn" ? Sgn(t.s[k]) : std::clamp(t.s[k] / phi, -1.0, 1.0));
    t.v.push_back(0.5 * (z1[k] * z1[k] + z2[k] * z2[k] + t.s[k] * t.s[k]));
    // the law reports the same surface
    REQUIRE_THAT(r.cmd[k].sliding_surface, WithinAbs(t.s[k], 1e-12));
  }
  for (std::size_t k = 0; k + 1 < n; ++k) {
    t.d.push_back(NDrift(r, k) +
                  kKappa * (std::abs(z2[k + 1] - z2[k]) + (c1 + 1.0) * std::abs(q[k + 1] - q[k])));
    t.band.push_back(
        (eta * std::abs(t.w[k]) + std::max(std::abs(z2[k]), std::abs(z2[k + 1])) + t.d[k]) * h);
  }
  const SlidingReport rep = CheckSliding(t, h, [&](std::size_t k) {
    return -h * (std::min(z1[k] * z1[k], z1[k + 1] * z1[k + 1]) +
                 c1 * std::min(z2[k] * z2[k], z2[k + 1] * z2[k + 1]));
  });
  double v_tail = 0.0;  // max V3 over the last second
  for (std::size_t k = n - 1000; k < n; ++k) v_tail = std::max(v_tail, t.v[k]);
  // measured (c_sky 0 / 2000): sgn — 36 / 36 periods outside the band, all with a bound ≤ 0,
  // worst −0.045 ηh|s|, max band 3.1e-3 / 1.2e-2, max |s| once inside 1.6e-3 / 5.4e-3, V3 over
  // the last second ≤ 1.16e-6 / 6.7e-6 (from 6.1e-3); sat — 741 / 528 outside (741 / 202 with
  // a bound ≤ 0), V3(5 s) 1.4e-11 / 1.6e-9
  CHECK(rep.outside > 0);
  CHECK(rep.worst <= 0.0);
  if (c_sky == 0.0) CHECK(rep.strict == rep.outside);  // the bound is ≤ 0 everywhere outside
  CHECK(rep.max_s_after <= rep.max_band);
  CHECK(v_tail <= 0.5 * rep.max_band * rep.max_band);
  // reaching: while |s| ≥ Φ (sat) or outside the band (sgn), |s| falls at ≥ η − |z2| − D
  const double edge = switching == "sgn" ? 0.0 : phi;
  std::size_t reach = 0;
  double slack = 0.0;  // max (|z2| + D) before reaching
  while (reach + 1 < n && std::abs(t.s[reach]) > std::max(edge, t.band[reach])) {
    slack = std::max(slack, std::abs(z2[reach]) + t.d[reach]);
    ++reach;
  }
  // measured: 36 ms (sgn) and 34 ms to the layer (sat) against bounds of 38.9 and 35.5 ms
  CHECK(static_cast<double>(reach) * h <= (std::abs(t.s[0]) - edge) / (eta - slack) + h);
  const double sgn_floor = eta * eta * h * h / 8.0;  // s alternating ±ηh/2
  if (c_sky == 0.0 && switching == "sgn") CHECK_THAT(v_tail, WithinAbs(sgn_floor, 0.1 * sgn_floor));
  // the boundary layer removes the chattering floor
  if (c_sky == 0.0 && switching == "sat") CHECK(t.v.back() < 1e-3 * sgn_floor);
}

// ---------------------------------------------------------------------------------------------
// smc (eq. 23): s = c1 e1 + c2 e2 + e3, V = s²/2. With the force held from t_k,
//   ṡ = −ε sgn(s_k) + δ,  δ = c1 (e2(t) − e2_k) + c2 (e3(t) − e3_k) + (N(t) − N_k)/m_s,
//   |δ| ≤ D_k := Δ_N,k + κ (c1 |Δe2| + c2 |Δe3|),  band b_k = (ε + D_k) h,
// and outside the band V_{k+1} − V_k ≤ h (−ε min|s| + max|s| D_k).
TEST_CASE("smc: s^2/2 is non-increasing outside the sampling band", "[lyapunov]") {
  const double c_sky = GENERATE(0.0, 2000.0);
  constexpr double c1 = 25.0, c2 = 10.0, eps = 3.0;  // registry defaults (docs/model.md §10)
  const ClosedLoopRun r = RunIdealActive("smc", Json::object(), kDuration, c_sky);
  RequireCleanRun(r);
  INFO("c_sky = " << c_sky);
  const std::size_t n = r.obs.size();
  const double h = r.h;
  SlidingTrace t;
  t.gain = eps;
  for (std::size_t k = 0; k < n; ++k) {
    const Errors& e = r.err[k];
    t.s.push_back(c1 * e.e1 + c2 * e.e2 + e.e3);
    t.w.push_back(Sgn(t.s[k]));
    t.v.push_back(0.5 * t.s[k] * t.s[k]);
    REQUIRE_THAT(r.cmd[k].sliding_surface, WithinAbs(t.s[k], 1e-12));
  }
  for (std::size_t k = 0; k + 1 < n; ++k) {
    t.d.push_back(NDrift(r, k) + kKappa * (c1 * std::abs(r.err[k + 1].e2 - r.err[k].e2) +
                                           c2 * std::abs(r.err[k + 1].e3 - r.err[k].e3)));
    t.band.push_back((eps + t.d[k]) * h);
  }
  const SlidingReport rep = CheckSliding(t, h, [](std::size_t) { return 0.0; });
  // measured (c_sky 0 / 2000): 33 / 34 periods outside the band (33 / 33 with a bound ≤ 0),
  // worst −0.045 ε h |s|, reaching in 33 ms, max band 3.1e-3 / 1.2e-2, max |s| once inside
  // 2.0e-3 / 5.9e-3
  CHECK(rep.outside > 0);
  CHECK(rep.worst <= 0.0);
  if (c_sky == 0.0) CHECK(rep.strict == rep.outside);
  CHECK(rep.max_s_after <= rep.max_band);
  double slack = 0.0;
  for (std::size_t k = 0; k < rep.reach; ++k) slack = std::max(slack, t.d[k]);
  CHECK(static_cast<double>(rep.reach) * h <= std::abs(t.s[0]) / (eps - slack) + h);
}

// ---------------------------------------------------------------------------------------------
// The closed loop itself. N = L_r − L_p + c_sh ż_rs with L the seat-link force
// c_s(ż − ż_v) + k_s(z − z_v) of the reference (r) and of the plant (p). With the force held,
// the mean of ė3 over period k is
//   (e3_{k+1} − e3_k)/h = ė3*_k + mean(N(t) − N_k)/m_s
//     = ė3*_k + [mean(L_r) − L_r,k]/m_s − (L_p,k+1 − L_p,k)/(2 m_s) + σ̄_k + O(h²),
// the reference terms exact from its replay at the plant step (closed_loop.hpp), the plant's
// link force — smooth inside a period, the force being held — by the trapezoid, whose error
// h² |L̈_p| / (12 m_s) is the O(h²) left: tolerance 2e-4 m/s² (measured ≤ 7e-5, i.e.
// |L̈_p| ≈ 7e4 N/s²). The first-order residual itself, (e3_{k+1} − e3_k)/h − ė3*_k, is the mean
// of (N(t) − N_k)/m_s and so within Δ_N,k: O(h) (≈ h |Ṅ| / (2 m_s)) with c_sky = 0, plus σ̄_k
// (up to ≈ 3 m/s²) with the on-off reference. The law's ė3* is written out from docs/model.md §5, and
// the command must equal N_k − m_s ė3*_k with N computed here, at every sample.
TEST_CASE("closed loop: held-force e3 follows each law's target de3*/dt within O(h)",
          "[lyapunov]") {
  const std::string law =
      GENERATE(as<std::string>{}, "smc", "fuzzy_smc", "skyhook_backstepping", "backstepping_smc");
  const double c_sky = GENERATE(0.0, 2000.0);
  const ClosedLoopRun r = RunIdealActive(law, Json::object(), kDuration, c_sky);
  RequireCleanRun(r);
  INFO(law << ", c_sky = " << c_sky);
  const double m = r.plant.m_s_kg;
  const double h = r.h;
  const FuzzyGain fuzzy(6.0);  // fuzzy_smc defaults: ε_max 6, s scale 0.05, ṡ scale 1
  double previous_s = 0.0;
  auto target = [&](std::size_t k) {  // ė3*_k of docs/model.md §5
    const Errors& e = r.err[k];
    const double z1 = e.e1;
    const double z2 = e.e2 + e.e1;
    if (law == "skyhook_backstepping") return -3.0 * (e.e3 + 2.0 * z2) + z2 + 2.0 * z1;
    if (law == "backstepping_smc") {
      return -11.0 * (e.e3 + e.e2) - 3.0 * Sgn(e.e3 + e.e2 + 10.0 * z2 + z1) - z2;
    }
    const double s = 25.0 * e.e1 + 10.0 * e.e2 + e.e3;
    double gain = 3.0;
    if (law == "fuzzy_smc") {
      const double sdot = k == 0 ? 0.0 : (s - previous_s) / h;
      gain = fuzzy.Evaluate(s / 0.05, sdot / 1.0);
      previous_s = s;
    }
    return -25.0 * e.e2 - 10.0 * e.e3 - gain * Sgn(s);
  };
  double worst_force = 0.0;   // max |F_k − (N_k − m_s ė3*_k)| / (1 + |F_k|)
  double worst_first = 0.0;   // max |first| / (Δ_N,k + 1e-9): the O(h) residual within its bound
  double worst_second = 0.0;  // max |second|, ≤ 2e-4
  double t_k = target(0);
  for (std::size_t k = 0; k + 1 < r.obs.size(); ++k) {
    const double t_next = target(k + 1);
    // the command is the docs/model.md §5 force for the observation the loop passed
    const double force = r.err[k].n - m * t_k;
    worst_force =
        std::max(worst_force, std::abs(r.cmd[k].force_n - force) / (1.0 + std::abs(force)));
    const double first = (r.err[k + 1].e3 - r.err[k].e3) / h - t_k;
    const double second = first - r.reference_link_drift[k] +
                          (r.err[k + 1].plant_link - r.err[k].plant_link) / (2.0 * m) -
                          r.skyhook_mean_error[k];
    worst_first = std::max(worst_first, std::abs(first) / (NDrift(r, k) + 1e-9));
    worst_second = std::max(worst_second, std::abs(second));
    t_k = t_next;
  }
  // measured: worst_force ≤ 1e-15; max |first| 0.016 m/s² (c_sky 0; 7e-4 for
  // skyhook_backstepping); with c_sky 2000 the reference's c_sh is held over the period
  // (switched at the sample), so no hidden switching error remains; worst_second ≤ 7e-5 m/s²
  CHECK(worst_force <= 1e-12);
  CHECK(worst_first <= 1.0);
  CHECK(worst_second <= 2e-4);
}

}  // namespace
}  // namespace seatbench::controllers::testing
