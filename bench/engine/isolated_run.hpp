#pragma once
// One run in a child process (`seatbench run --isolate`): the law that crashes (a signal, an
// abort, an exit) ends its own process, not the job. The child runs Simulate and sends the
// whole RunOutput back through a pipe; the parent's result is then bitwise the run's in
// process. A law's thrown failure (ControllerError) is thrown again in the parent, as without
// isolation.
#include <atomic>
#include <string>
#include <string_view>

#include "bench/engine/simulation.hpp"

namespace seatbench::bench {

// Simulate(spec, controller, road, log, stop) in a child process. A child that ends without
// sending its output (killed by a signal, exit) gives a run with status kDiverged, no series
// and a message naming `law` and how its process ended.
RunOutput SimulateIsolated(const RunSpec& spec, controllers::Controller& controller, const scenarios::RoadProfile& road,
                           SeriesLog log, const std::atomic<int>* stop, const std::string& law);

// the bytes a child sends for `out`, and back (throws std::runtime_error on a short or malformed message)
std::string EncodeRunOutput(const RunOutput& out);
RunOutput DecodeRunOutput(std::string_view bytes);

}  // namespace seatbench::bench
