// A damper synth --model-params file, for each forward model (damper/registry.hpp).
#include "bench/engine/config.hpp"
#include "damper/registry.hpp"
#include "fuzz/fuzz_target.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace sb = seatbench::bench;
  const std::string text = seatbench::fuzz::Text(data, size);
  for (const char* model : {"tanh", "bouc_wen", "bingham"}) {
    seatbench::fuzz::AcceptOrReject(
        [&] { seatbench::damper::ParseDamperModel(sb::ParseJsonText(text, "fuzz.json"), model, "fuzz.json"); });
  }
  return 0;
}
