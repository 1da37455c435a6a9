#include "bench/engine/config.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>

#include "damper/registry.hpp"
#include "io/format.hpp"
#include "io/input_file.hpp"
#include "controllers/registry.hpp"

namespace seatbench::bench {

using plant::ReadParams;
using plant::WriteParamsWithProvenance;

std::uint64_t Config::RoadSeed(std::string_view scenario, int rep) const {
  return scenarios::DeriveSeed(seed, scenario, static_cast<std::uint64_t>(rep));
}

RunSpec RunSpecFor(const RunSpec& spec, controllers::ActuationLayer layer, std::uint64_t base_seed,
                   std::uint64_t road_seed) {
  RunSpec run = spec;
  run.actuation.layer = layer;
  run.hil_damper_seed = scenarios::DeriveSeed(base_seed, "hil_damper", 0);
  run.sensor_seed = scenarios::DeriveSeed(road_seed, "force_sensor", 0);
  return run;
}

const ScenarioDef& Config::Scenario(std::string_view name) const {
  std::string known;
  for (const auto& s : scenarios) {
    if (s.name == name) return s;
    known += (known.empty() ? "" : ", ") + s.name;
  }
  throw std::invalid_argument("unknown scenario '" + io::Shorten(name) +
                              "'; known scenarios: " + known);
}

ControllerLabel ParseControllerLabel(std::string_view label) {
  const auto at = label.find('@');
  if (at == std::string_view::npos) return {std::string(label), Json::object()};
  const std::string law(label.substr(0, at));
  const std::string setting(label.substr(at + 1));
  auto bad = [&](const std::string& why) {
    return std::invalid_argument("controller label '" + io::Shorten(label) + "': " + why +
                                 " (a label is a controller name, passive@<voltage>V as in passive@1.25V, or "
                                 "<law>@tuned as in smc@tuned)");
  };
  if (label.substr(at) == kTunedSuffix) {
    if (law == "passive") throw bad("passive has no tuned label: a block's passive seat is its tuned setting");
    return {law, Json::object(), true};
  }
  if (law != "passive") throw bad("only passive takes a voltage after '@'");
  if (setting.size() < 2 || setting.back() != 'V') throw bad("the setting must be a voltage ending in V");
  const std::string number = setting.substr(0, setting.size() - 1);
  // a decimal number only (stod would also take leading blanks and hexadecimal)
  if (number.size() > 24 || number.find_first_not_of("0123456789.eE+-") != std::string::npos) {
    throw bad("'" + io::Shorten(number) + "' is not a decimal voltage of at most 24 characters");
  }
  std::size_t used = 0;
  double v = 0.0;
  try {
    v = std::stod(number, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != number.size() || !std::isfinite(v) || v < 0.0) throw bad("'" + number + "' is not a voltage >= 0");
  return {law, Json{{"voltage_v", v}}};
}

std::vector<std::string> UntunedTwins(const std::vector<std::string>& labels) {
  std::vector<std::string> out;
  for (const std::string& label : labels) {
    if (std::find(labels.begin(), labels.end(), label + std::string(kTunedSuffix)) != labels.end()) out.push_back(label);
  }
  return out;
}

std::string PassiveLabel(double voltage_v) {
  // the shortest decimal that reads back to the same double
  for (int digits = 1; digits <= 17; ++digits) {
    std::ostringstream out;
    out << std::setprecision(digits) << voltage_v;
    if (std::stod(out.str()) == voltage_v) return "passive@" + out.str() + "V";
  }
  return "passive@" + std::to_string(voltage_v) + "V";
}

Json Config::ControllerParams(std::string_view label) const {
  const ControllerLabel parsed = ParseControllerLabel(label);
  const auto it = controller_params.find(parsed.law);
  Json params = it == controller_params.end() ? Json::object() : it->second;
  params.update(parsed.params);
  if (parsed.tuned) {
    const auto tuned = tuned_params.find(parsed.law);
    if (tuned == tuned_params.end()) {
      throw std::invalid_argument("controller label '" + io::Shorten(label) + "': the parameters hold no tuned gains for " +
                                  parsed.law + " (a section tuned." + parsed.law +
                                  ", as `seatbench tune --preset P` writes into preset_with_tuned.json)");
    }
    params.update(tuned->second);
  }
  return params;
}

std::unique_ptr<controllers::Controller> Config::MakeController(std::string_view label) const {
  const ControllerLabel parsed = ParseControllerLabel(label);
  if (parsed.params.contains("voltage_v") && parsed.params["voltage_v"].get<double>() > spec.damper.phi_max_v) {
    std::ostringstream phi;
    phi << spec.damper.phi_max_v;
    throw std::invalid_argument("controller label '" + io::Shorten(label) + "': the voltage is above damper.phi_max_v = " +
                                phi.str() + " V; give a voltage from 0 to phi_max");
  }
  return controllers::FindController(ParseControllerLabel(label).law)
      .make(spec.plant, ControllerParams(label), "$.controllers." + std::string(label));
}

std::vector<std::string> ParameterPaths(const Json& j) {
  std::vector<std::string> paths;
  if (!j.is_object()) return paths;
  for (const auto& section : j.items()) {
    if (section.key() == "seed" || !section.value().is_object()) continue;
    if (section.key() == "plant_damper") {
      const auto damper_paths = damper::DamperSectionPaths(section.value(), section.key());
      paths.insert(paths.end(), damper_paths.begin(), damper_paths.end());
      continue;
    }
    // controllers and scenarios hold one object of fields per name
    const bool named = section.key() == "controllers" || section.key() == "tuned" || section.key() == "scenarios";
    for (const auto& item : section.value().items()) {
      const std::string path = section.key() + "." + item.key();
      if (!named) {
        paths.push_back(path);
      } else if (item.value().is_object()) {
        for (const auto& field : item.value().items()) paths.push_back(path + "." + field.key());
      }
    }
  }
  return paths;
}

Config ParseConfig(const Json& j, Config base, const ParamOrigin& origin, const std::string& root) {
  using plant::JsonPath;
  plant::RequireObject(j, root);
  plant::RejectUnknownKeys(
      j, root,
      {"plant", "end_stops", "reference", "damper", "plant_damper", "actuation", "hil", "simulation",
       "controllers", "tuned", "scenarios", "analysis", "seed"});
  if (j.contains("plant")) base.spec.plant = ReadParams(j["plant"], JsonPath(root, "plant"), base.spec.plant);
  if (j.contains("end_stops")) {
    base.spec.end_stops = ReadParams(j["end_stops"], JsonPath(root, "end_stops"), base.spec.end_stops);
  }
  if (j.contains("reference")) {
    base.spec.reference = ReadParams(j["reference"], JsonPath(root, "reference"), base.spec.reference);
  }
  if (j.contains("damper")) base.spec.damper = ReadParams(j["damper"], JsonPath(root, "damper"), base.spec.damper);
  if (j.contains("plant_damper")) {
    base.spec.plant_damper =
        damper::ParseDamperSection(j["plant_damper"], JsonPath(root, "plant_damper"), base.spec.PlantDamper());
  }
  if (j.contains("actuation")) {
    base.spec.actuation = ReadParams(j["actuation"], JsonPath(root, "actuation"), base.spec.actuation);
  }
  if (j.contains("hil")) base.spec.hil = ReadParams(j["hil"], JsonPath(root, "hil"), base.spec.hil);
  if (j.contains("simulation")) base.spec.sim = ReadParams(j["simulation"], JsonPath(root, "simulation"), base.spec.sim);
  if (j.contains("analysis")) base.analysis = ReadAnalysisParams(j["analysis"], JsonPath(root, "analysis"), base.analysis);
  if (j.contains("seed")) {
    if (!j["seed"].is_number_unsigned()) {
      plant::ThrowAtPath(JsonPath(root, "seed"), "expected a non-negative integer, got " + plant::ValueText(j["seed"]));
    }
    base.seed = j["seed"].get<std::uint64_t>();
  }
  // controllers.<law>: the law's own gains; tuned.<law>: the gains of "<law>@tuned", over them
  for (const char* key : {"controllers", "tuned"}) {
    if (!j.contains(key)) continue;
    const bool tuned = std::string_view(key) == "tuned";
    const Json& c = j[key];
    plant::RequireObject(c, JsonPath(root, key));
    for (const auto& item : c.items()) {
      const std::string path = JsonPath(JsonPath(root, key), item.key());
      try {
        controllers::FindController(item.key());
        if (tuned) ParseControllerLabel(item.key() + std::string(kTunedSuffix));
      } catch (const std::invalid_argument& e) {
        plant::ThrowAtPath(path, e.what());
      }
      plant::RequireObject(item.value(), path);
      Json own = tuned && base.tuned_params.count(item.key()) ? base.tuned_params[item.key()] : Json::object();
      if (!tuned) own = base.ControllerParams(item.key());
      own.update(item.value());
      Json merged = base.ControllerParams(item.key());
      merged.update(own);
      // build once so that a bad value fails now, with its path
      controllers::FindController(item.key()).make(base.spec.plant, merged, path);
      (tuned ? base.tuned_params : base.controller_params)[item.key()] = own;
    }
  }
  if (j.contains("scenarios")) {
    const Json& s = j["scenarios"];
    plant::RequireObject(s, JsonPath(root, "scenarios"));
    for (const auto& item : s.items()) {
      ScenarioDef* def = nullptr;
      for (auto& candidate : base.scenarios) {
        if (candidate.name == item.key()) def = &candidate;
      }
      if (def == nullptr) {
        try {
          base.Scenario(item.key());
        } catch (const std::invalid_argument& e) {
          plant::ThrowAtPath(JsonPath(JsonPath(root, "scenarios"), item.key()), e.what());
        }
      }
      plant::RequireObject(item.value(), JsonPath(JsonPath(root, "scenarios"), item.key()));
      def->params.update(item.value());
      DescribeScenario(*def);  // validates the merged parameters
    }
  }
  try {
    base.spec.Validate();
  } catch (const std::invalid_argument& e) {
    plant::ThrowAtPath(root, e.what());
  }
  // a tuned gain is the result of a search wherever it is written down: Calibrated
  for (const auto& path : ParameterPaths(j)) {
    base.origins[path] = path.rfind("tuned.", 0) == 0 ? ParamOrigin{plant::Provenance::kCalibrated, origin.source} : origin;
  }
  return base;
}

Json ParseJsonText(const std::string& text, const std::string& source) {
  // no input of seatbench nests deeply; a bound keeps recursive walks (dump, copy) off
  // the end of the stack
  constexpr int kMaxDepth = 64;
  // the keys seen in each open object or array, so a duplicated key is an error (the parser
  // would keep the last value without a word)
  struct Frame {
    bool object;
    std::set<std::string> keys;
    std::string last_key;
  };
  std::vector<Frame> open;
  const auto path = [&] {
    std::string p = "$";
    for (std::size_t i = 0; i + 1 < open.size(); ++i) p += open[i].object ? "." + open[i].last_key : "[]";
    return p;
  };
  const auto bounded = [&](int depth, Json::parse_event_t event, Json& parsed) {
    using E = Json::parse_event_t;
    if (depth >= kMaxDepth && (event == E::object_start || event == E::array_start)) {
      throw std::invalid_argument(source + ": not valid JSON: nested deeper than " +
                                  std::to_string(kMaxDepth) + " levels");
    }
    if (event == E::object_start || event == E::array_start) open.push_back({event == E::object_start, {}, {}});
    if ((event == E::object_end || event == E::array_end) && !open.empty()) open.pop_back();
    if (event == E::key && !open.empty()) {
      Frame& f = open.back();
      f.last_key = parsed.get<std::string>();
      if (!f.keys.insert(f.last_key).second) {
        throw std::invalid_argument(source + ": " + path() + ": the key \"" + io::Shorten(f.last_key) +
                                    "\" appears twice in one object; keep one (JSON would silently use the last)");
      }
    }
    return true;
  };
  // the parser would stop at a NUL and ignore what follows
  if (const std::size_t nul = text.find('\0'); nul != std::string::npos) {
    throw std::invalid_argument(source + ": not valid JSON (byte " + std::to_string(nul + 1) +
                                "): a NUL character; JSON text has none (is this a binary file?)");
  }
  // the parser's messages quote the token they stopped at, which can be megabytes long
  try {
    return Json::parse(text, bounded);
  } catch (const Json::parse_error& e) {
    throw std::invalid_argument(source + ": not valid JSON (byte " + std::to_string(e.byte) +
                                "): " + io::Shorten(e.what(), 300));
  } catch (const Json::exception& e) {  // a number beyond the double range (1e999)
    throw std::invalid_argument(source + ": not valid JSON: " + io::Shorten(e.what(), 300));
  }
}

std::string ReadTextFile(const std::string& path) { return io::ReadInputFile(path); }

Json ReadJsonFile(const std::string& path) { return ParseJsonText(ReadTextFile(path), path); }

Config LoadConfigFile(const std::string& path, Config base) {
  const Json j = ReadJsonFile(path);
  if (j.is_object() && j.contains("preset") && j.contains("parameters")) {
    throw PresetGivenAsParameters(path + " is a preset file (\"preset\", \"parameters\"), not a parameter file: give it "
                                  "as the preset, which is applied before every parameter file",
                                  path);
  }
  try {
    return ParseConfig(j, std::move(base), {plant::Provenance::kAssumed, "params file " + path});
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(path + ": " + e.what());
  }
}

Json DescribeConfig(const Config& config, const std::vector<std::string>& controllers,
                    const std::vector<std::string>& scenarios) {
  Json out;
  out["plant"] = WriteParamsWithProvenance(config.spec.plant);
  out["end_stops"] = WriteParamsWithProvenance(config.spec.end_stops);
  out["reference"] = WriteParamsWithProvenance(config.spec.reference);
  out["damper"] = WriteParamsWithProvenance(config.spec.damper);
  // only when it is not the model damper, so that the records of such jobs stay as they were
  if (config.spec.plant_damper) out["plant_damper"] = damper::DescribeDamperSection(*config.spec.plant_damper);
  out["actuation"] = WriteParamsWithProvenance(config.spec.actuation);
  out["hil"] = WriteParamsWithProvenance(config.spec.hil);
  out["simulation"] = WriteParamsWithProvenance(config.spec.sim);
  out["analysis"] = DescribeAnalysisParams(config.analysis);
  out["seed"] = config.seed;
  for (const auto& name : controllers) {
    // a tuned label is described by the blocks whose parameters hold its gains (a job's
    // top-level description spans blocks that do not)
    const ControllerLabel label = ParseControllerLabel(name);
    if (label.tuned && config.tuned_params.count(label.law) == 0) continue;
    out["controllers"][name] = controllers::FindController(label.law)
                                   .describe(config.ControllerParams(name), "$.controllers." + name);
  }
  for (const auto& name : scenarios) {
    const ScenarioDef& def = config.Scenario(name);
    out["scenarios"][name] = {{"generator", def.generator}, {"params", DescribeScenario(def)}};
  }
  for (const auto& [path, origin] : config.origins) {
    // "scenarios.<name>.<field>" lives under the scenario's "params"
    std::string pointer = "/" + path;
    std::replace(pointer.begin(), pointer.end(), '.', '/');
    if (path.rfind("scenarios.", 0) == 0) pointer.insert(pointer.rfind('/'), "/params");
    // "tuned.<law>.<gain>" is a gain of the label "<law>@tuned"
    if (path.rfind("tuned.", 0) == 0) {
      pointer.replace(0, std::string_view("/tuned").size(), "/controllers");
      pointer.insert(pointer.rfind('/'), kTunedSuffix);
    }
    const Json::json_pointer at(pointer);
    if (!out.contains(at)) continue;  // a controller or scenario this job does not describe
    out[at]["provenance"] = std::string(plant::ToString(origin.provenance));
    out[at]["source"] = origin.source;
  }
  return out;
}

ScenarioRun MakeScenarioRun(const Config& config, const std::string& scenario, controllers::ActuationLayer layer,
                            int rep) {
  ScenarioRun r;
  const ScenarioDef& def = config.Scenario(scenario);
  r.road_seed = config.RoadSeed(scenario, rep);
  r.spec = RunSpecFor(config.spec, layer, config.seed, r.road_seed);
  r.spec.Validate();
  r.road = MakeRoad(def, r.spec.sim.duration_s, r.spec.sim.dt_plant_s, r.road_seed);
  // the values, not where they came from (one end may name a parameter file by another path)
  Json described = DescribeConfig(config, {}, {scenario});
  const auto drop_sources = [](auto& self, Json& j) -> void {
    if (j.is_object()) j.erase("source");
    if (j.is_structured()) {
      for (auto& v : j) self(self, v);
    }
  };
  drop_sources(drop_sources, described);
  r.fingerprint = scenarios::Fnv1a64(described.dump() + "|" + std::string(plant::EnumToString(layer)) + "|" +
                                     std::to_string(r.road_seed));
  return r;
}

}  // namespace seatbench::bench
