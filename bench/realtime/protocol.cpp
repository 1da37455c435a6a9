#include "bench/realtime/protocol.hpp"
#include "io/format.hpp"

#include <bit>
#include <cmath>
#include <cstring>

namespace seatbench::bench::link {

static_assert(std::endian::native == std::endian::little, "the link protocol's layouts are little-endian");

namespace {

constexpr unsigned char kMagic[4] = {'S', 'B', 'R', 'T'};

template <class T>
void Put(Buffer& b, std::size_t at, T v) noexcept {
  std::memcpy(b.data() + at, &v, sizeof v);
}
template <class T>
T Get(std::span<const unsigned char> d, std::size_t at) noexcept {
  T v;
  std::memcpy(&v, d.data() + at, sizeof v);
  return v;
}

void PutHeader(Buffer& b, Type type, std::uint32_t seq, std::uint32_t aux) noexcept {
  std::memcpy(b.data(), kMagic, 4);
  Put<std::uint16_t>(b, 4, kVersion);
  Put<std::uint16_t>(b, 6, static_cast<std::uint16_t>(type));
  Put<std::uint32_t>(b, 8, seq);
  Put<std::uint32_t>(b, 12, aux);
}

std::size_t Length(Type t) noexcept {
  switch (t) {
    case Type::kHello: return kHelloBytes;
    case Type::kMeasurement: return kMeasurementBytes;
    case Type::kCommand: return kCommandBytes;
    case Type::kStop: return kStopBytes;
    case Type::kReject: return kRejectBytes;
  }
  return 0;
}

[[noreturn]] void Bad(Type t, std::uint32_t seq, const std::string& field, const std::string& what) {
  throw ProtocolError(std::string(TypeName(t)) + " datagram " + std::to_string(seq) + ": field '" + field + "' " + what);
}

// the observation's values in wire order (time, plant[6], reference[6], c_sh, e1, stroke and seat acceleration)
constexpr std::size_t kObsValues = 17;
constexpr std::size_t kObsAt = 24;
constexpr std::size_t kRowAt = kObsAt + 8 * kObsValues;
static_assert(kRowAt + 8 * kRowValues == kMeasurementBytes);

}  // namespace

const char* TypeName(Type t) noexcept {
  switch (t) {
    case Type::kHello: return "hello";
    case Type::kMeasurement: return "measurement";
    case Type::kCommand: return "command";
    case Type::kStop: return "stop";
    case Type::kReject: return "reject";
  }
  return "unknown";
}

std::size_t Encode(const Hello& m, Buffer& b) noexcept {
  PutHeader(b, Type::kHello, 0, 0);
  Put(b, 16, m.dt_ctrl_s);
  Put(b, 24, m.samples);
  Put(b, 28, m.period_us);
  Put(b, 32, m.plant_id);
  return kHelloBytes;
}

std::size_t Encode(const Measurement& m, Buffer& b) noexcept {
  PutHeader(b, Type::kMeasurement, m.seq, m.commands_missed);
  Put(b, 16, m.flags);
  Put<std::uint32_t>(b, 20, 0);
  const controllers::Observation& o = m.obs;
  std::size_t at = kObsAt;
  auto put = [&](double v) {
    Put(b, at, v);
    at += 8;
  };
  put(o.time_s);
  for (int i = 0; i < 6; ++i) put(o.plant[i]);
  for (int i = 0; i < 6; ++i) put(o.reference[i]);
  put(o.c_sh_n_s_per_m);
  put(o.e1_m_s);
  put(o.stroke_accel_m_per_s2);
  put(o.seat_accel_m_per_s2);
  for (const double v : m.row) put(v);
  return kMeasurementBytes;
}

std::size_t Encode(const Command& m, Buffer& b) noexcept {
  PutHeader(b, Type::kCommand, m.seq, 0);
  Put<std::uint32_t>(b, 16, m.act.drives_damper ? 1 : 0);
  Put<std::uint32_t>(b, 20, m.act.clip_when_active ? 1 : 0);
  Put(b, 24, m.act.voltage_v);
  Put(b, 32, m.act.force_n);
  Put(b, 40, m.act.demanded_force_n);
  Put(b, 48, m.sliding_surface);
  return kCommandBytes;
}

std::size_t EncodeStop(std::uint32_t seq, Buffer& b) noexcept {
  PutHeader(b, Type::kStop, seq, 0);
  return kStopBytes;
}

std::size_t Encode(const Reject& m, Buffer& b) noexcept {
  PutHeader(b, Type::kReject, 0, 0);
  Put(b, 16, static_cast<std::uint32_t>(m.reason));
  Put(b, 20, m.samples);
  Put(b, 24, m.dt_ctrl_s);
  Put(b, 32, m.plant_id);
  return kRejectBytes;
}

Type Check(std::span<const unsigned char> d) {
  if (d.size() < kHeaderBytes) {
    throw ProtocolError("datagram of " + std::to_string(d.size()) + " bytes: field 'header' needs " +
                        std::to_string(kHeaderBytes) + " bytes (magic, version, type, seq, aux)");
  }
  if (std::memcmp(d.data(), kMagic, 4) != 0) {
    throw ProtocolError("datagram: field 'magic' is not \"SBRT\" (not a seatbench link datagram)");
  }
  const auto version = Get<std::uint16_t>(d, 4);
  const auto type = Get<std::uint16_t>(d, 6);
  const auto seq = Get<std::uint32_t>(d, 8);
  if (version != kVersion) {
    throw ProtocolError("datagram " + std::to_string(seq) + ": field 'version' is " + std::to_string(version) +
                        ", this seatbench speaks protocol " + std::to_string(kVersion));
  }
  if (type < 1 || type > 5) {
    throw ProtocolError("datagram " + std::to_string(seq) + ": field 'type' is " + std::to_string(type) +
                        " (1 hello, 2 measurement, 3 command, 4 stop, 5 reject)");
  }
  const auto t = static_cast<Type>(type);
  if (d.size() != Length(t)) {
    Bad(t, seq, "length", "is " + std::to_string(d.size()) + " bytes, a " + TypeName(t) + " is " +
                              std::to_string(Length(t)));
  }
  return t;
}

std::uint32_t Seq(std::span<const unsigned char> d) noexcept { return Get<std::uint32_t>(d, 8); }

Hello DecodeHello(std::span<const unsigned char> d) {
  Hello m;
  m.dt_ctrl_s = Get<double>(d, 16);
  m.samples = Get<std::uint32_t>(d, 24);
  m.period_us = Get<std::uint32_t>(d, 28);
  m.plant_id = Get<std::uint64_t>(d, 32);
  // the periods `seatbench realtime` accepts (--period): a peer's wait is bounded by them
  if (m.period_us < kMinPeriodUs || m.period_us > kMaxPeriodUs) {
    Bad(Type::kHello, 0, "period_us",
        "is " + std::to_string(m.period_us) + ", outside " + std::to_string(kMinPeriodUs) + " ... " +
            std::to_string(kMaxPeriodUs) + " (10 us to 1 s)");
  }
  if (!(std::isfinite(m.dt_ctrl_s) && m.dt_ctrl_s > 0.0)) Bad(Type::kHello, 0, "dt_ctrl_s", "is " + io::FormatNumber(m.dt_ctrl_s, 17) + ", not a period");
  if (m.samples == 0) Bad(Type::kHello, 0, "samples", "is 0");
  return m;
}

Measurement DecodeMeasurement(std::span<const unsigned char> d) {
  Measurement m;
  m.seq = Seq(d);
  m.commands_missed = Get<std::uint32_t>(d, 12);
  m.flags = Get<std::uint32_t>(d, 16);
  if ((m.flags & ~kKnownFlags) != 0) {
    Bad(Type::kMeasurement, m.seq, "flags", "has unknown bits " + std::to_string(m.flags & ~kKnownFlags) + " (1 row, 2 final, 4 diverged)");
  }
  if ((m.flags & kDiverged) != 0 && (m.flags & kFinal) == 0) Bad(Type::kMeasurement, m.seq, "flags", "says diverged without final");
  if (m.seq == 0 && (m.flags & kHasRow) != 0) Bad(Type::kMeasurement, m.seq, "flags", "has a row before sample 0");
  if (m.seq > 0 && (m.flags & kHasRow) == 0) Bad(Type::kMeasurement, m.seq, "flags", "has no row of sample " + std::to_string(m.seq - 1));
  controllers::Observation& o = m.obs;
  std::size_t at = kObsAt;
  auto get = [&] {
    const double v = Get<double>(d, at);
    at += 8;
    return v;
  };
  o.time_s = get();
  for (int i = 0; i < 6; ++i) o.plant[i] = get();
  for (int i = 0; i < 6; ++i) o.reference[i] = get();
  o.c_sh_n_s_per_m = get();
  o.e1_m_s = get();
  o.stroke_accel_m_per_s2 = get();
  o.seat_accel_m_per_s2 = get();
  for (double& v : m.row) v = get();
  if ((m.flags & kFinal) == 0 && !std::isfinite(o.time_s)) Bad(Type::kMeasurement, m.seq, "time_s", "is " + io::FormatNumber(o.time_s, 17));
  return m;
}

Command DecodeCommand(std::span<const unsigned char> d) {
  Command m;
  m.seq = Seq(d);
  const auto drives = Get<std::uint32_t>(d, 16);
  const auto clip = Get<std::uint32_t>(d, 20);
  if (drives > 1) Bad(Type::kCommand, m.seq, "drives_damper", "is " + std::to_string(drives) + " (0 or 1)");
  if (clip > 1) Bad(Type::kCommand, m.seq, "clip_when_active", "is " + std::to_string(clip) + " (0 or 1)");
  m.act.drives_damper = drives == 1;
  m.act.clip_when_active = clip == 1;
  m.act.voltage_v = Get<double>(d, 24);
  m.act.force_n = Get<double>(d, 32);
  m.act.demanded_force_n = Get<double>(d, 40);
  m.sliding_surface = Get<double>(d, 48);
  if (m.act.drives_damper && !std::isfinite(m.act.voltage_v)) Bad(Type::kCommand, m.seq, "voltage_v", "is " + io::FormatNumber(m.act.voltage_v, 17));
  if (!m.act.drives_damper && !std::isfinite(m.act.force_n)) Bad(Type::kCommand, m.seq, "force_n", "is " + io::FormatNumber(m.act.force_n, 17));
  return m;
}

Reject DecodeReject(std::span<const unsigned char> d) {
  Reject m;
  const auto reason = Get<std::uint32_t>(d, 16);
  if (reason < 1 || reason > 3) {
    Bad(Type::kReject, 0, "reason", "is " + std::to_string(reason) + " (1 dt_ctrl_s, 2 samples, 3 plant)");
  }
  m.reason = static_cast<RejectReason>(reason);
  m.samples = Get<std::uint32_t>(d, 20);
  m.dt_ctrl_s = Get<double>(d, 24);
  m.plant_id = Get<std::uint64_t>(d, 32);
  return m;
}

}  // namespace seatbench::bench::link
