// The tuning space (controllers/tuning_space.cpp) over every registry entry: a row for each
// controller, each box naming a real parameter whose default lies inside it, and the law
// accepting both ends of every box.
#include <catch2/catch.hpp>
#include <stdexcept>
#include <string>

#include "controllers/registry.hpp"
#include "controllers/tuning_space.hpp"

namespace seatbench::controllers {
namespace {

TEST_CASE("every registered controller has a tuning-space row with valid boxes",
          "[controllers][tuning]") {
  const auto index = GENERATE(range(std::size_t{0}, Registry().size()));
  const ControllerEntry& entry = Registry()[index];
  INFO(entry.name);
  const auto gains = TunableGains(entry.name);
  const Json defaults = entry.describe(Json::object(), "$");
  const plant::PlantParams model;
  for (const GainBox& box : gains) {
    INFO(box.key);
    REQUIRE(defaults.contains(std::string(box.key)));
    const double value = defaults[std::string(box.key)]["value"].get<double>();
    CHECK(box.min < box.max);
    if (box.scale == GainScale::kLog) CHECK(box.min > 0.0);
    CHECK(value >= box.min);
    CHECK(value <= box.max);
    for (const double end : {box.min, box.max}) {
      CHECK_NOTHROW(entry.make(model, Json{{std::string(box.key), end}}, "$"));
    }
  }
}

TEST_CASE("a name without a tuning-space row is an error naming it", "[controllers][tuning]") {
  CHECK_THROWS_WITH(TunableGains("no_such_law"), Catch::Matchers::Contains("no_such_law"));
  CHECK(TunableGains("skyhook_backstepping").empty());
}

}  // namespace
}  // namespace seatbench::controllers
