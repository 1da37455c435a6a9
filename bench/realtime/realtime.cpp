#include "bench/realtime/realtime.hpp"

#include <arpa/inet.h>

#include <algorithm>
#include <sstream>
#include <stdexcept>

#include "bench/engine/run_loop.hpp"
#include "bench/realtime/protocol.hpp"

namespace seatbench::bench {

controllers::Json LinkStats::ToJson() const {
  return {{"measurements", measurements},
          {"starved_cycles", starved_cycles},
          {"stale_datagrams", stale_datagrams},
          {"rows_filled", rows_filled},
          {"commands_missed_by_plant", commands_missed_by_plant},
          {"round_trip", LatencyJsonUs(round_trip)}};
}

namespace {

using detail::Decision;

constexpr std::int64_t kSecondNs = 1'000'000'000;

void CheckOptions(const RealtimeOptions& o) {
  if (o.period_ns < 10'000 || o.period_ns > kSecondNs) {
    throw std::invalid_argument("--period " + std::to_string(static_cast<double>(o.period_ns) * 1e-6) +
                                " ms: a period is 0.01 ... 1000 ms");
  }
  if (!(o.link_timeout_s > 0.0)) throw std::invalid_argument("--link-timeout must be above 0 s");
}

// The paced loop both plants share: cycle k is released at start + k·period (absolute, so a
// late cycle does not shift the ones after it) and `cycle` runs it, filling its ready and end
// stamps; it returns false (that cycle not counted) when the run is over. Stamps are kept in
// a buffer reserved for `expected` cycles.
template <class Cycle>
std::vector<CycleStamps> Pace(const RealtimeOptions& o, std::int64_t expected, Cycle&& cycle) {
  std::vector<CycleStamps> stamps;
  stamps.reserve(static_cast<std::size_t>(expected) + 64);
  const std::int64_t start = MonotonicNs() + o.period_ns;
  const std::int64_t per_progress = std::max<std::int64_t>(kSecondNs / o.period_ns, 1);
  for (std::int64_t k = 0;; ++k) {
    CycleStamps s;
    if (o.pace) {
      s.release_ns = start + k * o.period_ns;
      s.woke_ns = SleepUntilNs(s.release_ns);
    } else {
      s.release_ns = s.woke_ns = MonotonicNs();
    }
    if (!cycle(s)) break;
    stamps.push_back(s);
    if (o.progress && (k + 1) % per_progress == 0) o.progress(k + 1, expected);
  }
  return stamps;
}

RealtimeOutput InProcess(const RunSpec& spec, controllers::Controller& controller, const scenarios::RoadProfile& road,
                         const RealtimeOptions& o, SeriesLog log) {
  RealtimeOutput out;
  const damper::MrTanhDamper damper(spec.damper);
  controllers::Actuator actuator(spec.actuation, damper);
  const detail::LawHold hold(controller);
  const RealtimeScope scope(o.rt);
  out.grant = scope.grant();
  detail::WithPath(spec, actuator, [&](auto& path) {
    detail::RunLoop loop(spec, &controller, road, actuator, path, log, o.stop);
    Decision held;
    bool first = true;
    out.cycles = Pace(o, spec.sim.ControlSteps(), [&](CycleStamps& s) {
      if (!loop.Running()) return false;
      loop.Observe();
      Decision d = loop.Decide();
      s.ready_ns = MonotonicNs();
      // too late for its period: the plant keeps the last command
      if (!first && s.ready_ns - s.release_ns > o.period_ns) {
        d = held;
        ++out.held_commands;
      }
      loop.Apply(d);
      held = d;
      first = false;
      loop.Integrate();
      loop.EndPeriod();
      s.end_ns = MonotonicNs();
      return true;
    });
    out.run = loop.Finish();
    out.deadlines = ComputeDeadlineStats(out.cycles, o.period_ns);
  });
  return out;
}

// what the plant holds before its first command: 0 V on the damper, or no force on the ideal layers
Decision NoCommand(const RunSpec& spec) {
  Decision d;
  const auto layer = spec.actuation.layer;
  d.act.drives_damper = layer == controllers::ActuationLayer::kMr || layer == controllers::ActuationLayer::kHil;
  return d;
}

// the controller's end of the link: the newest measurement, and the rows the plant logged
class ControllerLink {
 public:
  ControllerLink(const RealtimeOptions& o, Series& series, LinkStats& stats)
      : o_(o), series_(series), stats_(stats) {
    socket_.Bind({"0.0.0.0", 0});
    socket_.SetPeer(*o.plant);
  }

  // says hello until the plant answers with measurement 0 (or rejects the run)
  void Open(const link::Hello& hello) {
    link::Buffer b;
    const std::size_t n = link::Encode(hello, b);
    const std::int64_t give_up = MonotonicNs() + static_cast<std::int64_t>(o_.link_timeout_s * 1e9);
    while (!pending_) {
      if (MonotonicNs() > give_up) {
        throw std::runtime_error("no answer from the plant at udp://" + o_.plant->Text() + " in " +
                                 Seconds(o_.link_timeout_s) + " (is `seatbench plant-server` running there?)");
      }
      socket_.Send({b.data(), n});
      Read(std::min(give_up, MonotonicNs() + 100'000'000), hello.dt_ctrl_s, hello.samples);
    }
  }

  // reads what has come by `deadline_ns`; true when a newer measurement came
  bool Read(std::int64_t deadline_ns, double dt_ctrl_s = 0.0, std::uint32_t samples = 0) {
    bool fresh = false;
    for (;;) {
      auto r = socket_.Receive(rx_, fresh ? 0 : deadline_ns);
      if (!r) return fresh;
      const std::span<const unsigned char> d(rx_.data(), r->bytes);
      const link::Type type = link::Check(d);
      if (type == link::Type::kReject) {
        const link::Reject j = link::DecodeReject(d);
        std::ostringstream msg;
        msg << "the plant at udp://" << o_.plant->Text() << " runs ";
        if (j.reason == link::RejectReason::kDtCtrl) {
          msg << "a control period of " << j.dt_ctrl_s << " s, this run " << dt_ctrl_s << " s";
        } else {
          msg << j.samples << " control samples, this run " << samples;
        }
        msg << " (start both with the same parameters and --duration)";
        throw std::runtime_error(msg.str());
      }
      if (type != link::Type::kMeasurement) {
        throw link::ProtocolError(std::string("a ") + link::TypeName(type) + " datagram from the plant (it sends measurements and rejects)");
      }
      link::Measurement m = link::DecodeMeasurement(d);
      last_read_ns_ = r->at_ns;
      if (have_any_ && m.seq <= newest_seq_) {
        ++stats_.stale_datagrams;
        continue;
      }
      if ((m.flags & link::kHasRow) != 0) TakeRow(m.seq - 1, m.row);
      have_any_ = true;
      newest_seq_ = m.seq;
      commands_missed_ = m.commands_missed;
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
  }
  void Stop(std::uint32_t seq) {
    link::Buffer b;
    socket_.Send({b.data(), link::EncodeStop(seq, b)});
  }

  static std::string Seconds(double s) {
    std::ostringstream t;
    t << s << " s";
    return t.str();
  }

 private:
  // the plant's row of sample k; samples whose measurement was lost hold the row before
  void TakeRow(std::uint32_t k, const std::array<double, link::kRowValues>& row) {
    if (k >= series_.size()) {
      throw link::ProtocolError("measurement datagram " + std::to_string(k + 1) + ": field 'seq' is beyond the run's " +
                                std::to_string(series_.size()) + " samples");
    }
    for (; rows_ < k; ++rows_) {
      ++stats_.rows_filled;
      Write(rows_, last_row_);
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
  Series& series_;
  LinkStats& stats_;
  link::UdpSocket socket_;
  link::RxBuffer rx_{};
  std::optional<link::Measurement> pending_;
  bool have_any_ = false;
  std::uint32_t newest_seq_ = 0;
  std::uint32_t commands_missed_ = 0;
  std::int64_t read_at_ns_ = 0, last_read_ns_ = 0;
  std::size_t rows_ = 0;
  std::array<double, link::kRowValues> last_row_{};
};

RealtimeOutput External(const RunSpec& spec, controllers::Controller& controller, const RealtimeOptions& o,
                        SeriesLog log) {
  RealtimeOutput out;
  LinkStats stats;
  const damper::MrTanhDamper damper(spec.damper);
  controllers::Actuator actuator(spec.actuation, damper);
  const detail::LawHold hold(controller);
  const std::int64_t steps = spec.sim.ControlSteps();
  if (steps > static_cast<std::int64_t>(UINT32_MAX)) throw std::invalid_argument("a run of more than 2^32 control samples");
  out.run.series.Resize(static_cast<std::size_t>(steps), log == SeriesLog::kAll);
  ControllerLink plant(o, out.run.series, stats);
  const RealtimeScope scope(o.rt);
  out.grant = scope.grant();
  const auto loop_start = std::chrono::steady_clock::now();
  plant.Open({spec.sim.dt_ctrl_s, static_cast<std::uint32_t>(steps), static_cast<std::uint32_t>(o.period_ns / 1000)});

  std::vector<std::int64_t> step_ns, cycle_ns, round_trip;
  for (auto* v : {&step_ns, &cycle_ns, &round_trip}) v->reserve(static_cast<std::size_t>(steps));
  std::optional<link::Measurement> final;
  std::uint32_t last_seq = 0;
  out.cycles = Pace(o, steps, [&](CycleStamps& s) {
    if (o.stop != nullptr && o.stop->load() != 0) {
      plant.Stop(last_seq);
      out.run.stopped = true;
      return false;
    }
    // the newest measurement: one already read, or the first to come by the deadline
    plant.Read(0);
    if (!plant.pending()) plant.Read(s.release_ns + o.period_ns);
    if (!plant.pending()) {
      ++stats.starved_cycles;
      s.ready_ns = s.end_ns = MonotonicNs();
      if (s.end_ns - plant.last_read_ns() > static_cast<std::int64_t>(o.link_timeout_s * 1e9)) {
        throw std::runtime_error("no measurement from the plant at udp://" + o.plant->Text() + " for " +
                                 ControllerLink::Seconds(o.link_timeout_s));
      }
      return true;
    }
    const link::Measurement m = *plant.pending();
    plant.pending().reset();
    if ((m.flags & link::kFinal) != 0) {
      final = m;
      return false;
    }
    controllers::Observation obs = m.obs;
    obs.dt_s = spec.sim.dt_ctrl_s;
    const std::int64_t t0 = MonotonicNs();
    const Decision d = detail::Decide(controller, actuator, obs);
    s.ready_ns = MonotonicNs();
    plant.Send({m.seq, d.act, d.sliding_surface});
    last_seq = m.seq;
    step_ns.push_back(d.step_ns);
    cycle_ns.push_back(s.ready_ns - t0);
    const std::int64_t sent = MonotonicNs();
    // the plant's answer (its next measurement), for the round trip
    if (plant.Read(o.pace ? s.release_ns + o.period_ns : sent + static_cast<std::int64_t>(o.link_timeout_s * 1e9))) {
      round_trip.push_back(plant.read_at_ns() - sent);
    }
    s.end_ns = MonotonicNs();
    return true;
  });
  out.run.timing.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - loop_start).count();
  const std::size_t rows = plant.rows();
  out.run.timing.realtime_factor =
      out.run.timing.wall_s > 0.0 ? static_cast<double>(rows) * spec.sim.dt_ctrl_s / out.run.timing.wall_s : 0.0;
  out.run.series.Truncate(rows);
  out.run.timing.controller_step = ComputeLatencyStats(std::move(step_ns));
  out.run.timing.control_cycle = ComputeLatencyStats(std::move(cycle_ns));
  out.run.inverse_calls = actuator.inverse().call_count();
  out.run.inverse_fallbacks = actuator.inverse().fallback_count();
  if (final && (final->flags & link::kDiverged) != 0) {
    out.run.status = RunStatus::kDiverged;
    out.run.failure.time_s = final->obs.time_s;
    for (std::size_t i = 0; i < out.run.failure.state.size(); ++i) out.run.failure.state[i] = final->obs.plant[static_cast<int>(i)];
    std::ostringstream msg;
    msg << "the plant diverged at t = " << final->obs.time_s << " s: state [z_s, zs_dot, z_v, zv_dot, z_t, zt_dot] = ["
        << final->obs.plant.transpose() << "]";
    out.run.message = msg.str();
  } else if (!out.run.stopped && rows < static_cast<std::size_t>(steps)) {
    out.run.stopped = true;
  }
  stats.commands_missed_by_plant = plant.commands_missed();
  stats.round_trip = ComputeLatencyStats(std::move(round_trip));
  out.deadlines = ComputeDeadlineStats(out.cycles, o.period_ns);
  out.link = stats;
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

std::vector<PlantSession> RunPlantServer(const RunSpec& spec, const scenarios::RoadProfile& road,
                                         const PlantServerOptions& o) {
  detail::CheckRun(spec, road);
  if (!(o.timeout_periods > 0.0)) throw std::invalid_argument("--timeout must be above 0 periods");
  if (!(o.idle_timeout_s > 0.0)) throw std::invalid_argument("--idle-timeout must be above 0 s");
  link::UdpSocket socket;
  socket.Bind(o.listen);
  if (o.on_listening) o.on_listening(socket.LocalPort());
  const auto say = [&](const std::string& line) {
    if (o.log) o.log(line);
  };
  const auto steps = static_cast<std::uint32_t>(spec.sim.ControlSteps());
  const auto listed = [](const std::vector<std::uint32_t>& v, std::uint32_t k) {
    return std::find(v.begin(), v.end(), k) != v.end();
  };
  std::vector<PlantSession> sessions;
  link::RxBuffer rx{};
  link::Buffer tx{};
  while (o.sessions == 0 || static_cast<int>(sessions.size()) < o.sessions) {
    if (o.stop != nullptr && o.stop->load() != 0) break;
    // a hello
    auto r = socket.Receive(rx, MonotonicNs() + 100'000'000);
    if (!r) continue;
    const std::span<const unsigned char> hd(rx.data(), r->bytes);
    const link::Type type = link::Check(hd);
    if (type != link::Type::kHello) continue;  // the rest of an earlier session
    const link::Hello hello = link::DecodeHello(hd);
    socket.SetPeer(r->from);
    if (hello.dt_ctrl_s != spec.sim.dt_ctrl_s || hello.samples != steps) {
      const link::RejectReason why =
          hello.dt_ctrl_s != spec.sim.dt_ctrl_s ? link::RejectReason::kDtCtrl : link::RejectReason::kSamples;
      socket.Send({tx.data(), link::Encode(link::Reject{why, steps, spec.sim.dt_ctrl_s}, tx)});
      say("rejected a hello: it runs " + std::to_string(hello.samples) + " samples of " + std::to_string(hello.dt_ctrl_s) +
          " s, this plant " + std::to_string(steps) + " of " + std::to_string(spec.sim.dt_ctrl_s) + " s");
      continue;
    }
    PlantSession session;
    const std::int64_t timeout_ns =
        std::max<std::int64_t>(static_cast<std::int64_t>(o.timeout_periods * hello.period_us * 1000.0), 100'000);
    const auto idle_ns = static_cast<std::int64_t>(o.idle_timeout_s * 1e9);
    const damper::MrTanhDamper damper(spec.damper);
    controllers::Actuator actuator(spec.actuation, damper);
    detail::WithPath(spec, actuator, [&](auto& path) {
      detail::RunLoop loop(spec, nullptr, road, actuator, path, SeriesLog::kAll, o.stop);
      Decision held = NoCommand(spec);
      std::uint32_t k = 0;
      std::int64_t last_command_ns = MonotonicNs();
      // sample k's observation (Observe() is the sample's first step, sent or not) and row k − 1
      auto measurement = [&](std::uint32_t flags) {
        link::Measurement m;
        m.seq = k;
        m.commands_missed = static_cast<std::uint32_t>(session.commands_missed);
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
        while (!got) {
          auto c = socket.Receive(rx, deadline);
          if (!c) break;
          const std::span<const unsigned char> d(rx.data(), c->bytes);
          const link::Type t = link::Check(d);
          if (t == link::Type::kStop) {
            session.ended = "stop from the controller";
            break;
          }
          if (t == link::Type::kHello) continue;  // the controller's hello, repeated
          if (t != link::Type::kCommand) {
            throw link::ProtocolError(std::string("a ") + link::TypeName(t) + " datagram from the controller (it sends hello, command, stop)");
          }
          const link::Command cmd = link::DecodeCommand(d);
          if (cmd.seq < k) {
            ++session.stale_commands;
            continue;
          }
          if (cmd.seq > k) {
            throw link::ProtocolError("command datagram " + std::to_string(cmd.seq) + ": field 'seq' answers no measurement (the plant is at sample " +
                                      std::to_string(k) + ")");
          }
          if (listed(o.drop_commands, k)) continue;  // as if lost
          got = Decision{cmd.act, cmd.sliding_surface, -1};
          last_command_ns = c->at_ns;
        }
        if (!session.ended.empty()) break;
        if (!got) {
          ++session.commands_missed;
          if (MonotonicNs() - last_command_ns > idle_ns) {
            session.ended = "no command for " + ControllerLink::Seconds(o.idle_timeout_s);
            break;
          }
        }
        const Decision& applied = got ? *got : held;
        loop.Apply(applied);
        held = applied;
        loop.Integrate();
        loop.EndPeriod();
        ++k;
      }
      session.samples = k;
      session.diverged = loop.diverged();
      if (session.ended.empty()) {
        session.ended = session.diverged ? "the plant diverged" : k == steps ? "run complete" : "stopped";
        socket.Send({tx.data(), link::Encode(measurement(link::kFinal | (session.diverged ? link::kDiverged : 0u)), tx)});
      }
    });
    char host[INET_ADDRSTRLEN] = "?";
    inet_ntop(AF_INET, &r->from.sin_addr, host, sizeof host);
    say("session from " + std::string(host) + ":" + std::to_string(ntohs(r->from.sin_port)) + ": " + std::to_string(session.samples) + " samples, " +
        std::to_string(session.commands_missed) + " commands missed (held), " + std::to_string(session.stale_commands) +
        " late; " + session.ended);
    sessions.push_back(session);
  }
  return sessions;
}

}  // namespace seatbench::bench
