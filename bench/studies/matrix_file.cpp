#include "bench/studies/matrix_file.hpp"

#include <algorithm>
#include <cstdio>
#include <set>
#include <stdexcept>
#include <tuple>

#include "controllers/registry.hpp"
#include "damper/mr_damper_params.hpp"

namespace seatbench::bench {

namespace {

using plant::JsonPath;
using plant::RejectUnknownKeys;
using plant::RequireObject;
using plant::ThrowAtPath;

std::string ValueName(const Json& v) {
  if (v.is_string()) return v.get<std::string>();
  if (v.is_number()) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g", v.get<double>());
    return buf;
  }
  return v.dump();
}

// an optional string member of `obj`: `fallback` when absent, an error at its path when not a string
std::string OptionalString(const Json& obj, const char* key, const std::string& path,
                           std::string fallback) {
  if (!obj.contains(key)) return fallback;
  const Json& v = obj[key];
  if (!v.is_string()) ThrowAtPath(JsonPath(path, key), "expected a string, got " + plant::ValueText(v));
  return v.get<std::string>();
}

// a block's name: printed in headings, tables and figure titles, so printable and short
std::string BlockName(const Json& block, const std::string& path, std::string fallback) {
  std::string name = OptionalString(block, "name", path, std::move(fallback));
  const bool printable = std::all_of(name.begin(), name.end(), [](char c) {
    return static_cast<unsigned char>(c) >= 0x20 && c != 0x7f;
  });
  if (name.empty() || name.size() > 80 || !printable) {
    ThrowAtPath(JsonPath(path, "name"), "a block's name is 1 to 80 printable characters (no line breaks or control "
                                        "characters), got " + plant::ValueText(block["name"]));
  }
  return name;
}

std::vector<std::string> StringList(const Json& j, const std::string& path) {
  if (!j.is_array() || j.empty()) ThrowAtPath(path, "expected a non-empty array of names");
  std::vector<std::string> out;
  for (std::size_t i = 0; i < j.size(); ++i) {
    if (!j[i].is_string()) {
      ThrowAtPath(path + "[" + std::to_string(i) + "]", "expected a name, got " + plant::ValueText(j[i]));
    }
    out.push_back(j[i].get<std::string>());
  }
  return out;
}

int PositiveInt(const Json& j, const std::string& path) {
  if (!j.is_number_integer() || j.get<long long>() < 1 || j.get<long long>() > 10000) {
    ThrowAtPath(path, "expected an integer in [1, 10000], got " + plant::ValueText(j));
  }
  return j.get<int>();
}

// adds the scenario definitions of a "scenarios" object to the config; returns the
// members of each (one for a plain scenario, the product for a sweep)
std::map<std::string, std::vector<std::string>> AddScenarios(const Json& j, const std::string& path,
                                                             Config& config) {
  RequireObject(j, path);
  std::map<std::string, std::vector<std::string>> groups;
  for (const auto& item : j.items()) {
    const std::string p = JsonPath(path, item.key());
    const Json& def = item.value();
    RequireObject(def, p);
    RejectUnknownKeys(def, p, {"generator", "params", "sweep", "description"});
    if (!def.contains("generator") || !def["generator"].is_string()) {
      ThrowAtPath(JsonPath(p, "generator"), "required: the name of a road generator");
    }
    const std::string generator = def["generator"].get<std::string>();
    try {
      FindGenerator(generator);
    } catch (const std::invalid_argument& e) {
      ThrowAtPath(JsonPath(p, "generator"), e.what());
    }
    const Json params = def.value("params", Json::object());
    RequireObject(params, JsonPath(p, "params"));
    const std::string description = OptionalString(def, "description", p, "");
    // cartesian product of the sweep values; each member remembers where its swept values
    // came from, so that an error on one names the sweep entry and not `params`
    struct Member {
      std::string name;
      Json params;
      std::map<std::string, std::string> swept;  // key -> "$.….sweep.<key>[i]"
    };
    std::vector<Member> members{{item.key(), params, {}}};
    if (def.contains("sweep")) {
      const Json& sweep = def["sweep"];
      RequireObject(sweep, JsonPath(p, "sweep"));
      for (const auto& axis : sweep.items()) {
        const std::string ap = JsonPath(JsonPath(p, "sweep"), axis.key());
        if (!axis.value().is_array() || axis.value().empty()) {
          ThrowAtPath(ap, "expected a non-empty array of values");
        }
        std::vector<Member> next;
        for (const Member& base : members) {
          for (std::size_t i = 0; i < axis.value().size(); ++i) {
            Member m = base;
            m.name.append("_").append(ValueName(axis.value()[i]));  // not "_" + …: g++ 12's false -Wrestrict
            m.params[axis.key()] = axis.value()[i];
            m.swept[axis.key()] = ap + "[" + std::to_string(i) + "]";
            next.push_back(std::move(m));
          }
        }
        members = std::move(next);
      }
    }
    for (const Member& m : members) {
      try {
        CheckScenarioName(m.name);
      } catch (const std::invalid_argument& e) {
        // a swept name names the sweep that made it
        ThrowAtPath(m.swept.empty() ? p : JsonPath(p, "sweep"), e.what());
      }
      // a built-in of the name gives way; a name the file defines twice is an error
      for (auto it = config.scenarios.begin(); it != config.scenarios.end(); ++it) {
        if (it->name != m.name) continue;
        if (!it->params_path.empty()) ThrowAtPath(p, "scenario '" + m.name + "' is defined twice");
        config.scenarios.erase(it);
        break;
      }
      ScenarioDef sd{m.name, generator, m.params, description, JsonPath(p, "params")};
      try {
        DescribeScenario(sd);  // validates the parameters now, with their path
      } catch (const std::invalid_argument& e) {
        const std::string what = e.what();
        for (const auto& [key, at] : m.swept) {
          const std::string prefix = JsonPath(sd.params_path, key) + ":";
          if (what.starts_with(prefix)) ThrowAtPath(at, what.substr(prefix.size() + 1));
        }
        throw;
      }
      config.scenarios.push_back(sd);
      groups[item.key()].push_back(m.name);
    }
  }
  return groups;
}

MatrixSpec ParseBlock(const Json& b, const std::string& path, const Config& config,
                      const std::map<std::string, std::vector<std::string>>& groups,
                      int default_repetitions) {
  RequireObject(b, path);
  RejectUnknownKeys(b, path, {"name", "controllers", "scenarios", "layers", "repetitions", "frontier", "preset",
                              "parameters"});
  MatrixSpec spec;
  spec.repetitions = default_repetitions;
  if (b.contains("preset")) {
    if (!b["preset"].is_string()) ThrowAtPath(JsonPath(path, "preset"), "expected a preset name or file");
    spec.preset = b["preset"].get<std::string>();
  }
  if (b.contains("parameters")) {
    RequireObject(b["parameters"], JsonPath(path, "parameters"));
    spec.parameters = b["parameters"];
  }
  try {
    BlockConfig(config, spec);
  } catch (const std::invalid_argument& e) {
    ThrowAtPath(path, e.what());
  }
  if (b.contains("frontier")) {
    const Json& f = b["frontier"];
    if (!f.is_number_integer() || (f.get<long long>() != 0 && (f.get<long long>() < 2 || f.get<long long>() > kMaxFrontierPoints))) {
      ThrowAtPath(JsonPath(path, "frontier"), "expected 0 (no frontier) or an integer in [2, " +
                                                  std::to_string(kMaxFrontierPoints) + "] (passive voltages from 0 to phi_max), got " +
                                                  plant::ValueText(f));
    }
    spec.frontier_points = f.get<int>();
  }
  for (const char* key : {"controllers", "scenarios", "layers"}) {
    if (!b.contains(key)) ThrowAtPath(JsonPath(path, key), "required");
  }
  spec.controllers = StringList(b["controllers"], JsonPath(path, "controllers"));
  for (std::size_t i = 0; i < spec.controllers.size(); ++i) {
    // the label and the law; a passive voltage is checked against the damper when the job's
    // parameters are known (RunBlocks), as --params may still change it
    try {
      controllers::FindController(ParseControllerLabel(spec.controllers[i]).law);
    } catch (const std::invalid_argument& e) {
      ThrowAtPath(JsonPath(path, "controllers") + "[" + std::to_string(i) + "]", e.what());
    }
  }
  const auto scenario_names = StringList(b["scenarios"], JsonPath(path, "scenarios"));
  for (std::size_t i = 0; i < scenario_names.size(); ++i) {
    const auto g = groups.find(scenario_names[i]);
    if (g != groups.end()) {
      spec.scenarios.insert(spec.scenarios.end(), g->second.begin(), g->second.end());
      continue;
    }
    try {
      config.Scenario(scenario_names[i]);
    } catch (const std::invalid_argument& e) {
      ThrowAtPath(JsonPath(path, "scenarios") + "[" + std::to_string(i) + "]", e.what());
    }
    spec.scenarios.push_back(scenario_names[i]);
  }
  const auto layer_names = StringList(b["layers"], JsonPath(path, "layers"));
  for (std::size_t i = 0; i < layer_names.size(); ++i) {
    controllers::ActuationLayer layer{};
    if (!plant::EnumFromString(layer_names[i], layer)) {
      ThrowAtPath(JsonPath(path, "layers") + "[" + std::to_string(i) + "]",
                  "unknown actuation layer '" + layer_names[i] + "'; known layers: " +
                      plant::EnumChoices<controllers::ActuationLayer>());
    }
    spec.layers.push_back(layer);
  }
  if (b.contains("repetitions")) spec.repetitions = PositiveInt(b["repetitions"], JsonPath(path, "repetitions"));
  return spec;
}

}  // namespace

MatrixDefinition ParseMatrix(const Json& j, const std::string& source, Config& config) {
  try {
    RequireObject(j, "$");
    const std::set<std::string> block_keys{"controllers", "scenarios", "layers", "repetitions"};
    RejectUnknownKeys(j, "$",
                      {"name", "duration_s", "settle_s", "seed", "repetitions", "parameters",
                       "scenarios", "blocks", "controllers", "layers"});
    MatrixDefinition m;
    m.name = OptionalString(j, "name", "$", "matrix");
    if (j.contains("parameters")) {
      config = ParseConfig(j["parameters"], config, {plant::Provenance::kAssumed, "matrix file " + source},
                           "$.parameters");
    }
    if (j.contains("seed")) {
      if (!j["seed"].is_number_unsigned()) ThrowAtPath("$.seed", "expected a non-negative integer");
      config.seed = j["seed"].get<std::uint64_t>();
    }
    for (const char* key : {"duration_s", "settle_s"}) {
      if (!j.contains(key)) continue;
      if (!j[key].is_number()) ThrowAtPath(JsonPath("$", key), "expected a number, got " + plant::ValueText(j[key]));
      (std::string(key) == "duration_s" ? config.spec.sim.duration_s : config.spec.sim.settle_s) =
          j[key].get<double>();
    }
    try {
      config.spec.Validate();
    } catch (const std::invalid_argument& e) {
      ThrowAtPath("$", e.what());
    }
    const int repetitions = j.contains("repetitions") ? PositiveInt(j["repetitions"], "$.repetitions") : 1;
    // "scenarios" is a definitions object when blocks are given, a name list otherwise
    std::map<std::string, std::vector<std::string>> groups;
    if (j.contains("blocks")) {
      if (j.contains("scenarios")) groups = AddScenarios(j["scenarios"], "$.scenarios", config);
      const Json& blocks = j["blocks"];
      if (!blocks.is_array() || blocks.empty()) ThrowAtPath("$.blocks", "expected a non-empty array of blocks");
      for (std::size_t i = 0; i < blocks.size(); ++i) {
        const std::string path = "$.blocks[" + std::to_string(i) + "]";
        m.blocks.push_back(ParseBlock(blocks[i], path, config, groups, repetitions));
        m.block_names.push_back(BlockName(blocks[i], path, "block" + std::to_string(i)));
      }
      // results are keyed by scenario, controller and layer: a scenario runs under one set of
      // parameters in a job
      std::map<std::string, std::size_t> first_block;
      for (std::size_t i = 0; i < m.blocks.size(); ++i) {
        const MatrixSpec& b = m.blocks[i];
        for (const std::string& s : b.scenarios) {
          const auto [it, fresh] = first_block.try_emplace(s, i);
          const MatrixSpec& other = m.blocks[it->second];
          if (fresh || (other.preset == b.preset && other.parameters == b.parameters)) continue;
          ThrowAtPath("$.blocks[" + std::to_string(i) + "].scenarios",
                      "scenario '" + s + "' also runs in $.blocks[" + std::to_string(it->second) + "] ('" +
                          m.block_names[it->second] + "') under other parameters (preset or \"parameters\"); "
                          "results are keyed by scenario, so give one of them a scenario of its own name "
                          "(a definition under \"scenarios\" with the same generator)");
        }
      }
    } else {
      Json block = Json::object();
      for (const auto& key : block_keys) {
        if (j.contains(key) && key != "repetitions") block[key] = j[key];
      }
      m.blocks.push_back(ParseBlock(block, "$", config, groups, repetitions));
      m.block_names.push_back(m.name);
    }
    return m;
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(source + ": " + e.what());
  }
}

MatrixDefinition LoadMatrixFile(const std::string& path, Config& config) {
  return ParseMatrix(ReadJsonFile(path), path, config);
}

const char* DefaultMatrixJson() {
  return R"json({
  "name": "default",
  "duration_s": 50,
  "settle_s": 1,
  "repetitions": 3,
  "blocks": [
    {"name": "paper",
     "controllers": ["passive", "smc", "fuzzy_smc", "skyhook_backstepping", "backstepping_smc",
                     "skyhook_onoff", "skyhook_continuous", "groundhook", "hybrid_skyhook_groundhook",
                     "add", "sh_add", "lqr_clipped"],
     "scenarios": ["paper_road", "hil_sine"],
     "layers": ["mr"]},
    {"name": "paper_hil",
     "controllers": ["passive", "backstepping_smc"],
     "scenarios": ["paper_hil"],
     "layers": ["hil"]},
    {"name": "seat",
     "preset": "seat",
     "frontier": 11,
     "repetitions": 5,
     "controllers": ["passive", "smc", "smc@tuned", "fuzzy_smc", "fuzzy_smc@tuned", "skyhook_backstepping",
                     "backstepping_smc", "backstepping_smc@tuned", "skyhook_onoff", "skyhook_onoff@tuned",
                     "skyhook_continuous", "skyhook_continuous@tuned", "groundhook", "groundhook@tuned",
                     "hybrid_skyhook_groundhook", "hybrid_skyhook_groundhook@tuned", "add", "add@tuned",
                     "sh_add", "sh_add@tuned", "lqr_clipped", "lqr_clipped@tuned"],
     "scenarios": ["em1", "em3", "em5", "em6", "em8", "iso_C_20", "iso_D_20", "iso_E_20"],
     "layers": ["mr"]}
  ]
})json";
}

MatrixDefinition DefaultMatrixDefinition(Config& config) {
  return ParseMatrix(Json::parse(DefaultMatrixJson()), "default matrix", config);
}

void FilterMatrix(MatrixDefinition& m, const std::vector<std::string>& controllers,
                  const std::vector<std::string>& scenarios,
                  const std::optional<std::vector<controllers::ActuationLayer>>& layers,
                  std::optional<int> repetitions) {
  auto check = [](const std::vector<std::string>& wanted, const std::set<std::string>& present,
                  const char* what) {
    for (const auto& w : wanted) {
      if (present.count(w) == 0) {
        std::string list;
        for (const auto& p : present) list += (list.empty() ? "" : ", ") + p;
        throw std::invalid_argument(std::string("unknown ") + what + " '" + w + "' for this matrix; its " +
                                    what + "s: " + list);
      }
    }
  };
  std::set<std::string> all_controllers, all_scenarios;
  for (const auto& b : m.blocks) {
    all_controllers.insert(b.controllers.begin(), b.controllers.end());
    all_scenarios.insert(b.scenarios.begin(), b.scenarios.end());
  }
  // a registered law the matrix does not run joins every block
  std::vector<std::string> listed, outside;
  for (const auto& c : controllers) {
    bool registered = true;
    try {
      controllers::FindController(ParseControllerLabel(c).law);
    } catch (const std::invalid_argument&) {
      registered = false;
    }
    (all_controllers.count(c) == 0 && registered ? outside : listed).push_back(c);
  }
  check(listed, all_controllers, "controller");
  check(scenarios, all_scenarios, "scenario");
  auto keep = [](std::vector<std::string>& names, const std::vector<std::string>& wanted) {
    if (wanted.empty()) return;
    std::erase_if(names, [&](const std::string& n) {
      return std::find(wanted.begin(), wanted.end(), n) == wanted.end();
    });
  };
  MatrixDefinition out{m.name, {}, {}};
  for (std::size_t i = 0; i < m.blocks.size(); ++i) {
    MatrixSpec b = m.blocks[i];
    keep(b.controllers, controllers);
    b.controllers.insert(b.controllers.end(), outside.begin(), outside.end());
    keep(b.scenarios, scenarios);
    if (layers) b.layers = *layers;
    if (repetitions) b.repetitions = *repetitions;
    if (b.controllers.empty() || b.scenarios.empty()) continue;
    out.blocks.push_back(b);
    out.block_names.push_back(m.block_names[i]);
  }
  if (out.blocks.empty()) throw std::invalid_argument("the filters leave no run in the matrix");
  m = std::move(out);
}

void AddControllers(MatrixDefinition& m, const std::vector<std::string>& controllers) {
  for (const std::string& c : controllers) {
    try {
      controllers::FindController(ParseControllerLabel(c).law);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument("--add-controllers: " + std::string(e.what()));
    }
    for (MatrixSpec& b : m.blocks) {
      if (std::find(b.controllers.begin(), b.controllers.end(), c) == b.controllers.end()) b.controllers.push_back(c);
    }
  }
}

std::vector<HeadlineBlock> HeadlineBlocks(const Config& config, const MatrixDefinition& m) {
  std::vector<HeadlineBlock> out;
  out.reserve(m.blocks.size());
  for (std::size_t i = 0; i < m.blocks.size(); ++i) {
    const MatrixSpec& b = m.blocks[i];
    HeadlineBlock h;
    h.name = i < m.block_names.size() ? m.block_names[i] : "";
    if (!b.preset.empty()) h.detail = "preset " + b.preset;
    h.parameters = Json{{"preset", b.preset}, {"parameters", b.parameters}}.dump();
    h.yield_force_0v_n = damper::CoefficientsAt(BlockConfig(config, b).spec.damper, 0.0).f_y_n;
    out.push_back(std::move(h));
  }
  return out;
}

MatrixSpec Flatten(const MatrixDefinition& m) {
  MatrixSpec out;
  auto add = [](auto& to, const auto& from) {
    for (const auto& v : from) {
      if (std::find(to.begin(), to.end(), v) == to.end()) to.push_back(v);
    }
  };
  out.repetitions = 1;
  for (const auto& b : m.blocks) {
    add(out.controllers, b.controllers);
    add(out.scenarios, b.scenarios);
    add(out.layers, b.layers);
    out.repetitions = std::max(out.repetitions, b.repetitions);
  }
  return out;
}

std::vector<RunRecord> RunMatrixDefinition(const Config& config, const MatrixDefinition& m,
                                           bool keep_series, int jobs, const ProgressFn& progress,
                                           const RunControl& control) {
  std::vector<MatrixSpec> blocks = m.blocks;
  for (MatrixSpec& b : blocks) {
    b.keep_series = keep_series;
    b.jobs = jobs;
  }
  return RunBlocks(config, std::move(blocks), progress, control);
}

}  // namespace seatbench::bench
