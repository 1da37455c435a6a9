#pragma once
// `seatbench identify`, whole: the results folder checked, the study run with its progress on
// stderr, report.md on stdout, the folder written.
#include <string>

#include "bench/studies/identify.hpp"

namespace seatbench::bench {

// `jobs`: threads evaluating each swarm (results do not depend on it); returns 0, or 1 when no
// fitted model is a usable damper; throws std::invalid_argument on unusable input
int RunIdentifyJob(IdentifyRequest request, int jobs, const std::string& out_dir);

struct IdentifyReport;
// the end of an identify job (rig series or datasheet points): the report's files written to
// `out_dir` in one step, report.md on stdout; returns 0, or 1 when the fit is not `usable`
int FinishIdentifyJob(const IdentifyReport& report, bool usable, const std::string& out_dir);

}  // namespace seatbench::bench
