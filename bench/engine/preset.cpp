#include "bench/engine/preset.hpp"

#include <algorithm>
#include <stdexcept>

#include "bench/engine/preset_data.hpp"

namespace seatbench::bench {

namespace {

plant::Provenance ParseProvenance(const Json& j, const std::string& path) {
  for (const auto p : {plant::Provenance::kPaper, plant::Provenance::kDerived, plant::Provenance::kAssumed,
                       plant::Provenance::kCalibrated}) {
    if (j.is_string() && j.get<std::string>() == plant::ToString(p)) return p;
  }
  plant::ThrowAtPath(path, "expected one of Paper, Derived, Assumed, Calibrated, got " + plant::ValueText(j));
}

}  // namespace

Preset ParsePreset(const Json& j, const std::string& source) {
  try {
    plant::RequireObject(j, "$");
    plant::RejectUnknownKeys(j, "$", {"preset", "doc", "parameters", "provenance", "fit"});
    Preset p;
    for (const char* key : {"preset", "doc"}) {
      if (!j.contains(key) || !j[key].is_string()) plant::ThrowAtPath(std::string("$.") + key, "expected a string");
    }
    p.name = j["preset"].get<std::string>();
    p.doc = j["doc"].get<std::string>();
    if (j.contains("parameters")) p.parameters = j["parameters"];
    ParseConfig(p.parameters);  // validates the parameters now
    const Json labels = j.value("provenance", Json::object());
    plant::RequireObject(labels, "$.provenance");
    for (const auto& item : labels.items()) {
      p.provenance[item.key()] = ParseProvenance(item.value(), "$.provenance." + item.key());
    }
    const auto paths = ParameterPaths(p.parameters);
    for (const auto& path : paths) {
      if (p.provenance.count(path) == 0) plant::ThrowAtPath("$.provenance", "no label for " + path);
    }
    for (const auto& [path, label] : p.provenance) {
      if (std::find(paths.begin(), paths.end(), path) == paths.end()) {
        plant::ThrowAtPath("$.provenance." + path, "labels a field the parameters do not set");
      }
    }
    if (j.contains("fit")) p.fit = j["fit"];
    return p;
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(source + ": " + e.what());
  }
}

Json PresetJson(const Preset& preset) {
  Json j{{"preset", preset.name}, {"doc", preset.doc}, {"parameters", preset.parameters}};
  j["provenance"] = Json::object();
  for (const auto& [path, label] : preset.provenance) j["provenance"][path] = std::string(plant::ToString(label));
  if (!preset.fit.is_null()) j["fit"] = preset.fit;
  return j;
}

const std::vector<Preset>& EmbeddedPresets() {
  static const std::vector<Preset> kPresets = [] {
    std::vector<Preset> out;
    for (std::size_t i = 0; i < kEmbeddedPresetCount; ++i) {
      const auto& text = kEmbeddedPresetTexts[i];
      const std::string source = std::string("embedded preset ") + text.name;
      out.push_back(ParsePreset(ParseJsonText(text.json, source), source));
      if (out.back().name != text.name) {
        throw std::logic_error(source + ": the file's \"preset\" is '" + out.back().name + "'");
      }
    }
    return out;
  }();
  return kPresets;
}

std::string PresetNames() {
  std::string out;
  for (const auto& p : EmbeddedPresets()) out += (out.empty() ? "" : ", ") + p.name;
  return out;
}

Preset FindPreset(std::string_view name_or_path) {
  for (const auto& p : EmbeddedPresets()) {
    if (p.name == name_or_path) return p;
  }
  const std::string name(name_or_path);
  if (name.size() > 5 && name.ends_with(".json")) return ParsePreset(ReadJsonFile(name), name);
  throw std::invalid_argument("unknown preset '" + name + "'; known presets: " + PresetNames() +
                              " (or a preset file ending in .json)");
}

Config ApplyPreset(const Preset& preset, Config base) {
  Config config = ParseConfig(preset.parameters, std::move(base),
                              {plant::Provenance::kCalibrated, "preset " + preset.name});
  for (const auto& [path, label] : preset.provenance) config.origins[path].provenance = label;
  return config;
}

}  // namespace seatbench::bench
