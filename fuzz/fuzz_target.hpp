#pragma once
// Shared by the fuzz targets: each one hands the input bytes to a real seatbench loader.
// A loader may accept the input or reject it with std::invalid_argument (the documented
// error for bad input, which the command turns into exit status 2); any other exception
// escapes, and libFuzzer (or the corpus replay) reports the input as a crash.
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

namespace seatbench::fuzz {

inline std::string Text(const std::uint8_t* data, std::size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

template <class Load>
int AcceptOrReject(Load&& load) {
  try {
    load();
  } catch (const std::invalid_argument&) {
  }
  return 0;
}

}  // namespace seatbench::fuzz
