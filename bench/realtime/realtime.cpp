#include "bench/realtime/realtime.hpp"

#include <stdexcept>

#include "bench/realtime/realtime_parts.hpp"

namespace seatbench::bench {

// the loop's shared pieces (realtime_parts.hpp)
using namespace rt_parts;

namespace {

void CheckOptions(const RealtimeOptions& o) {
  if (o.period_ns < 10'000 || o.period_ns > kSecondNs) {
    throw std::invalid_argument("--period " + std::to_string(static_cast<double>(o.period_ns) * 1e-6) +
                                " ms: a period is 0.01 ... 1000 ms");
  }
  if (!(o.link_timeout_s > 0.0 && o.link_timeout_s <= kMaxTimeoutS)) {
    throw std::invalid_argument("--link-timeout " + Seconds(o.link_timeout_s) + ": expected 0 ... 3600 s");
  }
}

RealtimeOutput InProcess(const RunSpec& spec, controllers::Controller& controller, const scenarios::RoadProfile& road,
                         const RealtimeOptions& o, SeriesLog log) {
  RealtimeOutput out;
  const damper::MrTanhDamper damper(spec.damper);
  controllers::Actuator actuator(spec.actuation, damper);
  const detail::LawHold law_hold(controller);
  detail::WithPath(spec, actuator, [&](auto& path) {
    detail::RunLoop loop(spec, &controller, road, actuator, path, log, o.stop);
    out.cycles.reserve(static_cast<std::size_t>(spec.sim.ControlSteps()));
    // after the run's buffers are allocated: a memory lock need not cover later growth
    const RealtimeScope scope(o.rt);
    out.grant = scope.grant();
    CommandHold hold(detail::IdleDecision(spec));
    Pace(o, spec.sim.ControlSteps(), out.cycles, [&](CycleStamps& s) {
      if (!loop.Running()) return Cycle::kDone;
      loop.Observe();
      const Decision d = loop.Decide();
      s.ready_ns = MonotonicNs();
      // a command too late for its period does not reach the plant (cycle 0's always does)
      const bool late = s.index > 0 && s.ready_ns - s.release_ns > o.period_ns;
      loop.Apply(hold.Next(late ? nullptr : &d, d.step_ns));
      loop.Integrate();
      loop.EndPeriod();
      s.end_ns = MonotonicNs();
      return Cycle::kRan;
    });
    out.held_commands = hold.held();
    out.run = loop.Finish();
    out.deadlines = ComputeDeadlineStats(out.cycles, o.period_ns);
  });
  return out;
}

}  // namespace

RealtimeOutput RunRealtime(const RunSpec& spec, controllers::Controller& controller, const scenarios::RoadProfile& road,
                           const RealtimeOptions& options, SeriesLog log) {
  CheckOptions(options);
  if (options.plant) {
    spec.Validate();
    return External(spec, controller, options, log);
  }
  detail::CheckRun(spec, road);
  return InProcess(spec, controller, road, options, log);
}

}  // namespace seatbench::bench
