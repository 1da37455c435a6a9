#pragma once
// Deadline statistics of a paced loop, read the way cyclictest reports them. Each cycle k
// has a release time r_k = start + k·period and four stamps on CLOCK_MONOTONIC:
//   wake-up latency  woke − r_k        (the scheduler's and the timer's delay)
//   compute          ready − woke      (observation → law → gate, inverse → command ready;
//                                       with an external plant, also the wait for its datagram)
//   response         ready − r_k       (latency + compute: the command's age at the deadline)
//   cycle            end − r_k         (all the cycle's work: the simulated plant, the log)
// A cycle misses its deadline when its response exceeds the period (the command is not
// ready before the next release); it overruns when its cycle exceeds the period (the next
// cycle starts late). Only the cycles given count: with an external plant, a cycle that had no
// measurement to answer is not the controller's (LinkStats::starved_cycles).
#include <cstdint>
#include <span>
#include <vector>

#include "bench/engine/simulation.hpp"
#include "plant/param_json.hpp"

namespace seatbench::bench {

struct CycleStamps {
  std::int64_t index = 0;  // k: the cycle's place on the release grid
  std::int64_t release_ns = 0;
  std::int64_t woke_ns = 0;
  std::int64_t ready_ns = 0;
  std::int64_t end_ns = 0;
};

// mean, p50, p99, p99.9 and max in µs ("mean_us", ...)
plant::Json LatencyJsonUs(const LatencyStats& s);

struct DeadlineStats {
  double period_s = 0.0;
  std::int64_t cycles = 0;
  double mean_period_s = 0.0;  // (last wake − first wake) / (last index − first index)
  LatencyStats wake_latency, compute, response, cycle;
  std::int64_t misses = 0;            // response > period
  std::int64_t longest_miss_run = 0;  // consecutive misses
  std::int64_t overruns = 0;          // cycle > period
  // response times in bins of histogram_bin_us from 0; the last bin counts everything at or
  // beyond its lower edge (twice the period)
  double histogram_bin_us = 1.0;
  std::vector<std::int64_t> histogram;
  plant::Json ToJson() const;
};

DeadlineStats ComputeDeadlineStats(std::span<const CycleStamps> cycles, std::int64_t period_ns);

}  // namespace seatbench::bench
