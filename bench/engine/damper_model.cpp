#include "bench/engine/damper_model.hpp"

#include <array>
#include <stdexcept>

#include "bench/engine/config.hpp"

namespace seatbench::bench {

using controllers::Json;

namespace {

template <class P>
damper::DamperModelParams ParseModel(const Json& j, const std::string& path,
                                     const damper::DamperModelParams& base) {
  const P* same = std::get_if<P>(&base);
  return controllers::ReadParams<P>(j, path, same != nullptr ? *same : P{});
}

// tanh also reads a parameter file with a "damper" section (identify's damper.json)
damper::DamperModelParams ParseTanh(const Json& j, const std::string& path,
                                    const damper::DamperModelParams& base) {
  if (j.is_object() && j.contains("damper")) {
    // only that section: a plant, seed or simulation here would be dropped without a word
    for (const auto& item : j.items()) {
      if (item.key() == "damper") continue;
      controllers::ThrowAtPath(controllers::JsonPath(path, item.key()),
                               "a damper model file holds its \"damper\" section only; give the rest of a parameter "
                               "file with --params where the command takes one");
    }
    return ParseConfig(j, {}, {}, path).spec.damper;
  }
  return ParseModel<damper::MrDamperParams>(j, path, base);
}

template <class P>
Json DescribeModel(const damper::DamperModelParams& params) {
  return controllers::WriteParamsWithProvenance(std::get<P>(params));
}

// alphabetical
const std::array kDamperRegistry{
    DamperModelEntry{"bingham", "Coulomb plus viscous force, linear in the voltage (Stanway 1987); "
                     "eta_per_s > 0: behind the voltage filter du/dt = -eta (u - phi), u integrated with the plant",
                     ParseModel<damper::BinghamParams>, DescribeModel<damper::BinghamParams>, damper::FitBinghamModel, 2},
    DamperModelEntry{"bouc_wen",
                     "modified Bouc-Wen with the voltage filter du/dt = -eta (u - phi) (Spencer 1997); "
                     "internal state (z, y, u) integrated with the plant",
                     ParseModel<damper::BoucWenParams>, DescribeModel<damper::BoucWenParams>, damper::FitBoucWenModel, 1},
    DamperModelEntry{"tanh", "modified hyperbolic tangent, quadratic in the voltage (eq. 7, Table 1); "
                     "eta_per_s > 0: behind the voltage filter du/dt = -eta (u - phi), u integrated with the plant",
                     ParseTanh, DescribeModel<damper::MrDamperParams>, damper::FitTanhModel, 0},
};

}  // namespace

std::span<const DamperModelEntry> DamperRegistry() { return kDamperRegistry; }

std::string DamperModelNames() {
  std::string out;
  for (const auto& e : kDamperRegistry) out += (out.empty() ? "" : ", ") + std::string(e.name);
  return out;
}

const DamperModelEntry& FindDamperModel(std::string_view name) {
  for (const auto& e : kDamperRegistry) {
    if (e.name == name) return e;
  }
  throw std::invalid_argument("unknown damper model '" + std::string(name) +
                              "'; known models: " + DamperModelNames());
}

const DamperModelEntry& EntryOf(const damper::DamperModelParams& params) {
  return FindDamperModel(damper::ModelName(params));
}

damper::DamperModelParams ParseDamperModel(const Json& j, std::string_view model,
                                           const std::string& source) {
  const DamperModelEntry* entry = nullptr;
  try {
    entry = &FindDamperModel(model);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument("--model: " + std::string(e.what()));
  }
  try {
    // identify's damper.json of a plant damper: {"plant_damper": {"model": ..., "params": ...}}
    if (j.is_object() && j.contains("plant_damper") && j["plant_damper"].is_object()) {
      const Json& section = j["plant_damper"];
      const std::string held = section.value("model", "");
      if (held != entry->name) {
        throw std::invalid_argument("the file holds a '" + held + "' damper, not '" +
                                    std::string(entry->name) + "' (give --model " + held + ")");
      }
      return ParseDamperSection(section, "$.plant_damper", {});
    }
    return entry->parse(j, "$", {});
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(source + ": " + e.what());
  }
}

damper::DamperModelParams ParseDamperSection(const Json& j, const std::string& path,
                                             const damper::DamperModelParams& base) {
  using controllers::JsonPath;
  controllers::RequireObject(j, path);
  controllers::RejectUnknownKeys(j, path, {"model", "params"});
  if (!j.contains("model") || !j["model"].is_string()) {
    controllers::ThrowAtPath(JsonPath(path, "model"), "expected one of " + DamperModelNames());
  }
  const DamperModelEntry* entry = nullptr;
  try {
    entry = &FindDamperModel(j["model"].get<std::string>());
  } catch (const std::invalid_argument& e) {
    controllers::ThrowAtPath(JsonPath(path, "model"), e.what());
  }
  return entry->parse(j.value("params", Json::object()), JsonPath(path, "params"), base);
}

std::vector<std::string> DamperSectionPaths(const Json& j, const std::string& section) {
  std::vector<std::string> paths;
  if (!j.is_object()) return paths;
  if (j.contains("model")) paths.push_back(section + ".model");
  if (!j.contains("params") || !j["params"].is_object()) return paths;
  // identify's parameter file holds the fields in its "damper" section
  const Json& p = j["params"];
  const Json& fields = p.contains("damper") && p["damper"].is_object() ? p["damper"] : p;
  for (const auto& item : fields.items()) paths.push_back(section + "." + item.key());
  return paths;
}

Json DescribeDamperSection(const damper::DamperModelParams& params) {
  const DamperModelEntry& entry = EntryOf(params);
  Json out = Json::object();
  out["model"] = {{"value", std::string(entry.name)},
                  {"choices", DamperModelNames()},
                  {"unit", ""},
                  {"provenance", std::string(plant::ToString(plant::Provenance::kAssumed))},
                  {"doc", std::string(entry.description)}};
  out.update(entry.describe(params));
  return out;
}

}  // namespace seatbench::bench
