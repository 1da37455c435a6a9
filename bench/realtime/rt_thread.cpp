#include "bench/realtime/rt_thread.hpp"

#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>
#include <sys/prctl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <ctime>
#include <stdexcept>

namespace seatbench::bench {

namespace {

std::string ErrorText(int err) { return std::string(std::strerror(err)); }

}  // namespace

plant::Json RtGrant::ToJson() const {
  return {{"memory_locked", memory_locked},
          {"scheduler", scheduler},
          {"priority", priority},
          {"cpu", cpu < 0 ? plant::Json(nullptr) : plant::Json(cpu)},
          {"timer_slack_ns", timer_slack_ns},
          {"refusals", refusals}};
}

RealtimeScope::RealtimeScope(const RtRequest& request) {
  const int max_priority = sched_get_priority_max(SCHED_FIFO);
  if (request.priority < 0 || request.priority > max_priority) {
    throw std::invalid_argument("--rt-priority " + std::to_string(request.priority) + ": SCHED_FIFO priorities are 1 ... " +
                                std::to_string(max_priority) + " (0: the normal scheduling class)");
  }
  if (request.cpu < -1 || request.cpu >= CPU_SETSIZE) {
    throw std::invalid_argument("--cpu " + std::to_string(request.cpu) + ": a CPU number is 0 ... " +
                                std::to_string(CPU_SETSIZE - 1) + " (-1: any CPU)");
  }
  old_slack_ns_ = prctl(PR_GET_TIMERSLACK, 0, 0, 0, 0);
  prctl(PR_SET_TIMERSLACK, 1UL, 0, 0, 0);
  grant_.timer_slack_ns = prctl(PR_GET_TIMERSLACK, 0, 0, 0, 0);
  if (request.lock_memory) {
    if (mlockall(MCL_CURRENT | MCL_FUTURE) == 0) {
      grant_.memory_locked = true;
    } else {
      const int err = errno;
      grant_.refusals.push_back("memory not locked (mlockall: " + ErrorText(err) +
                                "; needs CAP_IPC_LOCK or a memlock limit above the process size, ulimit -l): page "
                                "faults may stall a cycle");
    }
  }
  if (request.priority > 0) {
    sched_param old{};
    pthread_getschedparam(pthread_self(), &old_policy_, &old);
    old_priority_ = old.sched_priority;
    sched_param p{};
    p.sched_priority = request.priority;
    if (const int err = pthread_setschedparam(pthread_self(), SCHED_FIFO, &p); err == 0) {
      grant_.scheduler = "SCHED_FIFO";
      grant_.priority = request.priority;
      restore_sched_ = true;
    } else {
      grant_.refusals.push_back("SCHED_FIFO priority " + std::to_string(request.priority) +
                                " refused (pthread_setschedparam: " + ErrorText(err) +
                                "; needs root, CAP_SYS_NICE or an rtprio limit, ulimit -r; in a container "
                                "--cap-add SYS_NICE): running at normal priority");
    }
  }
  if (request.cpu >= 0) {
    cpu_set_t old;
    CPU_ZERO(&old);
    pthread_getaffinity_np(pthread_self(), sizeof old, &old);
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET(static_cast<std::size_t>(request.cpu), &set);
    if (const int err = pthread_setaffinity_np(pthread_self(), sizeof set, &set); err == 0) {
      grant_.cpu = request.cpu;
      old_affinity_.resize(sizeof old);
      std::memcpy(old_affinity_.data(), &old, sizeof old);
      restore_affinity_ = true;
    } else {
      grant_.refusals.push_back("not pinned to CPU " + std::to_string(request.cpu) + " (pthread_setaffinity_np: " +
                                ErrorText(err) + "; this process may use " + std::to_string(CPU_COUNT(&old)) +
                                " CPUs, see nproc and taskset -p): running on any CPU");
    }
  }
}

RealtimeScope::~RealtimeScope() {
  if (restore_affinity_) {
    cpu_set_t old;
    std::memcpy(&old, old_affinity_.data(), sizeof old);
    pthread_setaffinity_np(pthread_self(), sizeof old, &old);
  }
  if (restore_sched_) {
    sched_param p{};
    p.sched_priority = old_priority_;
    pthread_setschedparam(pthread_self(), old_policy_, &p);
  }
  if (grant_.memory_locked) munlockall();
  if (old_slack_ns_ > 0) prctl(PR_SET_TIMERSLACK, static_cast<unsigned long>(old_slack_ns_), 0, 0, 0);
}

std::int64_t MonotonicNs() noexcept {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

std::int64_t SleepUntilNs(std::int64_t t_ns) noexcept {
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(t_ns / 1'000'000'000);
  ts.tv_nsec = static_cast<long>(t_ns % 1'000'000'000);
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
  return MonotonicNs();
}

}  // namespace seatbench::bench
