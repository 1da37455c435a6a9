#include "bench/engine/scenario_catalog.hpp"

#include <algorithm>
#include <array>
#include <cstdio>
#include <optional>
#include <stdexcept>
#include <string>

#include "io/format.hpp"
#include "scenarios/iso7096.hpp"

namespace seatbench::bench {

namespace {

using plant::ReadParams;

// a road profile from a CSV file (scenarios::ReadRoadCsv)
struct CsvRoadParams {
  std::string path;
  double speed_m_per_s = 0.0;

  template <class V>
  void VisitFields(V& v) {
    constexpr auto A = plant::Provenance::kAssumed;
    v("path", path, plant::FieldMeta{.unit = "",
                                     .provenance = A,
                                     .min = -plant::kInf,
                                     .max = plant::kInf,
                                     .doc = "CSV with columns time_s,z0_m or distance_m,z0_m"});
    v("speed_m_per_s", speed_m_per_s,
      plant::FieldMeta{.unit = "m/s",
                       .provenance = A,
                       .min = 0.0,
                       .max = 200.0,
                       .doc = "vehicle speed for a distance_m profile (0: the file has time_s)"});
  }
  void Validate() const {
    if (path.empty()) throw std::invalid_argument("csv road: path is required");
    plant::ValidateFields(*this, "csv_road.");
  }
};

// adapters from the generators' signatures to the table's
template <class P, scenarios::RoadProfile (*F)(const P&, double, double, std::uint64_t)>
scenarios::RoadProfile Seeded(const Json& j, const std::string& path, double duration_s,
                              double dt_s, std::uint64_t seed) {
  return F(ReadParams<P>(j, path), duration_s, dt_s, seed);
}

template <class P, scenarios::RoadProfile (*F)(const P&, double, double)>
scenarios::RoadProfile Deterministic(const Json& j, const std::string& path, double duration_s,
                                     double dt_s, std::uint64_t) {
  return F(ReadParams<P>(j, path), duration_s, dt_s);
}

scenarios::RoadProfile Csv(const Json& j, const std::string& path, double duration_s, double dt_s,
                           std::uint64_t) {
  const CsvRoadParams p = ReadParams<CsvRoadParams>(j, path);
  std::optional<double> speed;
  if (p.speed_m_per_s > 0.0) speed = p.speed_m_per_s;
  scenarios::RoadProfile road = scenarios::ReadRoadCsv(p.path, dt_s, speed);
  if (road.DurationS() + 1e-9 < duration_s) {
    throw std::invalid_argument(p.path + ": the profile lasts " + std::to_string(road.DurationS()) +
                                " s, the run needs " + std::to_string(duration_s) + " s");
  }
  return road;
}

template <class P>
Json Describe(const Json& j, const std::string& path) {
  return plant::WriteParamsWithProvenance(ReadParams<P>(j, path));
}

using namespace scenarios;

// alphabetical
const std::array kGenerators{
    GeneratorEntry{"bump", "single cosine bump h/2 (1 - cos(2 pi x / L)) at speed v", false,
                   Deterministic<BumpParams, GenerateBumpRoad>, Describe<BumpParams>},
    GeneratorEntry{"chirp", "logarithmic (or linear) sine sweep, 0.5-20 Hz by default", false,
                   Deterministic<ChirpParams, GenerateChirpRoad>, Describe<ChirpParams>},
    GeneratorEntry{"csv", "a measured profile: time_s,z0_m or distance_m,z0_m with a speed", false,
                   Csv, Describe<CsvRoadParams>},
    GeneratorEntry{"iso7096",
                   "ISO 7096 seat-rig platform acceleration EM1-EM9 (base platform, HVLab values)",
                   true, Seeded<Iso7096Params, GenerateIso7096Platform>, Describe<Iso7096Params>},
    GeneratorEntry{"iso_filtered", "ISO 8608 class A-H, filtered white noise with a low cut-off",
                   true, Seeded<IsoRoadParams, GenerateIsoRoadFilteredNoise>, Describe<IsoRoadParams>},
    GeneratorEntry{"iso_harmonic", "ISO 8608 class A-H, harmonic superposition 0.011-2.83 cycle/m",
                   true, Seeded<IsoRoadParams, GenerateIsoRoadHarmonic>, Describe<IsoRoadParams>},
    GeneratorEntry{"paper_ou", "the paper's filtered white noise road, exact OU steps (docs/model.md §7.1)",
                   true, Seeded<PaperRoadParams, GeneratePaperRoad>, Describe<PaperRoadParams>},
    GeneratorEntry{"sine", "z0 = A sin(2 pi f t)", false,
                   Deterministic<SineRoadParams, GenerateSineRoad>, Describe<SineRoadParams>},
};

std::string ParamsPath(const ScenarioDef& def) {
  return def.params_path.empty() ? "$.scenarios." + def.name : def.params_path;
}

}  // namespace

std::span<const GeneratorEntry> Generators() { return kGenerators; }

const GeneratorEntry& FindGenerator(std::string_view name) {
  std::string known;
  for (const auto& g : kGenerators) {
    if (g.name == name) return g;
    known += (known.empty() ? "" : ", ") + std::string(g.name);
  }
  throw std::invalid_argument("unknown road generator '" + std::string(name) +
                              "'; known generators: " + known);
}

std::vector<ScenarioDef> BuiltinScenarios() {
  std::vector<ScenarioDef> out{
      ScenarioDef{"hil_sine", "sine", Json::object(),
                  "the HIL bench input 0.03 sin(4 pi t) m as a plain road (Paper)", ""},
      ScenarioDef{"paper_road", "paper_ou", Json::object(),
                  "random road, G_q 3.2e-5 m^3, 20 m/s, q = 1 (Paper)", ""},
  };
  // ISO 7096 seat-rig inputs em1 ... em9, after the paper's scenarios
  for (const auto& entry : plant::EnumNames<EmClass>::kTable) {
    const std::string class_name(entry.second);  // "EM1"
    const std::string description =
        "ISO 7096 " + class_name + " seat-rig platform input (Assumed, HVLab values)";
    out.push_back(ScenarioDef{"em" + class_name.substr(2), "iso7096",
                              Json{{"em_class", class_name}}, description, ""});
  }
  // the default matrix's other inputs, and a sweep and a bump at their generators' defaults
  for (const char* iso_class : {"C", "D", "E"}) {
    out.push_back(ScenarioDef{std::string("iso_") + iso_class + "_20", "iso_filtered",
                              Json{{"iso_class", iso_class}, {"speed_m_per_s", 20}},
                              std::string("ISO 8608 class ") + iso_class + " road at 20 m/s (filtered white noise)", ""});
  }
  out.push_back(ScenarioDef{"paper_hil", "sine", Json::object(),
                            "the paper's HIL experiment: 0.03 sin(4 pi t) m, for the emulated bench (layer hil)", ""});
  out.push_back(ScenarioDef{"chirp", "chirp", Json::object(), "0.5-20 Hz logarithmic sine sweep, 10 mm", ""});
  out.push_back(ScenarioDef{"bump", "bump", Json::object(), "50 mm x 1 m cosine bump at 5 m/s", ""});
  return out;
}

scenarios::RoadProfile MakeRoad(const ScenarioDef& def, double duration_s, double dt_s,
                                std::uint64_t seed) {
  return FindGenerator(def.generator)
      .make(def.params, ParamsPath(def), duration_s, dt_s, seed);
}

Json DescribeScenario(const ScenarioDef& def) {
  return FindGenerator(def.generator).describe(def.params, ParamsPath(def));
}

bool IsRandom(const ScenarioDef& def) { return FindGenerator(def.generator).random; }

void CheckScenarioName(const std::string& name) {
  const auto alnum = [](char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9'); };
  const auto allowed = [&](char c) { return alnum(c) || c == '_' || c == '.' || c == '+' || c == '-'; };
  std::string why;
  if (name.empty()) {
    why = "is empty";
  } else if (name.size() > kMaxScenarioName) {
    why = "is " + std::to_string(name.size()) + " characters long, above " + std::to_string(kMaxScenarioName);
  } else if (!alnum(name.front())) {
    why = "must start with a letter or a digit";
  } else if (!std::all_of(name.begin(), name.end(), allowed)) {
    why = "may hold only A-Z a-z 0-9 _ . + -";
  } else if (name.find("__") != std::string::npos) {
    why = "may not hold \"__\", which separates the parts of a run's file name";
  }
  if (!why.empty()) {
    // a NUL or a control character shown as an escape, not written to the terminal
    std::string shown;
    for (const char c : io::Shorten(name, 60)) {
      if (static_cast<unsigned char>(c) < 0x20) {
        char buf[8];
        std::snprintf(buf, sizeof buf, "\\x%02x", static_cast<unsigned char>(c));
        shown += buf;
      } else {
        shown += c;
      }
    }
    throw std::invalid_argument("scenario name '" + shown + "' " + why + " (a scenario's name names its runs' files: 1 to " +
                                std::to_string(kMaxScenarioName) +
                                " characters of A-Z a-z 0-9 _ . + -, a letter or digit first, no \"__\")");
  }
}

std::optional<double> SeatLimitPct(const ScenarioDef& def) {
  if (def.generator != "iso7096") return std::nullopt;
  const auto limit = scenarios::EmSeatLimit(ReadParams<scenarios::Iso7096Params>(def.params, ParamsPath(def)).em_class);
  if (!limit) return std::nullopt;
  return 100.0 * *limit;
}

}  // namespace seatbench::bench
