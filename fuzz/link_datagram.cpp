// A datagram on the plant link (bench/realtime/protocol.hpp), as either end reads it: the
// header and length check, then the decoder of its type.
#include <span>

#include "bench/realtime/protocol.hpp"
#include "fuzz/fuzz_target.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace link = seatbench::bench::link;
  const std::span<const unsigned char> d(data, size);
  return seatbench::fuzz::AcceptOrReject([&] {
    switch (link::Check(d)) {
      case link::Type::kHello: link::DecodeHello(d); break;
      case link::Type::kMeasurement: link::DecodeMeasurement(d); break;
      case link::Type::kCommand: link::DecodeCommand(d); break;
      case link::Type::kReject: link::DecodeReject(d); break;
      case link::Type::kStop: break;
    }
  });
}
