#pragma once
// Named parameter presets: a parameter JSON (the `--params` format) with a provenance
// label for every field it sets, and the record of how its values were obtained:
//   {"preset": "paper_calibrated", "doc": "...", "parameters": {"plant": {"m_s_kg": 95}},
//    "provenance": {"plant.m_s_kg": "Calibrated"}, "fit": {...}}
// The embedded presets are the files of bench/engine/presets/ (compiled in; no file is needed at
// run time): `paper` (the embedded defaults, docs/model.md §10) and `paper_calibrated` (written by
// `seatbench calibrate`). A preset is applied before `--params`.
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "bench/engine/config.hpp"

namespace seatbench::bench {

struct Preset {
  std::string name;
  std::string doc;
  Json parameters = Json::object();                     // the `--params` format
  std::map<std::string, plant::Provenance> provenance;  // one label per field path it sets
  Json fit;  // how the values were obtained (command, seed, objective, residuals); null if not fitted
};

// the compiled-in presets, by name
const std::vector<Preset>& EmbeddedPresets();

// "paper, paper_calibrated"
std::string PresetNames();

// an embedded preset by name, or a preset file (a path ending in .json); otherwise throws
// std::invalid_argument naming the known presets
Preset FindPreset(std::string_view name_or_path);

// strict: unknown keys, a field without a label (or a label without a field), an unknown
// label or invalid parameters throw std::invalid_argument naming `source` and the JSON path
Preset ParsePreset(const Json& j, const std::string& source);

// the preset file format above
Json PresetJson(const Preset& preset);

// `base` with the preset's parameters; each field it sets takes the preset's label and the
// source "preset <name>"
Config ApplyPreset(const Preset& preset, Config base);

}  // namespace seatbench::bench
