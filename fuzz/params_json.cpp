// A --params file: strict JSON over the embedded defaults (bench/engine/config.hpp).
#include "bench/engine/config.hpp"
#include "fuzz/fuzz_target.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace sb = seatbench::bench;
  return seatbench::fuzz::AcceptOrReject([&] {
    sb::ParseConfig(sb::ParseJsonText(seatbench::fuzz::Text(data, size), "fuzz.json"));
  });
}
