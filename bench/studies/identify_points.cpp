#include "bench/studies/identify_points.hpp"

#include "scenarios/rng.hpp"

namespace seatbench::bench {

PointsStudy RunPointsIdentify(const PointsRequest& r, const damper::ParallelMapFn& map) {
  r.options.Validate();
  const damper::ShapePrior prior = damper::DefaultShapePrior(r.model);  // an unknown model before reading
  PointsStudy out;
  out.points = damper::ReadPeakForcePoints(r.file);
  scenarios::Rng rng(scenarios::DeriveSeed(r.seed, "identify_points", 0));
  out.fit = damper::FitPeakForcePoints(out.points, prior, r.options, [&rng] { return rng.Uniform01(); }, map);
  return out;
}

}  // namespace seatbench::bench
