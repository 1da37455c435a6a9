#pragma once
// The force a damper can produce at its current state: min and max over the command
// voltage range [0, φ_max] (what a semi-active controller can reach at this instant),
// and the golden-section search both this and the exact inverse model refine with.
#include <algorithm>
#include <cmath>

namespace seatbench::damper {

struct GoldenMinimum {
  double x;
  double f;
};

// golden-section search for a minimum of f, unimodal on [a, b]: the bracket shrinks until
// it is at most `tolerance` wide, or until stop(f(x)) holds at a new point x, which is then
// returned; otherwise the better of the last two interior points
template <class F, class Stop>
GoldenMinimum GoldenSectionMin(F&& f, double a, double b, double tolerance, Stop&& stop) {
  constexpr double kInvGolden = 0.6180339887498949;
  double c = b - kInvGolden * (b - a);
  const double fc0 = f(c);
  if (stop(fc0)) return {c, fc0};
  double d = a + kInvGolden * (b - a);
  const double fd0 = f(d);
  if (stop(fd0)) return {d, fd0};
  double fc = fc0;
  double fd = fd0;
  while (b - a > tolerance) {
    if (fc < fd) {
      b = d;
      d = c;
      fd = fc;
      c = b - kInvGolden * (b - a);
      fc = f(c);
      if (stop(fc)) return {c, fc};
    } else {
      a = c;
      c = d;
      fc = fd;
      d = a + kInvGolden * (b - a);
      fd = f(d);
      if (stop(fd)) return {d, fd};
    }
  }
  return fc <= fd ? GoldenMinimum{c, fc} : GoldenMinimum{d, fd};
}

struct ForceRange {
  double min_n;
  double max_n;
};

// min and max of force(φ) over [0, φ_max]: a scan of 32 intervals, then golden-section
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
    const GoldenMinimum m = GoldenSectionMin(
        [&](double phi) { return sign * force(phi); }, phi_max_v * (i - 1) / kScan,
        phi_max_v * (i + 1) / kScan, 1e-10 * phi_max_v, [](double) { return false; });
    return sign * std::min(sign * f[i], m.f);
  };
  return {refine(lo, 1.0), refine(hi, -1.0)};
}

}  // namespace seatbench::damper
