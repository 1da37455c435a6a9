// The plant link's datagrams (bench/realtime/protocol.hpp): every type reads back what was
// written, bit for bit, and a datagram that is not one names the field that is wrong.
#include <catch2/catch.hpp>
#include <bit>
#include <cstdint>
#include <cstring>
#include <limits>
#include <span>
#include <string>

#include "bench/realtime/protocol.hpp"

namespace seatbench::bench::link {
namespace {

std::span<const unsigned char> View(const Buffer& b, std::size_t n) { return {b.data(), n}; }

std::string ErrorOf(std::span<const unsigned char> d) {
  try {
    switch (Check(d)) {
      case Type::kHello: DecodeHello(d); break;
      case Type::kMeasurement: DecodeMeasurement(d); break;
      case Type::kCommand: DecodeCommand(d); break;
      case Type::kReject: DecodeReject(d); break;
      case Type::kStop: break;
    }
  } catch (const ProtocolError& e) {
    return e.what();
  }
  return "";
}

Measurement SampleMeasurement() {
  Measurement m;
  m.seq = 7;
  m.commands_missed = 2;
  m.flags = kHasRow;
  m.obs.time_s = 0.007;
  for (int i = 0; i < 6; ++i) {
    m.obs.plant[i] = 0.1 * i - 1e-17;
    m.obs.reference[i] = -0.3 * i;
  }
  m.obs.c_sh_n_s_per_m = 1234.5;
  m.obs.e1_m_s = -1e-9;
  m.obs.stroke_accel_m_per_s2 = 3.25;
  m.obs.seat_accel_m_per_s2 = -0.0;
  for (std::size_t i = 0; i < m.row.size(); ++i) m.row[i] = static_cast<double>(i) / 3.0;
  m.row[19] = std::numeric_limits<double>::quiet_NaN();  // demanded force of a voltage command
  return m;
}

TEST_CASE("every datagram type reads back bit for bit") {
  Buffer b{};
  const Measurement m = SampleMeasurement();
  REQUIRE(Encode(m, b) == kMeasurementBytes);
  REQUIRE(Check(View(b, kMeasurementBytes)) == Type::kMeasurement);
  const Measurement r = DecodeMeasurement(View(b, kMeasurementBytes));
  CHECK(r.seq == 7);
  CHECK(r.commands_missed == 2);
  CHECK(r.flags == kHasRow);
  CHECK(std::bit_cast<std::uint64_t>(r.obs.seat_accel_m_per_s2) == std::bit_cast<std::uint64_t>(-0.0));
  for (int i = 0; i < 6; ++i) {
    CHECK(r.obs.plant[i] == m.obs.plant[i]);
    CHECK(r.obs.reference[i] == m.obs.reference[i]);
  }
  CHECK(r.obs.c_sh_n_s_per_m == m.obs.c_sh_n_s_per_m);
  CHECK(r.obs.e1_m_s == m.obs.e1_m_s);
  for (std::size_t i = 0; i < m.row.size(); ++i) {
    CHECK(std::bit_cast<std::uint64_t>(r.row[i]) == std::bit_cast<std::uint64_t>(m.row[i]));
  }

  Command c;
  c.seq = 9;
  c.act.drives_damper = false;
  c.act.force_n = -412.5;
  c.act.clip_when_active = true;
  c.act.demanded_force_n = -500.0;
  c.sliding_surface = 0.25;
  REQUIRE(Encode(c, b) == kCommandBytes);
  REQUIRE(Check(View(b, kCommandBytes)) == Type::kCommand);
  const Command rc = DecodeCommand(View(b, kCommandBytes));
  CHECK(rc.seq == 9);
  CHECK_FALSE(rc.act.drives_damper);
  CHECK(rc.act.clip_when_active);
  CHECK(rc.act.force_n == -412.5);
  CHECK(rc.act.demanded_force_n == -500.0);
  CHECK(rc.sliding_surface == 0.25);

  REQUIRE(Encode(Hello{1e-3, 5000, 1000}, b) == kHelloBytes);
  const Hello h = DecodeHello(View(b, kHelloBytes));
  CHECK(h.dt_ctrl_s == 1e-3);
  CHECK(h.samples == 5000);
  CHECK(h.period_us == 1000);

  REQUIRE(Encode(Reject{RejectReason::kSamples, 300, 2e-3}, b) == kRejectBytes);
  const Reject j = DecodeReject(View(b, kRejectBytes));
  CHECK(j.reason == RejectReason::kSamples);
  CHECK(j.samples == 300);
  CHECK(j.dt_ctrl_s == 2e-3);

  REQUIRE(EncodeStop(11, b) == kStopBytes);
  CHECK(Check(View(b, kStopBytes)) == Type::kStop);
  CHECK(Seq(View(b, kStopBytes)) == 11);
}

TEST_CASE("a malformed datagram names the field that is wrong") {
  Buffer b{};
  const std::size_t n = Encode(SampleMeasurement(), b);
  auto with = [&](std::size_t at, const void* bytes, std::size_t len) {
    Buffer x = b;
    std::memcpy(x.data() + at, bytes, len);
    return x;
  };
  CHECK_THAT(ErrorOf(View(b, 10)), Catch::Contains("field 'header'"));
  const Buffer magic = with(0, "XBRT", 4);
  CHECK_THAT(ErrorOf(View(magic, n)), Catch::Contains("field 'magic'"));
  const std::uint16_t v2 = 2;
  const Buffer version = with(4, &v2, 2);
  CHECK_THAT(ErrorOf(View(version, n)), Catch::Contains("field 'version' is 2, this seatbench speaks protocol 1"));
  const std::uint16_t t9 = 9;
  const Buffer type = with(6, &t9, 2);
  CHECK_THAT(ErrorOf(View(type, n)), Catch::Contains("field 'type' is 9"));
  CHECK_THAT(ErrorOf(View(b, n - 8)), Catch::Contains("measurement datagram 7: field 'length' is 344 bytes"));
  const std::uint32_t flags = 64 | kHasRow;
  const Buffer bad_flags = with(16, &flags, 4);
  CHECK_THAT(ErrorOf(View(bad_flags, n)), Catch::Contains("field 'flags' has unknown bits 64"));
  const std::uint32_t no_row = 0;
  const Buffer missing_row = with(16, &no_row, 4);
  CHECK_THAT(ErrorOf(View(missing_row, n)), Catch::Contains("field 'flags' has no row of sample 6"));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const Buffer bad_time = with(24, &nan, 8);
  CHECK_THAT(ErrorOf(View(bad_time, n)), Catch::Contains("field 'time_s' is nan"));

  Command c;
  c.seq = 3;
  const std::size_t nc = Encode(c, b);
  const std::uint32_t two = 2;
  const Buffer drives = with(16, &two, 4);
  CHECK_THAT(ErrorOf(View(drives, nc)), Catch::Contains("command datagram 3: field 'drives_damper' is 2 (0 or 1)"));
  const Buffer voltage = with(24, &nan, 8);
  CHECK_THAT(ErrorOf(View(voltage, nc)), Catch::Contains("field 'voltage_v' is nan"));

  Encode(Hello{1e-3, 0, 1000}, b);
  CHECK_THAT(ErrorOf(View(b, kHelloBytes)), Catch::Contains("hello datagram 0: field 'samples' is 0"));
  CHECK(ErrorOf(View(b, kHelloBytes + 1)).find("field 'length'") != std::string::npos);
  // the periods `realtime --period` takes, and no other: a peer never waits on a longer one
  for (const std::uint32_t period : {0u, 9u, 1'000'001u, 0xFFFFFFFFu}) {
    Encode(Hello{1e-3, 10, period}, b);
    CHECK_THAT(ErrorOf(View(b, kHelloBytes)),
               Catch::Contains("field 'period_us' is " + std::to_string(period) + ", outside 10 ... 1000000"));
  }
  for (const std::uint32_t period : {10u, 1'000'000u}) {
    Encode(Hello{1e-3, 10, period}, b);
    CHECK(ErrorOf(View(b, kHelloBytes)).empty());
  }
}

}  // namespace
}  // namespace seatbench::bench::link
