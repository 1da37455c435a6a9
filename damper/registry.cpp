#include "damper/registry.hpp"

#include <algorithm>
#include <array>
#include <stdexcept>

namespace seatbench::damper {

using plant::Json;

namespace {

template <class P>
DamperModelParams ParseModel(const Json& j, const std::string& path,
                                     const DamperModelParams& base) {
  const P* same = std::get_if<P>(&base);
  return plant::ReadParams<P>(j, path, same != nullptr ? *same : P{});
}

// tanh also reads a parameter file with a "damper" section (identify's damper.json)
DamperModelParams ParseTanh(const Json& j, const std::string& path,
                                    const DamperModelParams& base) {
  if (j.is_object() && j.contains("damper")) {
    // only that section: a plant, seed or simulation here would be dropped without a word
    for (const auto& item : j.items()) {
      if (item.key() == "damper") continue;
      plant::ThrowAtPath(plant::JsonPath(path, item.key()),
                               "a damper model file holds its \"damper\" section only; the rest of a "
                               "parameter file belongs in the command's parameters");
    }
    return plant::ReadParams<MrDamperParams>(j["damper"], plant::JsonPath(path, "damper"));
  }
  return ParseModel<MrDamperParams>(j, path, base);
}

template <class P>
Json DescribeModel(const DamperModelParams& params) {
  return plant::WriteParamsWithProvenance(std::get<P>(params));
}

const std::array kTanhFits{DamperFitEntry{"tanh", "eq. 7 in Table 1's form, with eta", FitTanhModel, "", 0}};
const std::array kBinghamFits{DamperFitEntry{"bingham", "Coulomb plus viscous, linear in u, with eta", FitBinghamModel, "", 2}};
// each variant frees what the one before held (n), then adds one command-path feature
const std::array kBoucWenFits{
    DamperFitEntry{"bouc_wen", "A = 301 and n = 2 fixed, one filter rate eta", FitBoucWenModel, "", 1},
    DamperFitEntry{"bouc_wen_n", "bouc_wen with n free in [1, 4]", FitBoucWenVariantModel<BoucWenVariant{.free_n = true}>, "bouc_wen", 3},
    DamperFitEntry{"bouc_wen_n_dir", "bouc_wen_n with the field falling at its own rate eta_discharge",
                   FitBoucWenVariantModel<BoucWenVariant{.free_n = true, .directional = true}>, "bouc_wen", 4},
    DamperFitEntry{"bouc_wen_n_lag2", "bouc_wen_n with a second command pole eta2 (driver and coil)",
                   FitBoucWenVariantModel<BoucWenVariant{.free_n = true, .second_pole = true}>, "bouc_wen", 5},
    DamperFitEntry{"bouc_wen_n_dir_lag2", "bouc_wen_n with both: eta_discharge and eta2",
                   FitBoucWenVariantModel<BoucWenVariant{.free_n = true, .directional = true, .second_pole = true}>, "bouc_wen", 6},
};

// alphabetical
const std::array kDamperRegistry{
    DamperModelEntry{"bingham", "Coulomb plus viscous force, linear in the voltage (Stanway 1987); "
                     "eta_per_s > 0: behind the voltage filter du/dt = -eta (u - phi), u integrated with the plant",
                     ParseModel<BinghamParams>, DescribeModel<BinghamParams>, kBinghamFits},
    DamperModelEntry{"bouc_wen",
                     "modified Bouc-Wen with the voltage filter du/dt = -eta (u - w) (Spencer 1997), w the command "
                     "or a second pole dw/dt = -eta2 (w - phi), eta_discharge while the field falls; "
                     "internal state (z, y, u[, w]) integrated with the plant",
                     ParseModel<BoucWenParams>, DescribeModel<BoucWenParams>, kBoucWenFits},
    DamperModelEntry{"tanh", "modified hyperbolic tangent, quadratic in the voltage (eq. 7, Table 1); "
                     "eta_per_s > 0: behind the voltage filter du/dt = -eta (u - phi), u integrated with the plant",
                     ParseTanh, DescribeModel<MrDamperParams>, kTanhFits},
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

std::vector<const DamperFitEntry*> DamperFits() {
  std::vector<const DamperFitEntry*> all;
  for (const auto& e : kDamperRegistry) {
    for (const DamperFitEntry& f : e.fits) all.push_back(&f);
  }
  std::sort(all.begin(), all.end(), [](const auto* a, const auto* b) { return a->fit_order < b->fit_order; });
  return all;
}

std::string DamperFitNames() {
  std::string out;
  for (const DamperFitEntry* f : DamperFits()) out += (out.empty() ? "" : ", ") + std::string(f->name);
  return out;
}

const DamperFitEntry& FindDamperFit(std::string_view name) {
  for (const DamperFitEntry* f : DamperFits()) {
    if (f->name == name) return *f;
  }
  throw std::invalid_argument("unknown damper fit '" + std::string(name) + "'; known fits: " + DamperFitNames());
}

const DamperModelEntry& EntryOf(const DamperModelParams& params) {
  return FindDamperModel(ModelName(params));
}

DamperModelParams ParseDamperModel(const Json& j, std::string_view model,
                                           const std::string& source) {
  const DamperModelEntry* entry = nullptr;
  entry = &FindDamperModel(model);
  try {
    // identify's damper.json of a plant damper: {"plant_damper": {"model": ..., "params": ...}}
    if (j.is_object() && j.contains("plant_damper") && j["plant_damper"].is_object()) {
      const Json& section = j["plant_damper"];
      const std::string held = section.value("model", "");
      if (held != entry->name) {
        throw std::invalid_argument("the file holds a '" + held + "' damper, not '" +
                                    std::string(entry->name) + "' (choose the model '" + held + "')");
      }
      return ParseDamperSection(section, "$.plant_damper", {});
    }
    return entry->parse(j, "$", {});
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(source + ": " + e.what());
  }
}

DamperModelParams ParseDamperSection(const Json& j, const std::string& path,
                                             const DamperModelParams& base) {
  using plant::JsonPath;
  plant::RequireObject(j, path);
  plant::RejectUnknownKeys(j, path, {"model", "params"});
  if (!j.contains("model") || !j["model"].is_string()) {
    plant::ThrowAtPath(JsonPath(path, "model"), "expected one of " + DamperModelNames());
  }
  const DamperModelEntry* entry = nullptr;
  try {
    entry = &FindDamperModel(j["model"].get<std::string>());
  } catch (const std::invalid_argument& e) {
    plant::ThrowAtPath(JsonPath(path, "model"), e.what());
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

Json DescribeDamperSection(const DamperModelParams& params) {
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

}  // namespace seatbench::damper
