#pragma once
// What a real-time loop asks of the operating system, and the clock it paces itself by:
// locked memory, a real-time scheduling class and one CPU for the calling thread, each
// granted or refused with the reason (an unprivileged process, a container); and absolute
// sleeps on CLOCK_MONOTONIC.
#include <cstdint>
#include <string>
#include <vector>

#include "plant/param_json.hpp"

namespace seatbench::bench {

struct RtRequest {
  bool lock_memory = true;  // mlockall(MCL_CURRENT | MCL_FUTURE)
  int priority = 0;         // SCHED_FIFO at 1 … 99; 0: stay in the normal class
  int cpu = -1;             // pin the calling thread to this CPU; -1: any
};

// what the loop got; every refusal is one sentence naming the call, its error and what would
// allow it
struct RtGrant {
  bool memory_locked = false;
  std::string scheduler = "SCHED_OTHER";
  int priority = 0;
  int cpu = -1;
  // the thread's timer slack while the loop runs (Linux lets a normal thread's timers fire up
  // to 50 µs late by default; the loop asks for 1 ns, PR_SET_TIMERSLACK)
  long timer_slack_ns = 0;
  std::vector<std::string> refusals;
  plant::Json ToJson() const;
};

// Takes what `request` asks for the calling thread for as long as it lives, and gives it back
// (memory unlocked, the thread's former policy and CPUs) when destroyed. A request the
// machine cannot meet (no CAP_SYS_NICE, no CAP_IPC_LOCK, a CPU the process may not use) is a
// refusal in grant(), not an error; a request that is not one (priority outside 0 … 99, a CPU
// number below -1) throws std::invalid_argument.
class RealtimeScope {
 public:
  explicit RealtimeScope(const RtRequest& request);
  RealtimeScope(const RealtimeScope&) = delete;
  RealtimeScope& operator=(const RealtimeScope&) = delete;
  ~RealtimeScope();
  const RtGrant& grant() const noexcept { return grant_; }

 private:
  RtGrant grant_;
  int old_policy_ = 0;
  int old_priority_ = 0;
  long old_slack_ns_ = 0;
  bool restore_sched_ = false;
  bool restore_affinity_ = false;
  std::vector<unsigned char> old_affinity_;  // cpu_set_t bytes
};

// CLOCK_MONOTONIC in nanoseconds
std::int64_t MonotonicNs() noexcept;
// sleeps until CLOCK_MONOTONIC reads `t_ns` (clock_nanosleep, TIMER_ABSTIME; at once when it
// has passed) and returns the time it woke
std::int64_t SleepUntilNs(std::int64_t t_ns) noexcept;

}  // namespace seatbench::bench
