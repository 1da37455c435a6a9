#pragma once
// `seatbench identify --points`, whole: the results folder checked, the points read and fitted,
// report.md on stdout, the folder written (atomically: a bad file leaves nothing behind).
#include <string>

#include "bench/studies/identify_points.hpp"

namespace seatbench::bench {

// `jobs`: threads evaluating the swarm (results do not depend on it); returns 0, or 1 when the
// fit is no usable damper; throws std::invalid_argument on unusable input
int RunPointsJob(const PointsRequest& request, int jobs, const std::string& out_dir);

}  // namespace seatbench::bench
