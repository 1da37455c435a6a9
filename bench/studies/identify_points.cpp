#include "bench/studies/identify_points.hpp"

#include <algorithm>
#include <numbers>

#include "scenarios/rng.hpp"

namespace seatbench::bench {

PointsStudy RunPointsIdentify(const PointsRequest& r, const damper::ParallelMapFn& map) {
  r.options.Validate();
  const damper::ShapePrior prior = damper::DefaultShapePrior(r.model);  // an unknown model before reading
  PointsStudy out;
  out.points = damper::ReadPeakForcePoints(r.file);
  scenarios::Rng rng(scenarios::DeriveSeed(r.seed, "identify_points", 0));
  out.fit = damper::FitPeakForcePoints(out.points, prior, r.options, [&rng] { return rng.Uniform01(); }, map);
  if (!out.usable()) return out;

  // the curves through the points: 16 peak velocities up to 1.3 x the fastest test
  constexpr int kCurvePoints = 16;
  double v_max = 0.0;
  for (const damper::PeakForcePoint& p : out.points.points) v_max = std::max(v_max, p.PeakVelocity());
  for (const damper::PeakForcePoint& p : out.points.points) {
    const bool known = std::any_of(out.curves.begin(), out.curves.end(),
                                   [&](const PeakForceCurve& c) { return c.command == p.command; });
    if (!known) out.curves.push_back({p.command, p.frequency_hz, {}, {}});
  }
  for (PeakForceCurve& c : out.curves) {
    c.velocity_m_per_s.resize(kCurvePoints);
    c.force_n.resize(kCurvePoints);
    const auto point = [&](std::size_t k) {
      const double v = 1.3 * v_max * static_cast<double>(k + 1) / kCurvePoints;
      c.velocity_m_per_s[k] = v;
      c.force_n[k] = damper::SteadyPeakForce(out.fit.params, v / (2.0 * std::numbers::pi * c.frequency_hz),
                                             c.frequency_hz, c.command, r.options);
    };
    if (map) {
      map(kCurvePoints, point);
    } else {
      for (std::size_t k = 0; k < kCurvePoints; ++k) point(k);
    }
  }
  return out;
}

}  // namespace seatbench::bench
