#include "bench/jobs/interrupt.hpp"

#include <csignal>

namespace seatbench::bench {

namespace {

std::atomic<int> g_signal{0};
static_assert(std::atomic<int>::is_always_lock_free, "the signal handler needs a lock-free flag");

extern "C" void OnSignal(int signal) { g_signal.store(signal, std::memory_order_relaxed); }

}  // namespace

const std::atomic<int>& InstallInterruptHandler() {
  g_signal.store(0);
  struct sigaction action = {};
  action.sa_handler = OnSignal;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_RESETHAND;
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
  return g_signal;
}

}  // namespace seatbench::bench
