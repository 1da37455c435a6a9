#pragma once
// `seatbench identify --points` rendered: points.json, report.md (the shape prior and its
// scale, the freed parameters with standard errors, what was held, the point table: published
// against model peak force and the error in %), points.csv (that table) and, when the fit is a
// usable damper, damper.json for `seatbench run --params` (as identify writes it).
#include "bench/report/identify_report.hpp"
#include "bench/studies/identify_points.hpp"

namespace seatbench::bench {

IdentifyReport RenderPointsIdentify(const PointsStudy& s, const PointsRequest& r);

}  // namespace seatbench::bench
