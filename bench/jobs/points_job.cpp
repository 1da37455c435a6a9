#include "bench/jobs/points_job.hpp"

#include <iostream>

#include "bench/engine/parallel.hpp"
#include "bench/jobs/identify_job.hpp"
#include "bench/report/points_report.hpp"
#include "bench/results/atomic_output.hpp"

namespace seatbench::bench {

int RunPointsJob(const PointsRequest& request, int jobs, const std::string& out_dir) {
  request.options.Validate();
  if (!out_dir.empty()) CheckResultsDirReplaceable(out_dir);
  const damper::ParallelMapFn map = [jobs](std::size_t n, const std::function<void(std::size_t)>& fn) {
    ParallelFor(n, jobs, fn);
  };
  const PointsStudy study = RunPointsIdentify(request, map);
  std::cerr << "read " << study.points.source << ": " << study.points.points.size() << " points ("
            << study.points.command_column << ")\n";
  return FinishIdentifyJob(RenderPointsIdentify(study, request, &std::cerr), study.usable(), out_dir);
}

}  // namespace seatbench::bench
