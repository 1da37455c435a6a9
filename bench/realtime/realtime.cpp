#include "bench/realtime/realtime.hpp"

#include <algorithm>
#include <sstream>
#include <stdexcept>

#include "bench/engine/run_loop.hpp"
#include "bench/realtime/protocol.hpp"

namespace seatbench::bench {

static_assert(kSeriesColumns.size() == link::kRowValues, "a measurement's row is one value per Series column");

controllers::Json LinkStats::ToJson() const {
  return {{"measurements", measurements},
          {"starved_cycles", starved_cycles},
          {"stale_datagrams", stale_datagrams},
          {"rows_filled", rows_filled},
          {"commands_missed_by_plant", commands_missed_by_plant},
          {"round_trip", LatencyJsonUs(round_trip)}};
}

namespace {

using detail::CommandHold;
using detail::Decision;

constexpr std::int64_t kSecondNs = 1'000'000'000;
constexpr double kMaxTimeoutS = 3600.0;

std::int64_t Nanoseconds(double s) { return static_cast<std::int64_t>(s * 1e9); }

std::string Seconds(double s) {
  std::ostringstream t;
  t << s << " s";
  return t.str();
}

void CheckOptions(const RealtimeOptions& o) {
  if (o.period_ns < 10'000 || o.period_ns > kSecondNs) {
    throw std::invalid_argument("--period " + std::to_string(static_cast<double>(o.period_ns) * 1e-6) +
                                " ms: a period is 0.01 ... 1000 ms");
  }
  if (!(o.link_timeout_s > 0.0 && o.link_timeout_s <= kMaxTimeoutS)) {
    throw std::invalid_argument("--link-timeout " + Seconds(o.link_timeout_s) + ": expected 0 ... 3600 s");
  }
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

// what the plant holds before its first command: 0 V on the damper, or no force on the ideal layers
Decision NoCommand(const RunSpec& spec) {
  Decision d;
  const auto layer = spec.actuation.layer;
  d.act.drives_damper = layer == controllers::ActuationLayer::kMr || layer == controllers::ActuationLayer::kHil;
  return d;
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
    CommandHold hold(NoCommand(spec));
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

// the controller's end of the link: the newest measurement, and the rows the plant logged
class ControllerLink {
 public:
  ControllerLink(const RealtimeOptions& o, double dt_ctrl_s, Series& series, LinkStats& stats)
      : o_(o), dt_ctrl_s_(dt_ctrl_s), series_(series), stats_(stats), filled_(series.size(), 0) {
    socket_.Bind({"0.0.0.0", 0});
    socket_.SetPeer(*o.plant);
    socket_.ConnectToPeer();  // the plant's datagrams only
  }

  // says hello until the plant answers with measurement 0 (or rejects the run)
  void Open(const link::Hello& hello) {
    link::Buffer b;
    const std::size_t n = link::Encode(hello, b);
    const std::int64_t give_up = MonotonicNs() + Nanoseconds(o_.link_timeout_s);
    while (!pending_) {
      if (MonotonicNs() > give_up) {
        throw std::runtime_error("no answer from the plant at udp://" + o_.plant->Text() + " in " +
                                 Seconds(o_.link_timeout_s) + " (is `seatbench plant-server` running there?)");
      }
      socket_.Send({b.data(), n});
      Read(std::min(give_up, MonotonicNs() + 100'000'000), hello);
    }
  }

  // reads what has come by `deadline_ns`; true when a newer measurement came
  bool Read(std::int64_t deadline_ns, const link::Hello& hello = {}) {
    bool fresh = false;
    for (;;) {
      auto r = socket_.Receive(rx_, fresh ? 0 : deadline_ns);
      if (!r) return fresh;
      const std::span<const unsigned char> d(rx_.data(), r->bytes);
      const link::Type type = link::Check(d);
      if (type == link::Type::kReject) Rejected(link::DecodeReject(d), hello);
      if (type != link::Type::kMeasurement) {
        throw link::ProtocolError(std::string("a ") + link::TypeName(type) +
                                  " datagram from the plant (it sends measurements and rejects)");
      }
      const link::Measurement m = link::DecodeMeasurement(d);
      last_read_ns_ = r->at_ns;
      if ((m.flags & link::kHasRow) != 0) TakeRow(m.seq - 1, m.row);
      commands_missed_ = std::max(commands_missed_, m.commands_missed);
      if (have_any_ && m.seq <= newest_seq_) {
        if ((m.flags & link::kFinal) == 0) ++stats_.stale_datagrams;  // the final comes three times
        continue;
      }
      have_any_ = true;
      newest_seq_ = m.seq;
      ++stats_.measurements;
      pending_ = m;
      read_at_ns_ = r->at_ns;
      fresh = true;
    }
  }

  std::optional<link::Measurement>& pending() noexcept { return pending_; }
  std::int64_t read_at_ns() const noexcept { return read_at_ns_; }
  std::int64_t last_read_ns() const noexcept { return last_read_ns_; }
  std::uint32_t commands_missed() const noexcept { return commands_missed_; }
  std::size_t rows() const noexcept { return rows_; }

  void Send(const link::Command& c) {
    link::Buffer b;
    socket_.Send({b.data(), link::Encode(c, b)});
    last_seq_ = c.seq;
  }
  void Stop() {
    link::Buffer b;
    socket_.Send({b.data(), link::EncodeStop(last_seq_, b)});
  }

 private:
  [[noreturn]] void Rejected(const link::Reject& j, const link::Hello& hello) {
    std::ostringstream msg;
    msg << "the plant at udp://" << o_.plant->Text() << " runs ";
    switch (j.reason) {
      case link::RejectReason::kDtCtrl:
        msg << "a control period of " << j.dt_ctrl_s << " s, this run " << hello.dt_ctrl_s << " s";
        break;
      case link::RejectReason::kSamples: msg << j.samples << " control samples, this run " << hello.samples; break;
      case link::RejectReason::kPlant:
        msg << "another plant (fingerprint " << std::hex << j.plant_id << ", this run expects " << hello.plant_id
            << std::dec << ": the scenario, layer, seed or a parameter differs)";
        break;
    }
    msg << " (start both with the same parameters, --scenario, --layer, --seed and --duration)";
    throw std::runtime_error(msg.str());
  }

  // the plant's row of sample k; a sample whose row has not come holds the row before (and takes
  // its own when it comes late)
  void TakeRow(std::uint32_t k, const std::array<double, link::kRowValues>& row) {
    if (k >= series_.size()) {
      throw link::ProtocolError("measurement datagram " + std::to_string(k + 1) + ": field 'seq' is beyond the run's " +
                                std::to_string(series_.size()) + " samples");
    }
    if (k < rows_) {
      if (filled_[k] != 0) {
        filled_[k] = 0;
        --stats_.rows_filled;
        Write(k, row);
      }
      return;
    }
    for (; rows_ < k; ++rows_) {
      ++stats_.rows_filled;
      filled_[rows_] = 1;
      auto held = last_row_;
      held[0] = static_cast<double>(rows_) * dt_ctrl_s_;  // time_s: its own
      Write(rows_, held);
    }
    Write(k, row);
    last_row_ = row;
    rows_ = k + 1;
  }
  void Write(std::size_t k, const std::array<double, link::kRowValues>& row) {
    for (std::size_t c = 0; c < kSeriesColumns.size(); ++c) {
      auto& v = series_.*kSeriesColumns[c].member;
      if (!v.empty()) v[k] = row[c];
    }
  }

  const RealtimeOptions& o_;
  double dt_ctrl_s_;
  Series& series_;
  LinkStats& stats_;
  link::UdpSocket socket_;
  link::RxBuffer rx_{};
  std::optional<link::Measurement> pending_;
  bool have_any_ = false;
  std::uint32_t newest_seq_ = 0;
  std::uint32_t last_seq_ = 0;
  std::uint32_t commands_missed_ = 0;
  std::int64_t read_at_ns_ = 0, last_read_ns_ = 0;
  std::size_t rows_ = 0;
  std::vector<char> filled_;
  std::array<double, link::kRowValues> last_row_{};
};

RealtimeOutput External(const RunSpec& spec, controllers::Controller& controller, const RealtimeOptions& o,
                        SeriesLog log) {
  RealtimeOutput out;
  LinkStats stats;
  const damper::MrTanhDamper damper(spec.damper);
  controllers::Actuator actuator(spec.actuation, damper);
  const detail::LawHold law_hold(controller);
  const std::int64_t steps = spec.sim.ControlSteps();
  if (steps > static_cast<std::int64_t>(UINT32_MAX)) throw std::invalid_argument("a run of more than 2^32 control samples");
  out.run.series.Resize(static_cast<std::size_t>(steps), log == SeriesLog::kAll);
  ControllerLink plant(o, spec.sim.dt_ctrl_s, out.run.series, stats);
  std::vector<std::int64_t> step_ns, cycle_ns, round_trip;
  for (auto* v : {&step_ns, &cycle_ns, &round_trip}) v->reserve(static_cast<std::size_t>(steps));
  out.cycles.reserve(static_cast<std::size_t>(steps));
  const RealtimeScope scope(o.rt);
  out.grant = scope.grant();
  // the plant is told to stop however this side ends, unless it ended the run itself
  struct StopPlant {
    explicit StopPlant(ControllerLink& p) : plant(p) {}
    ControllerLink& plant;
    bool armed = true;
    StopPlant(const StopPlant&) = delete;
    StopPlant& operator=(const StopPlant&) = delete;
    ~StopPlant() {
      if (armed) plant.Stop();
    }
  } stop_plant(plant);
  const auto loop_start = std::chrono::steady_clock::now();
  plant.Open({spec.sim.dt_ctrl_s, static_cast<std::uint32_t>(steps), static_cast<std::uint32_t>(o.period_ns / 1000),
              o.plant_id});

  std::optional<link::Measurement> final;
  Pace(o, steps, out.cycles, [&](CycleStamps& s) {
    if (o.stop != nullptr && o.stop->load() != 0) {
      out.run.stopped = true;
      return Cycle::kDone;
    }
    // the newest measurement: one already read, or the first to come by the deadline
    plant.Read(0);
    if (!plant.pending()) plant.Read(s.release_ns + o.period_ns);
    if (!plant.pending()) {
      ++stats.starved_cycles;
      if (MonotonicNs() - plant.last_read_ns() > Nanoseconds(o.link_timeout_s)) {
        throw std::runtime_error("no measurement from the plant at udp://" + o.plant->Text() + " for " +
                                 Seconds(o.link_timeout_s));
      }
      return Cycle::kIdle;
    }
    const link::Measurement m = *plant.pending();
    plant.pending().reset();
    if ((m.flags & link::kFinal) != 0) {
      final = m;
      return Cycle::kDone;
    }
    controllers::Observation obs = m.obs;
    obs.dt_s = spec.sim.dt_ctrl_s;
    const std::int64_t t0 = MonotonicNs();
    const Decision d = detail::Decide(controller, actuator, obs);
    s.ready_ns = MonotonicNs();
    plant.Send({m.seq, d.act, d.sliding_surface});
    const std::int64_t sent = MonotonicNs();
    step_ns.push_back(d.step_ns);
    cycle_ns.push_back(s.ready_ns - t0);
    // the plant's answer (its next measurement), for the round trip
    if (plant.Read(o.pace ? s.release_ns + o.period_ns : sent + Nanoseconds(o.link_timeout_s))) {
      round_trip.push_back(plant.read_at_ns() - sent);
    }
    s.end_ns = MonotonicNs();
    return Cycle::kRan;
  });
  stop_plant.armed = !final.has_value();
  const std::size_t rows = plant.rows();
  detail::FinishOutput(out.run, std::chrono::duration<double>(std::chrono::steady_clock::now() - loop_start).count(),
                       static_cast<std::int64_t>(rows), spec.sim.dt_ctrl_s, std::move(step_ns), std::move(cycle_ns),
                       actuator);
  if (final && (final->flags & link::kDiverged) != 0) {
    detail::MarkDiverged(out.run, final->obs.time_s, final->obs.plant, spec.sim.divergence_bound_si);
  } else if (final && rows < static_cast<std::size_t>(steps)) {
    throw std::runtime_error("the plant at udp://" + o.plant->Text() + " ended the run after " + std::to_string(rows) +
                             " of " + std::to_string(steps) + " samples (see its log)");
  }
  stats.commands_missed_by_plant = plant.commands_missed();
  stats.round_trip = ComputeLatencyStats(std::move(round_trip));
  out.deadlines = ComputeDeadlineStats(out.cycles, o.period_ns);
  out.link = stats;
  return out;
}

// one session of the plant server with the controller that said `hello` from `peer`
PlantSession ServeSession(const RunSpec& spec, const scenarios::RoadProfile& road, const PlantServerOptions& o,
                          link::UdpSocket& socket, const link::Hello& hello) {
  const auto listed = [](const std::vector<std::uint32_t>& v, std::uint32_t k) {
    return std::find(v.begin(), v.end(), k) != v.end();
  };
  PlantSession session;
  const auto timeout_ns = std::max<std::int64_t>(
      static_cast<std::int64_t>(std::min(o.timeout_periods * hello.period_us * 1000.0, 1e3 * kSecondNs)), 100'000);
  const std::int64_t idle_ns = Nanoseconds(o.idle_timeout_s);
  link::RxBuffer rx{};
  link::Buffer tx{};
  const damper::MrTanhDamper damper(spec.damper);
  controllers::Actuator actuator(spec.actuation, damper);
  detail::WithPath(spec, actuator, [&](auto& path) {
    detail::RunLoop loop(spec, nullptr, road, actuator, path, SeriesLog::kAll, o.stop);
    CommandHold hold(NoCommand(spec));
    std::uint32_t k = 0;
    std::int64_t last_heard_ns = MonotonicNs();
    // sample k's observation (Observe() is the sample's first step, sent or not) and row k − 1
    auto measurement = [&](std::uint32_t flags) {
      link::Measurement m;
      m.seq = k;
      m.commands_missed = static_cast<std::uint32_t>(hold.held());
      m.flags = flags | (k > 0 ? link::kHasRow : 0u);
      m.obs = loop.Observe();
      if (k > 0) {
        const Series& s = loop.series();
        for (std::size_t c = 0; c < kSeriesColumns.size(); ++c) m.row[c] = (s.*kSeriesColumns[c].member)[k - 1];
      }
      return m;
    };
    while (loop.Running()) {
      const std::size_t n = link::Encode(measurement(0), tx);
      if (!listed(o.drop_measurements, k)) socket.Send({tx.data(), n});
      // its command, until the timeout
      std::optional<Decision> got;
      const std::int64_t deadline = MonotonicNs() + timeout_ns;
      while (!got && session.ended.empty()) {
        auto c = socket.Receive(rx, deadline);
        if (!c) break;
        if (!link::SameAddress(c->from, socket.peer())) {
          ++session.ignored;
          continue;
        }
        const std::span<const unsigned char> d(rx.data(), c->bytes);
        const link::Type t = link::Check(d);
        last_heard_ns = c->at_ns;
        if (t == link::Type::kStop) session.ended = "stop from the controller";
        if (t == link::Type::kHello || t == link::Type::kStop) continue;  // a hello repeated
        if (t != link::Type::kCommand) {
          throw link::ProtocolError(std::string("a ") + link::TypeName(t) +
                                    " datagram from the controller (it sends hello, command, stop)");
        }
        const link::Command cmd = link::DecodeCommand(d);
        if (cmd.seq < k) {
          ++session.stale_commands;
          continue;
        }
        if (cmd.seq > k) {
          throw link::ProtocolError("command datagram " + std::to_string(cmd.seq) +
                                    ": field 'seq' answers no measurement (the plant is at sample " + std::to_string(k) + ")");
        }
        if (listed(o.drop_commands, k)) continue;  // as if lost
        got = Decision{cmd.act, cmd.sliding_surface, -1};
      }
      if (!session.ended.empty()) break;
      if (!got && MonotonicNs() - last_heard_ns > idle_ns) {
        session.ended = "nothing from the controller for " + Seconds(o.idle_timeout_s);
        break;
      }
      loop.Apply(hold.Next(got ? &*got : nullptr));
      loop.Integrate();
      loop.EndPeriod();
      ++k;
    }
    session.samples = k;
    session.commands_missed = hold.held();
    session.diverged = loop.diverged();
    if (session.ended.empty()) {
      session.ended = session.diverged ? "the plant diverged" : k == hello.samples ? "run complete" : "stopped";
    }
    // the final measurement (a few times: a lost one would leave the controller waiting); a
    // controller that stopped the session does not wait for it
    if (session.ended != "stop from the controller") {
      const std::size_t n = link::Encode(measurement(link::kFinal | (session.diverged ? link::kDiverged : 0u)), tx);
      for (int i = 0; i < 3; ++i) socket.Send({tx.data(), n});
    }
  });
  return session;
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

std::vector<PlantSession> RunPlantServer(const RunSpec& spec, const scenarios::RoadProfile& road,
                                         const PlantServerOptions& o) {
  detail::CheckRun(spec, road);
  if (!(o.timeout_periods > 0.0 && o.timeout_periods <= 1e6)) {
    throw std::invalid_argument("--timeout must be 0 ... 1e6 periods");
  }
  if (!(o.idle_timeout_s > 0.0 && o.idle_timeout_s <= kMaxTimeoutS)) {
    throw std::invalid_argument("--idle-timeout must be 0 ... 3600 s");
  }
  link::UdpSocket socket;
  socket.Bind(o.listen);
  if (o.on_listening) o.on_listening(socket.LocalPort());
  const auto say = [&](const std::string& line) {
    if (o.log) o.log(line);
  };
  const auto steps = static_cast<std::uint32_t>(spec.sim.ControlSteps());
  std::vector<PlantSession> sessions;
  link::RxBuffer rx{};
  link::Buffer tx{};
  while (o.sessions == 0 || static_cast<int>(sessions.size()) < o.sessions) {
    if (o.stop != nullptr && o.stop->load() != 0) break;
    // a hello; anything else between sessions is said and dropped (the tail of a session, a stray datagram)
    auto r = socket.Receive(rx, MonotonicNs() + 100'000'000);
    if (!r) continue;
    const std::span<const unsigned char> hd(rx.data(), r->bytes);
    link::Hello hello;
    try {
      if (link::Check(hd) != link::Type::kHello) continue;
      hello = link::DecodeHello(hd);
    } catch (const link::ProtocolError& e) {
      say("ignored a datagram from " + link::AddressText(r->from) + ": " + e.what());
      continue;
    }
    socket.SetPeer(r->from);
    std::optional<link::RejectReason> why;
    if (hello.dt_ctrl_s != spec.sim.dt_ctrl_s) why = link::RejectReason::kDtCtrl;
    else if (hello.samples != steps) why = link::RejectReason::kSamples;
    else if (hello.plant_id != 0 && o.plant_id != 0 && hello.plant_id != o.plant_id) why = link::RejectReason::kPlant;
    if (why) {
      socket.Send({tx.data(), link::Encode(link::Reject{*why, steps, spec.sim.dt_ctrl_s, o.plant_id}, tx)});
      say("rejected a hello from " + link::AddressText(r->from) + ": it expects " + std::to_string(hello.samples) +
          " samples of " + Seconds(hello.dt_ctrl_s) + (why == link::RejectReason::kPlant ? " and another plant" : ""));
      continue;
    }
    const PlantSession session = ServeSession(spec, road, o, socket, hello);
    say("session from " + link::AddressText(r->from) + ": " + std::to_string(session.samples) + " samples, " +
        std::to_string(session.commands_missed) + " commands missed (held), " + std::to_string(session.stale_commands) +
        " late, " + std::to_string(session.ignored) + " datagrams from others ignored; " + session.ended);
    sessions.push_back(session);
  }
  return sessions;
}

}  // namespace seatbench::bench
