#include "bench/realtime/realtime.hpp"

#include <algorithm>
#include <optional>
#include <stdexcept>

#include "bench/realtime/protocol.hpp"
#include "bench/realtime/realtime_parts.hpp"
#include "bench/realtime/udp.hpp"

namespace seatbench::bench {

// the loop's shared pieces (realtime_parts.hpp)
using namespace rt_parts;

namespace {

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
    CommandHold hold(detail::IdleDecision(spec));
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
        // in slices of at most 0.1 s, so that a signal or the idle timeout ends the wait at any moment
        const std::int64_t now = MonotonicNs();
        if (o.stop != nullptr && o.stop->load() != 0) {
          session.ended = "interrupted";
          break;
        }
        if (now >= deadline || now - last_heard_ns > idle_ns) break;
        const std::int64_t slice_end = std::min(deadline, now + 100'000'000);
        auto c = socket.Receive(rx, slice_end);
        // nothing by the slice's end: wait on; nothing before it, a socket error: stop waiting
        if (!c && MonotonicNs() >= slice_end) continue;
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
