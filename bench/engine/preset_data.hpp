#pragma once
// The files of bench/engine/presets/ compiled in, as (name, JSON text); defined in the
// preset_data.cpp that bench/engine/CMakeLists.txt generates from preset_data.cpp.in.
#include <cstddef>

namespace seatbench::bench {

struct EmbeddedPresetText {
  const char* name;
  const char* json;
};

extern const EmbeddedPresetText kEmbeddedPresetTexts[];
extern const std::size_t kEmbeddedPresetCount;

}  // namespace seatbench::bench
