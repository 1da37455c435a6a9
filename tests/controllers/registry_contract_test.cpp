// The controller contract (DESIGN.md, Interfaces) over every registry entry: finite outputs,
// bitwise rerun after Reset(), independent clones that carry the state, JSON round trip,
// strict JSON (unknown keys and wrong types rejected naming the key), name() = entry name.
#include <algorithm>
#include <bit>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>
#include <vector>

#include "controllers/registry.hpp"
#include "scenarios/rng.hpp"

namespace seatbench::controllers {
namespace {

using Catch::Matchers::Contains;

// a deterministic spread of observations: displacements to ±5 cm, velocities to ±0.8 m/s,
// both skyhook states, stroke and seat accelerations to ±30 m/s², then a few extreme ones
std::vector<Observation> Observations(std::uint64_t seed, int count) {
  scenarios::Rng rng(seed);
  std::vector<Observation> out;
  for (int k = 0; k < count; ++k) {
    Observation o;
    o.time_s = 1e-3 * k;
    o.dt_s = 1e-3;
    for (int i = 0; i < 6; ++i) {
      const double scale = i % 2 == 0 ? 0.05 : 0.8;
      o.plant[i] = rng.Uniform(-scale, scale);
      o.reference[i] = rng.Uniform(-scale, scale);
    }
    o.c_sh_n_s_per_m = rng.Uniform01() < 0.5 ? 0.0 : 2000.0;
    o.e1_m_s = rng.Uniform(-1e-3, 1e-3);
    o.stroke_accel_m_per_s2 = rng.Uniform(-30.0, 30.0);
    o.seat_accel_m_per_s2 = rng.Uniform(-30.0, 30.0);
    out.push_back(o);
  }
  Observation zero;
  out.push_back(zero);
  Observation large;
  large.plant << 0.5, 10.0, -0.5, -10.0, 0.2, 5.0;
  large.reference << -0.5, -10.0, 0.5, 10.0, -0.2, -5.0;
  large.c_sh_n_s_per_m = 2000.0;
  large.e1_m_s = 1.0;
  large.stroke_accel_m_per_s2 = 1e3;
  large.seat_accel_m_per_s2 = -1e3;
  out.push_back(large);
  Observation tiny = large;
  tiny.plant *= 1e-12;
  tiny.reference *= 1e-12;
  tiny.e1_m_s = 1e-15;
  out.push_back(tiny);
  return out;
}

std::uint64_t Bits(double x) { return std::bit_cast<std::uint64_t>(x); }

// every field of a command, bit for bit (NaN surfaces compare equal to themselves)
bool SameBits(const Command& a, const Command& b) {
  return a.force_based == b.force_based && a.eq22_gate == b.eq22_gate &&
         Bits(a.force_n) == Bits(b.force_n) &&
         Bits(a.voltage_v) == Bits(b.voltage_v) &&
         Bits(a.sliding_surface) == Bits(b.sliding_surface);
}

std::vector<Command> Run(Controller& c, const std::vector<Observation>& obs, std::size_t begin,
                         std::size_t end) {
  std::vector<Command> out;
  for (std::size_t k = begin; k < end; ++k) out.push_back(c.Step(obs[k]));
  return out;
}

void RequireSameBits(const std::vector<Command>& a, const std::vector<Command>& b) {
  REQUIRE(a.size() == b.size());
  for (std::size_t k = 0; k < a.size(); ++k) {
    INFO("command " << k);
    REQUIRE(SameBits(a[k], b[k]));
  }
}

TEST_CASE("registry: every entry honours the controller contract", "[registry]") {
  const ControllerEntry& entry = Registry()[GENERATE(range(std::size_t{0}, Registry().size()))];
  const std::string name(entry.name);
  INFO("controller " << name);
  const plant::PlantParams model;
  const std::string path = "$.controller";
  const std::unique_ptr<Controller> c = entry.make(model, Json::object(), path);
  REQUIRE(c != nullptr);
  const std::vector<Observation> obs = Observations(0x5eed, 400);

  SECTION("name() is the entry name") { CHECK(c->name() == entry.name); }

  SECTION("finite commands over a range of observations") {
    bool any_surface = false;
    bool any_nan_surface = false;
    for (const Observation& o : obs) {
      const Command cmd = c->Step(o);
      if (cmd.force_based) {
        CHECK(std::isfinite(cmd.force_n));
      } else {
        CHECK(std::isfinite(cmd.voltage_v));
        CHECK(cmd.voltage_v >= 0.0);
      }
      if (std::isnan(cmd.sliding_surface)) {
        any_nan_surface = true;
      } else {
        any_surface = true;
        CHECK(std::isfinite(cmd.sliding_surface));
      }
    }
    // a law either reports its surface at every sample or never
    CHECK(any_surface != any_nan_surface);
  }

  SECTION("Reset() makes a rerun bitwise identical") {
    const auto first = Run(*c, obs, 0, obs.size());
    c->Reset();
    const auto second = Run(*c, obs, 0, obs.size());
    RequireSameBits(first, second);
    // and matches a freshly made controller
    const auto fresh = entry.make(model, Json::object(), path);
    RequireSameBits(first, Run(*fresh, obs, 0, obs.size()));
  }

  SECTION("Clone() carries the state and is independent") {
    const std::size_t half = obs.size() / 2;
    const auto reference = Run(*entry.make(model, Json::object(), path), obs, 0, obs.size());
    const std::vector<Command> second_half(reference.begin() + static_cast<std::ptrdiff_t>(half),
                                           reference.end());
    Run(*c, obs, 0, half);
    const std::unique_ptr<Controller> clone = c->Clone();
    REQUIRE(clone != nullptr);
    CHECK(clone->name() == c->name());
    CHECK(clone->Params() == c->Params());
    // the clone continues exactly as the original would
    RequireSameBits(Run(*clone, obs, half, obs.size()), second_half);
    // stepping the clone further (other observations, a Reset) leaves the original alone
    Run(*clone, Observations(0xbad, 50), 0, 50);
    clone->Reset();
    Run(*clone, obs, half, obs.size());
    RequireSameBits(Run(*c, obs, half, obs.size()), second_half);
  }

  SECTION("Params() round-trips through make") {
    const Json params = c->Params();
    REQUIRE(params.is_object());
    CHECK(entry.make(model, params, path)->Params() == params);
    // non-default values too: every real field moved inside its range
    Json moved = params;
    for (auto& item : moved.items()) {
      if (item.value().is_number_float()) item.value() = item.value().get<double>() * 1.5 + 0.25;
    }
    const Json back = entry.make(model, moved, path)->Params();
    CHECK(back == moved);
    if (!params.empty()) CHECK(back != params);
  }

  SECTION("describe() reports every parameter with the value make() resolves") {
    const Json described = entry.describe(Json::object(), path);
    const Json params = c->Params();
    REQUIRE(described.size() == params.size());
    for (const auto& item : params.items()) {
      INFO("parameter " << item.key());
      REQUIRE(described.contains(item.key()));
      CHECK(described[item.key()]["value"] == item.value());
      CHECK(described[item.key()].contains("provenance"));
    }
  }

  SECTION("an unknown key is rejected, naming it") {
    const Json bad = {{"no_such_key", 1}};
    CHECK_THROWS_AS(entry.make(model, bad, path), std::invalid_argument);
    CHECK_THROWS_WITH(entry.make(model, bad, path), Contains("no_such_key") && Contains(path));
    CHECK_THROWS_AS(entry.describe(bad, path), std::invalid_argument);
  }

  SECTION("a non-object is rejected") {
    CHECK_THROWS_AS(entry.make(model, Json::array({1, 2}), path), std::invalid_argument);
    CHECK_THROWS_WITH(entry.make(model, Json(3.0), path), Contains(path));
  }

  SECTION("a wrong type or an out-of-range value is rejected, naming the field") {
    const Json described = entry.describe(Json::object(), path);
    const Json params = c->Params();
    int real_fields = 0;
    for (const auto& item : params.items()) {
      if (!item.value().is_number_float()) continue;
      ++real_fields;
      const std::string& field = item.key();
      INFO("field " << field);
      const Json bad = {{field, "abc"}};
      CHECK_THROWS_AS(entry.make(model, bad, path), std::invalid_argument);
      CHECK_THROWS_WITH(entry.make(model, bad, path), Contains(path + "." + field));
      // a field bounded below by 0 rejects −1, naming the field
      const std::string range = described[field]["range"].get<std::string>();
      if (range.rfind("[0,", 0) == 0 || range.rfind("(0,", 0) == 0) {
        CHECK_THROWS_WITH(entry.make(model, Json{{field, -1.0}}, path),
                          Contains(path + "." + field) && Contains("-1"));
      }
    }
    if (real_fields == 0) SUCCEED(name << " has no real-valued parameter");
  }
}

TEST_CASE("registry: table order, names and lookup", "[registry]") {
  const auto& reg = Registry();
  REQUIRE(reg.size() >= 5);
  for (std::size_t i = 1; i < reg.size(); ++i)
    CHECK(reg[i - 1].name < reg[i].name);  // alphabetical, unique
  for (const auto& e : reg) CHECK(&FindController(e.name) == &e);
  for (const std::string_view paper : PaperControllers()) CHECK_NOTHROW(FindController(paper));

  CHECK_THROWS_AS(FindController("nope"), std::invalid_argument);
  try {
    FindController("nope");
  } catch (const std::invalid_argument& e) {
    const std::string message = e.what();
    CHECK_THAT(message, Contains("nope"));
    for (const auto& entry : reg) CHECK_THAT(message, Contains(std::string(entry.name)));
  }
  const std::string names = ControllerNames();
  for (const auto& entry : reg) CHECK_THAT(names, Contains(std::string(entry.name)));
}

TEST_CASE("registry: enum fields reject unknown choices, naming the choices", "[registry]") {
  const plant::PlantParams model;
  for (const char* name : {"smc", "fuzzy_smc", "backstepping_smc"}) {
    INFO(name);
    const Json bad = {{"switching", "tanh"}};
    CHECK_THROWS_WITH(FindController(name).make(model, bad, "$.c"),
                      Contains("$.c.switching") && Contains("sgn") && Contains("sat"));
    CHECK_THROWS_AS(FindController(name).make(model, Json{{"switching", 1}}, "$.c"),
                    std::invalid_argument);
  }
}

// docs/controllers.md "Adding a controller", in-tree route: a law is a file pair, one registry row (with its
// tunable gains) and, for a .cpp, one line in controllers/CMakeLists.txt. This names each place
// and fails on a second table of every law (as the tuning space once was).
TEST_CASE("adding a controller: one registry row, its .cpp in the CMake list, no other table of laws",
          "[registry]") {
  namespace fs = std::filesystem;
  const fs::path root = fs::path(SEATBENCH_TEST_DATA_DIR).parent_path().parent_path();
  const auto read = [](const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  const std::string cmake = read(root / "controllers" / "CMakeLists.txt");
  for (const auto& file : fs::directory_iterator(root / "controllers")) {
    if (file.path().extension() != ".cpp") continue;
    INFO("controllers/" << file.path().filename().string() << " must be in controllers/CMakeLists.txt");
    CHECK_THAT(cmake, Contains("  " + file.path().filename().string()));
  }
  std::vector<std::string> built_in;
  for (const ControllerEntry& e : Registry()) {
    if (!e.origin.empty()) continue;
    built_in.push_back(e.name);
    INFO(e.name << ": the law's header is controllers/" << e.name << ".hpp");
    CHECK(fs::exists(root / "controllers" / (e.name + ".hpp")));
  }
  REQUIRE(built_in.size() >= 13);
  // the default matrix document names the laws it runs; it registers none (a law it omits
  // runs with --add-controllers)
  const std::vector<fs::path> runs_laws{root / "bench" / "studies" / "matrix_file.cpp"};
  for (const char* folder : {"plant", "damper", "controllers", "scenarios", "analysis", "bench", "python"}) {
    for (const auto& file : fs::recursive_directory_iterator(root / folder)) {
      const fs::path& p = file.path();
      if (!file.is_regular_file() || p == root / "controllers" / "registry.cpp") continue;
      if (std::find(runs_laws.begin(), runs_laws.end(), p) != runs_laws.end()) continue;
      const std::string text = read(p);
      const bool every = std::all_of(built_in.begin(), built_in.end(), [&](const std::string& name) {
        return text.find('"' + name + '"') != std::string::npos || text.find("\\\"" + name + "\\\"") != std::string::npos;
      });
      INFO(p.string() << " names every built-in law: a table besides controllers/registry.cpp");
      CHECK_FALSE(every);
    }
  }
}

}  // namespace
}  // namespace seatbench::controllers
