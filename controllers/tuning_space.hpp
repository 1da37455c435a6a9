#pragma once
// Which gains of each registered controller `seatbench tune` searches, and over which box.
// One table next to the registry (tuning_space.cpp, alphabetical); every box is Assumed:
// it brackets the paper's or the law's default by one to two decades (log scale for
// gains that act multiplicatively, linear for switching gains that may be 0).
#include <span>
#include <string_view>

namespace seatbench::controllers {

enum class GainScale { kLinear, kLog };

struct GainBox {
  std::string_view key;  // the controller's JSON parameter name
  double min;
  double max;
  GainScale scale;
};

// the tunable gains of a registered controller (an empty span: the law has no free gain);
// throws std::invalid_argument for a name without a row
std::span<const GainBox> TunableGains(std::string_view controller);

// names of every controller with a row, in table order
std::span<const std::string_view> TuningSpaceControllers();

}  // namespace seatbench::controllers
