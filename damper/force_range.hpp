#pragma once
// The force a damper can produce at its current state: min and max over the command
// voltage range [0, φ_max] (what a semi-active controller can reach at this instant),
// and the minimisation both this and the exact inverse model refine with.
#include <algorithm>
#include <cmath>

namespace seatbench::damper {

struct Minimum {
  double x;
  double f;
};

// Brent's minimisation of f, unimodal on [a, b] (golden section steps where a parabola
// through the last three points does not fit, parabolic steps where it does: for the
// damper forces, smooth in φ, about a third of golden section's evaluations). The bracket
// shrinks until x is within `tolerance` of the minimum, or until stop(f(u)) holds at a new
// point u, which is then returned; otherwise the best point found.
template <class F, class Stop>
Minimum LocalMin(F&& f, double a, double b, double tolerance, Stop&& stop) {
  constexpr double kGoldenStep = 0.3819660112501051;  // (3 − √5)/2
  const double tol = 0.25 * tolerance;
  double x = a + kGoldenStep * (b - a);
  double w = x;
  double v = x;
  double fx = f(x);
  if (stop(fx)) return {x, fx};
  double fw = fx;
  double fv = fx;
  double d = 0.0;  // this step
  double e = 0.0;  // the step before last
  for (;;) {
    const double m = 0.5 * (a + b);
    if (std::abs(x - m) <= 2.0 * tol - 0.5 * (b - a)) break;
    bool parabolic = false;
    if (std::abs(e) > tol) {
      // the parabola through (x, fx), (w, fw), (v, fv): its vertex is x + p/q
      const double r0 = (x - w) * (fx - fv);
      double q = (x - v) * (fx - fw);
      double p = (x - v) * q - (x - w) * r0;
      q = 2.0 * (q - r0);
      if (q > 0.0) {
        p = -p;
      } else {
        q = -q;
      }
      const double last = e;
      e = d;
      // accept it when it moves less than half the step before last and stays inside
      if (std::abs(p) < std::abs(0.5 * q * last) && p > q * (a - x) && p < q * (b - x)) {
        d = p / q;
        parabolic = true;
        if (x + d - a < 2.0 * tol || b - (x + d) < 2.0 * tol) d = x < m ? tol : -tol;
      }
    }
    if (!parabolic) {
      e = x < m ? b - x : a - x;
      d = kGoldenStep * e;
    }
    const double u = x + (std::abs(d) >= tol ? d : (d > 0.0 ? tol : -tol));
    const double fu = f(u);
    if (stop(fu)) return {u, fu};
    if (fu <= fx) {
      (u < x ? b : a) = x;
      v = w;
      fv = fw;
      w = x;
      fw = fx;
      x = u;
      fx = fu;
    } else {
      (u < x ? a : b) = u;
      if (fu <= fw || w == x) {
        v = w;
        fv = fw;
        w = u;
        fw = fu;
      } else if (fu <= fv || v == x || v == w) {
        v = u;
        fv = fu;
      }
    }
  }
  return {x, fx};
}

struct ForceRange {
  double min_n;
  double max_n;
};

// min and max of force(φ) over [0, φ_max]: a scan of 32 intervals, then LocalMin
// refinement of an interior extreme to 1e-10 φ_max (the models' forces are smooth in φ)
template <class F>
ForceRange ForceRangeOver(F&& force, double phi_max_v) {
  constexpr int kScan = 32;
  double f[kScan + 1];
  int lo = 0;
  int hi = 0;
  for (int i = 0; i <= kScan; ++i) {
    f[i] = force(phi_max_v * i / kScan);
    if (f[i] < f[lo]) lo = i;
    if (f[i] > f[hi]) hi = i;
  }
  // sign = +1 refines a minimum, −1 a maximum
  auto refine = [&](int i, double sign) {
    if (i == 0 || i == kScan) return f[i];
    const Minimum m = LocalMin(
        [&](double phi) { return sign * force(phi); }, phi_max_v * (i - 1) / kScan,
        phi_max_v * (i + 1) / kScan, 1e-10 * phi_max_v, [](double) { return false; });
    return sign * std::min(sign * f[i], m.f);
  };
  return {refine(lo, 1.0), refine(hi, -1.0)};
}

}  // namespace seatbench::damper
