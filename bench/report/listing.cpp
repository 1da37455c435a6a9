#include "bench/report/listing.hpp"

#include <sstream>

#include "damper/registry.hpp"
#include "bench/engine/scenario_catalog.hpp"
#include "controllers/registry.hpp"

namespace seatbench::bench {

namespace sc = controllers;

namespace {

// one line per parameter: name = value unit [provenance] description
std::string FieldLines(const Json& fields) {
  std::ostringstream out;
  for (const auto& item : fields.items()) {
    const Json& v = item.value();
    out << "      " << item.key() << " = " << v["value"].dump();
    if (!v["unit"].get<std::string>().empty()) out << " " << v["unit"].get<std::string>();
    if (v.contains("range")) out << " in " << v["range"].get<std::string>();
    if (v.contains("choices")) out << " (one of " << v["choices"].get<std::string>() << ")";
    out << " [" << v["provenance"].get<std::string>();
    if (v.contains("source")) out << ", " << v["source"].get<std::string>();
    out << "] " << v["doc"].get<std::string>() << "\n";
  }
  return out.str();
}
}  // namespace

std::string ListText(const std::string& what, const Config& config) {
  std::ostringstream out;
  std::vector<std::string> controllers, scenarios;
  for (const auto& e : sc::Registry()) controllers.emplace_back(e.name);
  for (const auto& s : config.scenarios) scenarios.push_back(s.name);
  const Json described = DescribeConfig(config, controllers, scenarios);
  if (what == "controllers" || what == "all") {
    out << "controllers (registry):\n";
    for (const auto& e : sc::Registry()) {
      out << "  " << e.name << " — " << e.description << (e.origin.empty() ? "" : " [" + e.origin + "]") << "\n";
      out << FieldLines(described["controllers"][e.name]);
    }
  }
  if (what == "scenarios" || what == "all") {
    out << "scenarios:\n";
    for (const auto& s : config.scenarios) {
      out << "  " << s.name << " (generator " << s.generator << ") — " << s.description << "\n";
      out << FieldLines(described["scenarios"][s.name]["params"]);
    }
    out << "generators (a matrix file's \"scenarios\": {NAME: {\"generator\": G, \"params\": {...}, "
           "\"sweep\": {...}}}; the parameters with their defaults):\n";
    for (const GeneratorEntry& g : Generators()) {
      out << "  " << g.name << (g.random ? " (random: one road per seed)" : "") << " — " << g.description << "\n";
      try {
        out << FieldLines(g.describe(Json::object(), "$.params"));
      } catch (const std::invalid_argument& e) {
        out << "      no defaults for every parameter: " << e.what() << "\n";
      }
    }
  }
  if (what == "dampers" || what == "all") {
    out << "damper models (registry; the damper the seat feels is the section \"plant_damper\": "
           "{\"model\": NAME, \"params\": {...}}, by default the model damper \"damper\" (tanh)):\n";
    for (const auto& e : damper::DamperRegistry()) {
      const bool in_plant = config.spec.plant_damper && damper::ModelName(*config.spec.plant_damper) == e.name;
      out << "  " << e.name << (in_plant ? " (the plant damper)" : "") << " — " << e.description << "\n";
      Json fields = in_plant ? described["plant_damper"] : e.describe(e.parse(Json::object(), "$", {}));
      fields.erase("model");
      out << FieldLines(fields);
    }
  }
  if (what == "layers" || what == "all") {
    out << "actuation layers: " << plant::EnumChoices<sc::ActuationLayer>() << "\n"
        << "  ideal_active      desired force applied as is (theory check)\n"
        << "  ideal_semiactive  applied only while dissipative (F*xdot >= 0), else 0\n"
        << "  mr                inverse model -> voltage -> forward MR damper (the paper's simulation)\n";
  }
  if (what == "parameters" || what == "all") {
    out << "parameter file sections (JSON; every key optional, unknown keys are errors;\n"
           "controllers and scenarios take the keys listed above under their name):\n";
    for (const auto& item : described.items()) {
      if (!item.value().is_object() || item.key() == "controllers" || item.key() == "scenarios") continue;
      out << "  " << item.key() << "\n" << FieldLines(item.value());
    }
    out << "  seed = " << config.seed << " (base seed of the random roads)\n";
  }
  return out.str();
}

}  // namespace seatbench::bench
