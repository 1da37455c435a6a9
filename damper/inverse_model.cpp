#include "damper/inverse_model.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "damper/tanh.hpp"

namespace seatbench::damper {

InverseModel::InverseModel(const MrTanhDamper& damper, InverseKind kind) : damper_(damper), kind_(kind) {
  for (int i = 0; i <= kScan; ++i) {
    scan_phi_[i] = damper_.phi_max_v() * i / kScan;
    scan_coeffs_[i] = damper_.At(scan_phi_[i]);
  }
}

double InverseModel::Voltage(double f_des_n, double x_m, double xd_m_per_s,
                             double xdd_m_per_s2) noexcept {
  ++calls_;
  return kind_ == InverseKind::kExact ? Exact(f_des_n, x_m, xd_m_per_s, xdd_m_per_s2)
                                      : PaperQuadratic(f_des_n, x_m, xd_m_per_s, xdd_m_per_s2);
}

double InverseModel::CloserEnd(double f_des_n, double x, double xd, double xdd) const noexcept {
  const double phi_max = damper_.phi_max_v();
  const double e0 = std::abs(damper_.Force(0.0, x, xd, xdd) - f_des_n);
  const double e1 = std::abs(damper_.Force(phi_max, x, xd, xdd) - f_des_n);
  return e1 < e0 ? phi_max : 0.0;
}

double InverseModel::PaperQuadratic(double f_des_n, double x, double xd, double xdd) noexcept {
  const MrDamperParams& p = damper_.params();
  const double v = xd + p.lambda1_m_per_s * MrTanhDamper::Sign(xdd);
  const double a = p.kd2_n_per_m_v2 * x + p.cpo2_n_s_per_m_v2 * xd + p.mf2_kg_per_v2 * xdd +
                   p.fy2_n_per_v2 * Tanh(v * p.lambda2_2_s_per_m_v2);
  const double b = p.kd1_n_per_m_v * x + p.cpo1_n_s_per_m_v * xd + p.mf1_kg_per_v * xdd +
                   p.fy1_n_per_v * Tanh(v * p.lambda2_1_s_per_m_v);
  const double offset = p.include_offset_force ? p.f0_n : 0.0;
  const double c = p.kd0_n_per_m * x + p.cpo0_n_s_per_m * xd + p.mf0_kg * xdd +
                   p.fy0_n * Tanh(v * p.lambda2_0_s_per_m) + offset - f_des_n;
  const double disc = b * b - 4.0 * a * c;
  // a ≈ 0 relative to the other terms makes the quadratic formula ill-conditioned
  const double scale = std::abs(b) + std::abs(c) + 1e-300;
  if (std::abs(a) <= 1e-12 * scale || disc < 0.0) {
    ++fallbacks_;
    return CloserEnd(f_des_n, x, xd, xdd);
  }
  const double phi = (-b + std::sqrt(disc)) / (2.0 * a);
  if (!(phi >= 0.0 && phi <= damper_.phi_max_v())) {
    ++fallbacks_;
    return CloserEnd(f_des_n, x, xd, xdd);
  }
  return phi;
}

double InverseModel::Exact(double f_des_n, double x, double xd, double xdd) noexcept {
  auto g = [&](double phi) { return damper_.Force(phi, x, xd, xdd) - f_des_n; };
  // Illinois regula falsi on [lo, hi], where g(lo) and g(hi) have opposite signs
  auto root = [&](double lo, double glo, double hi, double ghi) {
    int side = 0;
    for (int iter = 0; iter < 100 && hi - lo > kVoltageTolerance; ++iter) {
      const double mid = (lo * ghi - hi * glo) / (ghi - glo);
      const double gm = g(mid);
      if (gm == 0.0) return mid;
      if ((gm < 0.0) == (glo < 0.0)) {
        lo = mid;
        glo = gm;
        if (side == -1) ghi *= 0.5;
        side = -1;
      } else {
        hi = mid;
        ghi = gm;
        if (side == 1) glo *= 0.5;
        side = 1;
      }
    }
    return std::abs(glo) < std::abs(ghi) ? lo : hi;
  };
  // scan for the lowest bracket (the force need not be monotone in φ)
  const auto& phis = scan_phi_;
  std::array<double, kScan + 1> gs{};
  for (int i = 0; i <= kScan; ++i) {
    gs[i] = damper_.Force(scan_coeffs_[i], x, xd, xdd) - f_des_n;
    if (gs[i] == 0.0) return phis[i];
    if (i > 0 && (gs[i - 1] < 0.0) != (gs[i] < 0.0)) {
      return root(phis[i - 1], gs[i - 1], phis[i], gs[i]);
    }
  }
  // g has one sign at every scan point, but near an extremum of the force it may still cross
  // zero between them: minimise |g| around each discrete minimum (LocalMin); a crossing
  // gives a bracket, else the minimum is the closest reachable force
  const double sign = gs[0] < 0.0 ? -1.0 : 1.0;
  double best_phi = 0.0;
  double best = plant::kInf;
  for (int i = 0; i <= kScan; ++i) {
    const double here = sign * gs[i];
    if (here < best) {
      best = here;
      best_phi = phis[i];
    }
    const bool local_min = (i == 0 || here <= sign * gs[i - 1]) &&
                           (i == kScan || here <= sign * gs[i + 1]);
    if (!local_min) continue;
    // an end that the force leaves upwards bounds its (unimodal) interval: nothing to refine
    if (i == 0 || i == kScan) {
      const double inside = phis[i] + (i == 0 ? kVoltageTolerance : -kVoltageTolerance);
      if (sign * g(inside) >= here) continue;
    }
    const int left = std::max(i - 1, 0);
    const Minimum m = LocalMin([&](double phi) { return sign * g(phi); }, phis[left],
                               phis[std::min(i + 1, kScan)], kVoltageTolerance,
                               [](double f) { return f <= 0.0; });
    if (m.f <= 0.0) return m.f == 0.0 ? m.x : root(phis[left], gs[left], m.x, sign * m.f);
    if (m.f < best) {
      best = m.f;
      best_phi = m.x;
    }
  }
  // F_des is out of reach: saturate at the voltage whose force is closest
  ++fallbacks_;
  return best_phi;
}

}  // namespace seatbench::damper
