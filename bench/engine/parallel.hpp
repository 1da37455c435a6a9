#pragma once
// Runs independent work items on a few threads. Each item writes only its own result slot,
// so the outcome does not depend on the thread count or the order of completion.
#include <cstddef>
#include <functional>

namespace seatbench::bench {

// calls fn(i) for i in [0, n) on min(jobs, n) threads (jobs ≤ 1: in order on this thread);
// after a failure no new item starts, and the first exception is rethrown once all
// threads have stopped
void ParallelFor(std::size_t n, int jobs, const std::function<void(std::size_t)>& fn);

}  // namespace seatbench::bench
