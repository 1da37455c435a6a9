// A compare --tolerances file (bench/regression/compare.hpp).
#include "bench/regression/compare.hpp"
#include "bench/engine/config.hpp"
#include "fuzz/fuzz_target.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace sb = seatbench::bench;
  return seatbench::fuzz::AcceptOrReject([&] {
    sb::ParseTolerances(sb::ParseJsonText(seatbench::fuzz::Text(data, size), "fuzz.json"),
                        "fuzz.json");
  });
}
