#include "bench/realtime/deadline.hpp"

#include <algorithm>
#include <cmath>

namespace seatbench::bench {

plant::Json LatencyJsonUs(const LatencyStats& s) {
  return {{"mean_us", s.mean_s * 1e6}, {"p50_us", s.p50_s * 1e6}, {"p99_us", s.p99_s * 1e6},
          {"p999_us", s.p999_s * 1e6}, {"max_us", s.max_s * 1e6}};
}

DeadlineStats ComputeDeadlineStats(std::span<const CycleStamps> cycles, std::int64_t period_ns) {
  DeadlineStats st;
  st.period_s = static_cast<double>(period_ns) * 1e-9;
  st.cycles = static_cast<std::int64_t>(cycles.size());
  if (cycles.empty()) return st;
  std::vector<std::int64_t> latency, compute, response, cycle;
  for (auto* v : {&latency, &compute, &response, &cycle}) v->reserve(cycles.size());
  const auto bins = static_cast<std::size_t>(std::max<std::int64_t>(2 * period_ns / 1000, 1)) + 1;
  st.histogram.assign(bins, 0);
  std::int64_t run = 0;
  for (const CycleStamps& c : cycles) {
    latency.push_back(c.woke_ns - c.release_ns);
    compute.push_back(c.ready_ns - c.woke_ns);
    response.push_back(c.ready_ns - c.release_ns);
    cycle.push_back(c.end_ns - c.release_ns);
    const bool miss = response.back() > period_ns;
    run = miss ? run + 1 : 0;
    st.misses += miss ? 1 : 0;
    st.longest_miss_run = std::max(st.longest_miss_run, run);
    st.overruns += cycle.back() > period_ns ? 1 : 0;
    const auto bin = static_cast<std::size_t>(std::max<std::int64_t>(response.back(), 0) / 1000);
    ++st.histogram[std::min(bin, bins - 1)];
  }
  if (cycles.back().index > cycles.front().index) {
    st.mean_period_s = static_cast<double>(cycles.back().woke_ns - cycles.front().woke_ns) * 1e-9 /
                       static_cast<double>(cycles.back().index - cycles.front().index);
  }
  st.wake_latency = ComputeLatencyStats(std::move(latency));
  st.compute = ComputeLatencyStats(std::move(compute));
  st.response = ComputeLatencyStats(std::move(response));
  st.cycle = ComputeLatencyStats(std::move(cycle));
  return st;
}

plant::Json DeadlineStats::ToJson() const {
  // the histogram up to its last non-empty bin
  std::size_t used = histogram.size();
  while (used > 0 && histogram[used - 1] == 0) --used;
  return {{"period_us", period_s * 1e6},
          {"cycles", cycles},
          {"mean_period_us", mean_period_s * 1e6},
          {"misses", misses},
          {"longest_miss_run", longest_miss_run},
          {"overruns", overruns},
          {"wake_latency", LatencyJsonUs(wake_latency)},
          {"compute", LatencyJsonUs(compute)},
          {"response", LatencyJsonUs(response)},
          {"cycle", LatencyJsonUs(cycle)},
          {"response_histogram",
           {{"bin_us", histogram_bin_us},
            {"last_bin_from_us", static_cast<double>(histogram.empty() ? 0 : histogram.size() - 1) * histogram_bin_us},
            {"counts", std::vector<std::int64_t>(histogram.begin(), histogram.begin() + static_cast<std::ptrdiff_t>(used))}}}};
}

}  // namespace seatbench::bench
