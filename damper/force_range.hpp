#pragma once
// The force a damper can produce at its current state: min and max over the command
// voltage range [0, φ_max] (what a semi-active controller can reach at this instant).
#include <algorithm>
#include <cmath>

namespace seatbench::damper {

struct ForceRange {
  double min_n;
  double max_n;
};

// min and max of force(φ) over [0, φ_max]: a scan of 32 intervals, then golden-section
// refinement of an interior extreme (the models' forces are smooth in φ)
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
    constexpr double kInvPhi = 0.6180339887498949;
    double a = phi_max_v * (i - 1) / kScan;
    double b = phi_max_v * (i + 1) / kScan;
    double c = b - kInvPhi * (b - a);
    double d = a + kInvPhi * (b - a);
    double fc = sign * force(c);
    double fd = sign * force(d);
    for (int it = 0; it < 40; ++it) {
      if (fc < fd) {
        b = d;
        d = c;
        fd = fc;
        c = b - kInvPhi * (b - a);
        fc = sign * force(c);
      } else {
        a = c;
        c = d;
        fc = fd;
        d = a + kInvPhi * (b - a);
        fd = sign * force(d);
      }
    }
    return sign * std::min({sign * f[i], fc, fd});
  };
  return {refine(lo, 1.0), refine(hi, -1.0)};
}

}  // namespace seatbench::damper
