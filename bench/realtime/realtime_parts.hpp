#pragma once
// What the real-time loop's three parts share (realtime.cpp: pacing and the loop in this
// process; plant_link.cpp: the controller's end of a UDP plant; plant_server.cpp: the plant's
// end): the units, the paced loop itself and the command a plant holds before the first.
// Internal to bench/realtime.
#include <algorithm>
#include <cstdint>
#include <sstream>
#include <string>
#include <vector>

#include "bench/engine/run_loop.hpp"
#include "bench/realtime/realtime.hpp"

namespace seatbench::bench::rt_parts {

using detail::CommandHold;
using detail::Decision;

inline constexpr std::int64_t kSecondNs = 1'000'000'000;
inline constexpr double kMaxTimeoutS = 3600.0;

inline std::int64_t Nanoseconds(double s) { return static_cast<std::int64_t>(s * 1e9); }

inline std::string Seconds(double s) {
  std::ostringstream t;
  t << s << " s";
  return t.str();
}

// what a cycle did: the run is over (the cycle not counted), it ran (counted), or it had
// nothing to answer (not counted: an external plant's starved cycle)
enum class Cycle { kDone, kRan, kIdle };

// The paced loop both plants share: cycle k is released at start + k·period (absolute, so a
// late cycle does not shift the ones after it) and `cycle` runs it, filling its ready and end
// stamps. `stamps` is reserved by the caller (before the loop locks its memory).
template <class Run>
void Pace(const RealtimeOptions& o, std::int64_t expected, std::vector<CycleStamps>& stamps, Run&& cycle) {
  const std::int64_t start = MonotonicNs() + o.period_ns;
  const std::int64_t per_progress = std::max<std::int64_t>(kSecondNs / o.period_ns, 1);
  for (std::int64_t k = 0;; ++k) {
    CycleStamps s;
    s.index = k;
    if (o.pace) {
      s.release_ns = start + k * o.period_ns;
      s.woke_ns = SleepUntilNs(s.release_ns);
    } else {
      s.release_ns = s.woke_ns = MonotonicNs();
    }
    const Cycle c = cycle(s);
    if (c == Cycle::kDone) break;
    if (c == Cycle::kRan) stamps.push_back(s);
    if (o.progress && (k + 1) % per_progress == 0) o.progress(k + 1, expected);
  }
}


// the loop against a plant behind a UDP link (plant_link.cpp)
RealtimeOutput External(const RunSpec& spec, controllers::Controller& controller, const RealtimeOptions& o,
                        SeriesLog log);

}  // namespace seatbench::bench::rt_parts
