#pragma once
// The plant link's datagram protocol, version 1 (README "Real-time loop", the table there is
// this file's): a controller (seatbench realtime --plant) and a plant (a rig's real-time
// controller, or seatbench plant-server) exchange one datagram each way per control period
// over UDP. Little-endian, fixed layouts; every datagram opens with the 16-byte header
//   0 magic "SBRT" · 4 u16 version · 6 u16 type · 8 u32 seq · 12 u32 aux
// The plant owns the sample index: measurement k (seq k) carries the observation at sample k
// and the logged row of sample k − 1; the controller answers with command k. A plant that has
// no command k by its timeout holds the last one and counts it (aux of its measurements).
#include <array>
#include <cstdint>
#include <span>
#include <stdexcept>
#include <string>

#include "controllers/actuation.hpp"
#include "controllers/controller.hpp"

namespace seatbench::bench::link {

inline constexpr std::uint16_t kVersion = 1;

enum class Type : std::uint16_t {
  kHello = 1,        // controller → plant: start a session
  kMeasurement = 2,  // plant → controller
  kCommand = 3,      // controller → plant
  kStop = 4,         // controller → plant: end the session now
  kReject = 5,       // plant → controller: the hello does not match the plant's run
};
const char* TypeName(Type t) noexcept;

inline constexpr std::size_t kHeaderBytes = 16;
inline constexpr std::size_t kHelloBytes = 40;
inline constexpr std::size_t kMeasurementBytes = 352;
inline constexpr std::size_t kCommandBytes = 56;
inline constexpr std::size_t kStopBytes = 16;
inline constexpr std::size_t kRejectBytes = 40;
inline constexpr std::size_t kMaxBytes = kMeasurementBytes;
using Buffer = std::array<unsigned char, kMaxBytes>;
// what a datagram is read into: one byte longer than any (a longer one fails its length check)
using RxBuffer = std::array<unsigned char, kMaxBytes + 1>;

// a datagram that is not one of this protocol's, naming the field
struct ProtocolError : std::invalid_argument {
  using std::invalid_argument::invalid_argument;
};

struct Hello {
  double dt_ctrl_s = 0.0;      // the control period in simulated time
  std::uint32_t samples = 0;   // control samples of the run
  std::uint32_t period_us = 0;  // the controller's wall-clock period (the plant's timeout scales with it)
  // the plant the controller expects (ScenarioRun::fingerprint; 0: any, a rig that does not check)
  std::uint64_t plant_id = 0;
};

// measurement flags
inline constexpr std::uint32_t kHasRow = 1u << 0;    // row holds sample seq − 1
inline constexpr std::uint32_t kFinal = 1u << 1;     // the run ended: no observation, no command expected
inline constexpr std::uint32_t kDiverged = 1u << 2;  // the plant's run diverged (with kFinal)
inline constexpr std::uint32_t kKnownFlags = kHasRow | kFinal | kDiverged;

// the row: one value per Series column (kSeriesColumns order, 24)
inline constexpr std::size_t kRowValues = 24;

struct Measurement {
  std::uint32_t seq = 0;
  std::uint32_t commands_missed = 0;  // the plant's count of commands it held for a missing one
  std::uint32_t flags = 0;
  controllers::Observation obs;  // dt_s is the hello's, not sent
  std::array<double, kRowValues> row{};
};

struct Command {
  std::uint32_t seq = 0;
  controllers::Actuation act;
  double sliding_surface = 0.0;
};

// a hello's period_us must lie in [kMinPeriodUs, kMaxPeriodUs] (10 µs to 1 s, as `realtime
// --period`): a peer never waits on a period longer than a second
inline constexpr std::uint32_t kMinPeriodUs = 10;
inline constexpr std::uint32_t kMaxPeriodUs = 1'000'000;

enum class RejectReason : std::uint32_t { kDtCtrl = 1, kSamples = 2, kPlant = 3 };
struct Reject {
  RejectReason reason = RejectReason::kDtCtrl;
  std::uint32_t samples = 0;   // the plant's
  double dt_ctrl_s = 0.0;      // the plant's
  std::uint64_t plant_id = 0;  // the plant's fingerprint
};

// the datagram's bytes in `out`; returns its length
std::size_t Encode(const Hello& m, Buffer& out) noexcept;
std::size_t Encode(const Measurement& m, Buffer& out) noexcept;
std::size_t Encode(const Command& m, Buffer& out) noexcept;
std::size_t EncodeStop(std::uint32_t seq, Buffer& out) noexcept;
std::size_t Encode(const Reject& m, Buffer& out) noexcept;

// the type of a datagram after checking its header (length, magic, version, type) and its
// length for that type; throws ProtocolError
Type Check(std::span<const unsigned char> d);
std::uint32_t Seq(std::span<const unsigned char> d) noexcept;
// decode a datagram that Check() passed as that type; throws ProtocolError on a field's value
Hello DecodeHello(std::span<const unsigned char> d);
Measurement DecodeMeasurement(std::span<const unsigned char> d);
Command DecodeCommand(std::span<const unsigned char> d);
Reject DecodeReject(std::span<const unsigned char> d);

}  // namespace seatbench::bench::link
