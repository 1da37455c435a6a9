#include "bench/jobs/identify_job.hpp"

#include <algorithm>
#include <cstdio>
#include <iostream>

#include "bench/engine/parallel.hpp"
#include "bench/report/identify_report.hpp"
#include "bench/results/atomic_output.hpp"

namespace seatbench::bench {

int RunIdentifyJob(IdentifyRequest request, int jobs, const std::string& out_dir) {
  damper::IdentifyOptions& opt = request.options;
  opt.map = [jobs](std::size_t n, const std::function<void(std::size_t)>& fn) { ParallelFor(n, jobs, fn); };
  opt.Validate();
  ChosenModels(request.model);  // an unknown model, before anything is read
  if (!out_dir.empty()) CheckResultsDirReplaceable(out_dir);
  const int report_every = std::max(1, opt.pso.iterations / 5);
  const auto progress = [&](std::string_view stage, const damper::PsoProgress& p) {
    if (p.iteration % report_every != 0 && p.iteration != p.iterations) return;
    std::fprintf(stderr, "[identify] %s: PSO iteration %d/%d, best SSE %.6g N^2\n", std::string(stage).c_str(),
                 p.iteration, p.iterations, p.best_value);
  };
  const IdentifyStudy study = RunIdentify(request, [](const std::string& line) { std::cerr << line << "\n"; }, progress);
  return FinishIdentifyJob(RenderIdentify(study, request, &std::cerr), study.usable(), out_dir);
}

int FinishIdentifyJob(const IdentifyReport& report, bool usable, const std::string& out_dir) {
  WriteResultsDir(out_dir, report.files);
  std::cout << report.markdown;
  std::cerr << "wrote " << out_dir << "\n";
  return usable ? 0 : 1;
}

}  // namespace seatbench::bench
