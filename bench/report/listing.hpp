#pragma once
// `seatbench list` as text: every registered controller, scenario and road generator, damper
// model, actuation layer and parameter section, with values, units, ranges, provenance and
// the source of each overridden value.
#include <string>

#include "bench/engine/config.hpp"

namespace seatbench::bench {

// `what`: controllers, scenarios, dampers, layers, parameters or all
std::string ListText(const std::string& what, const Config& config);

}  // namespace seatbench::bench
