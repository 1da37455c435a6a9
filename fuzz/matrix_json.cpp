// A --matrix file: blocks, sweeps and parameters (bench/studies/matrix_file.hpp).
#include "bench/studies/matrix_file.hpp"
#include "fuzz/fuzz_target.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace sb = seatbench::bench;
  return seatbench::fuzz::AcceptOrReject([&] {
    sb::Config config;
    sb::ParseMatrix(sb::ParseJsonText(seatbench::fuzz::Text(data, size), "fuzz.json"), "fuzz.json",
                    config);
  });
}
