#pragma once
// Clean interruption of a long job by SIGINT or SIGTERM. The first signal only sets a
// flag (its signal number) that the matrix runner polls before starting each run; the
// handler is installed with SA_RESETHAND, so a second signal terminates the process at
// once (results are written atomically, so that never leaves a half-written file).
#include <atomic>

namespace seatbench::bench {

// installs the handler for SIGINT and SIGTERM (again after a previous signal) and clears
// the flag; returns the flag: 0, or the number of the first signal received
const std::atomic<int>& InstallInterruptHandler();

}  // namespace seatbench::bench
