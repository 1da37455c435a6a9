#pragma once
// What `seatbench realtime` prints and writes: the headline (deadlines the way cyclictest
// reads them, the link, the comfort figures), the response-time histogram as CSV, and the
// page (report.html) with the histogram drawn against the period.
#include <string>

#include "bench/engine/metrics.hpp"
#include "bench/realtime/realtime.hpp"

namespace seatbench::bench {

struct RealtimeRunInfo {
  std::string controller, scenario, layer;
  std::string plant;  // "this process" or "udp://HOST:PORT"
  double duration_s = 0.0;
};

// a few lines of plain text: the run, the scheduling it got (and what was refused), the
// misses, a table of wake-up latency, compute, response and cycle (mean, p50, p99, p99.9,
// max in µs), the link (external plant), the comfort figures
std::string RealtimeHeadline(const RealtimeRunInfo& info, const RealtimeOutput& out, const Metrics& metrics);

// "response_us,count" per histogram bin up to the last non-empty one (the last bin of the
// histogram counts everything from its lower edge on)
std::string DeadlineHistogramCsv(const DeadlineStats& stats);

// the page: the headline, the histogram (gnuplot `gnuplot`; without it the page says so in
// `note`), the run's metrics
std::string RealtimeReportHtml(const RealtimeRunInfo& info, const RealtimeOutput& out, const Metrics& metrics,
                               const std::string& gnuplot, std::string& note);

}  // namespace seatbench::bench
