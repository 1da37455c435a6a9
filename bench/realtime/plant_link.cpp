#include "bench/realtime/realtime.hpp"

#include <algorithm>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "bench/realtime/protocol.hpp"
#include "bench/realtime/realtime_parts.hpp"
#include "bench/realtime/udp.hpp"

namespace seatbench::bench {

static_assert(kSeriesColumns.size() == link::kRowValues, "a measurement's row is one value per Series column");

// the loop's shared pieces (realtime_parts.hpp)
using namespace rt_parts;

plant::Json LinkStats::ToJson() const {
  return {{"measurements", measurements},
          {"starved_cycles", starved_cycles},
          {"stale_datagrams", stale_datagrams},
          {"rows_filled", rows_filled},
          {"commands_missed_by_plant", commands_missed_by_plant},
          {"round_trip", LatencyJsonUs(round_trip)}};
}

namespace {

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

}  // namespace

namespace rt_parts {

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

}  // namespace rt_parts

}  // namespace seatbench::bench
