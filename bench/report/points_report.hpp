#pragma once
// `seatbench identify --points` rendered: points.json, report.md (the shape prior and its
// scale, the freed parameters with standard errors, what was held, the point table: published
// against model peak force and the error in %), points.csv (that table), points_curves.csv and
// points.png (the model's peak force against peak velocity at each command) and, when the fit is a
// usable damper, damper.json for `seatbench run --params` (as identify writes it).
#include "bench/report/identify_report.hpp"
#include "bench/studies/identify_points.hpp"

namespace seatbench::bench {

// `gnuplot_log`: where a missing figure is said (points.png: the published points and the model's
// peak force against peak velocity at each command; left out without gnuplot)
IdentifyReport RenderPointsIdentify(const PointsStudy& s, const PointsRequest& r, std::ostream* gnuplot_log = nullptr);

}  // namespace seatbench::bench
