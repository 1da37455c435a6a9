// The tunable gains of every registry entry (what `seatbench tune` searches): each box names a
// real parameter whose default lies inside it, and the law accepts both ends of every box.
#include <catch2/catch.hpp>
#include <string>

#include "controllers/registry.hpp"

namespace seatbench::controllers {
namespace {

TEST_CASE("every registered controller's tunable gains are valid boxes", "[controllers][tuning]") {
  const auto index = GENERATE(range(std::size_t{0}, Registry().size()));
  const ControllerEntry& entry = Registry()[index];
  INFO(entry.name);
  const Json defaults = entry.describe(Json::object(), "$");
  const plant::PlantParams model;
  for (const GainBox& box : entry.gains) {
    INFO(box.key);
    REQUIRE(defaults.contains(box.key));
    const double value = defaults[box.key]["value"].get<double>();
    CHECK(box.min < box.max);
    if (box.scale == GainScale::kLog) CHECK(box.min > 0.0);
    CHECK(value >= box.min);
    CHECK(value <= box.max);
    for (const double end : {box.min, box.max}) {
      CHECK_NOTHROW(entry.make(model, Json{{box.key, end}}, "$"));
    }
  }
}

TEST_CASE("a law without free gains has an empty box list", "[controllers][tuning]") {
  CHECK(FindController("skyhook_backstepping").gains.empty());
  CHECK(FindController("linear_damper").gains.size() == 1);
}

}  // namespace
}  // namespace seatbench::controllers
