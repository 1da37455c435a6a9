#pragma once
// The real-time loop (`seatbench realtime`): the control model — observation → law → gate
// and inverse → command — on a wall-clock period with absolute deadlines, the plant either
// simulated in the same process (one control period of plant per cycle, as the non-real-time
// run steps it) or on the other side of a UDP link (protocol.hpp; `seatbench plant-server`
// is the reference peer). And that peer: RunPlantServer, the same plant and log as
// Simulate, its decisions read from the link.
#include <atomic>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "bench/engine/simulation.hpp"
#include "bench/realtime/deadline.hpp"
#include "bench/realtime/rt_thread.hpp"
#include "bench/realtime/udp.hpp"

namespace seatbench::bench {

struct RealtimeOptions {
  std::int64_t period_ns = 1'000'000;  // the wall-clock period of a cycle
  RtRequest rt;
  // false: cycles back to back, no sleeping (micro benchmarks: the loop's own cost)
  bool pace = true;
  std::optional<link::Endpoint> plant;  // unset: the plant in this process
  std::uint64_t plant_id = 0;           // the plant expected (ScenarioRun::fingerprint; 0: any)
  double link_timeout_s = 1.0;          // no datagram from the plant for this long: an error
  const std::atomic<int>* stop = nullptr;
  // about once a second: control samples done and in all
  std::function<void(std::int64_t done, std::int64_t total)> progress;
};

// the link to an external plant, seen from the controller
struct LinkStats {
  std::int64_t measurements = 0;     // measurements read
  std::int64_t starved_cycles = 0;   // cycles with no new measurement by their deadline (no command
                                     // sent; not in the deadline statistics)
  std::int64_t stale_datagrams = 0;  // measurements older than the newest one (late or reordered)
  std::int64_t rows_filled = 0;      // samples whose row never came: it holds the one before
  std::int64_t commands_missed_by_plant = 0;  // commands the plant did not have in time (it held the last)
  LatencyStats round_trip;                 // command sent → the plant's next measurement read
  plant::Json ToJson() const;
};

struct RealtimeOutput {
  RunOutput run;  // as Simulate's: series, status, timing (timing.wall_s is the paced run's)
  RtGrant grant;
  DeadlineStats deadlines;
  std::vector<CycleStamps> cycles;  // each cycle's stamps (in-process: cycle k is sample k)
  std::int64_t held_commands = 0;  // in-process plant: cycles whose late command the plant did not get
  std::optional<LinkStats> link;   // external plant
};

// The in-process plant: cycle k computes the command from sample k and, when it is ready
// before the next release, holds it for period k; a late command (a missed deadline) does not
// reach the plant, which keeps the last one (cycle 0's always applies). Without a miss the run
// is Simulate's, bitwise. The external plant: each cycle answers the newest measurement;
// the series are the plant's rows. Throws like Simulate, std::invalid_argument for options
// that are not ones, std::runtime_error when the plant link fails (no answer, a rejected
// hello, a session the plant ended early), link::ProtocolError for a malformed datagram from the
// plant. The plant is told to stop however the run ends.
RealtimeOutput RunRealtime(const RunSpec& spec, controllers::Controller& controller,
                           const scenarios::RoadProfile& road, const RealtimeOptions& options,
                           SeriesLog log = SeriesLog::kAll);

struct PlantServerOptions {
  link::Endpoint listen{"127.0.0.1", 47800};
  // a command not there this many of the controller's periods (its hello's) after the
  // measurement it answers is missing: the plant holds the last one and counts it
  double timeout_periods = 3.0;
  double idle_timeout_s = 1.0;  // nothing from the controller for this long ends the session
  std::uint64_t plant_id = 0;   // this plant's fingerprint: a hello expecting another is rejected
  // fault injection (tests): these commands are ignored as if lost, these measurements not sent
  std::vector<std::uint32_t> drop_commands, drop_measurements;
  int sessions = 0;  // sessions to serve; 0: until `stop`
  const std::atomic<int>* stop = nullptr;
  std::function<void(int port)> on_listening;
  std::function<void(const std::string& line)> log;  // one line per session event
};

struct PlantSession {
  std::int64_t samples = 0;          // control samples simulated
  std::int64_t commands_missed = 0;  // held for a missing command
  std::int64_t stale_commands = 0;   // arrived after their sample
  std::int64_t ignored = 0;          // datagrams from others than the session's controller
  bool diverged = false;
  std::string ended;  // "run complete", "stop from the controller", "no command for 1 s", ...
};

// serves plant sessions on `listen`: a hello whose control period, sample count and plant
// fingerprint match starts one, the plant (with `road`) runs the session's RunLoop, and each
// measurement waits for its command. Between sessions anything else is logged and ignored; in a
// session, datagrams from others than its controller are ignored (counted). Throws
// link::ProtocolError for a malformed datagram from the session's controller,
// std::invalid_argument when it cannot listen.
std::vector<PlantSession> RunPlantServer(const RunSpec& spec, const scenarios::RoadProfile& road,
                                         const PlantServerOptions& options);

}  // namespace seatbench::bench
