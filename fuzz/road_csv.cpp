// A road profile CSV (scenarios/road.hpp), by time and, with a speed, by distance.
#include <optional>
#include <sstream>

#include "fuzz/fuzz_target.hpp"
#include "scenarios/road.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text = seatbench::fuzz::Text(data, size);
  for (const std::optional<double> speed : {std::optional<double>(), std::optional<double>(10.0)}) {
    seatbench::fuzz::AcceptOrReject([&] {
      std::istringstream in(text);
      seatbench::scenarios::ReadRoadCsv(in, "fuzz.csv", 1e-3, speed);
    });
  }
  return 0;
}
