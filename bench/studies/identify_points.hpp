#pragma once
// `seatbench identify --points`: a registry damper model fitted to datasheet points, the peak
// forces of sine tests (damper/points_fit.hpp; docs/model.md §3.6). Rendering is the report's
// (bench/report/points_report.hpp), writing the folder the job's.
#include <cstdint>
#include <string>
#include <vector>

#include "damper/points_fit.hpp"

namespace seatbench::bench {

struct PointsRequest {
  std::string file;            // the points CSV
  std::string model = "tanh";  // a model of the damper registry with a point fit
  std::uint64_t seed = 1;      // the swarm's stream: DeriveSeed(seed, "identify_points", 0)
  damper::PointsFitOptions options;
};

// the fitted model's peak force against peak velocity at one command of the points (the
// amplitude swept at the frequency of that command's first point)
struct PeakForceCurve {
  double command = 0.0;
  double frequency_hz = 0.0;
  std::vector<double> velocity_m_per_s, force_n;
};

struct PointsStudy {
  damper::PeakForcePoints points;
  damper::PointsFit fit;
  std::vector<PeakForceCurve> curves;  // one per distinct command, in the points' order
  bool usable() const { return fit.validation_error.empty(); }
};

// reads the file and fits; throws std::invalid_argument on unusable input (naming the row) and
// on an underdetermined fit the options refuse
PointsStudy RunPointsIdentify(const PointsRequest& request, const damper::ParallelMapFn& map = {});

}  // namespace seatbench::bench
