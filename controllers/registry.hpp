#pragma once
// The controller registry: the built-in laws in an explicit, alphabetical table in
// registry.cpp (adding one is one file pair and one row there, its tunable gains included),
// followed by the laws registered at run time from outside the tree (plug-ins, Python).
#include <deque>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "controllers/controller.hpp"
#include "plant/plant_params.hpp"

namespace seatbench::controllers {

enum class GainScale { kLinear, kLog };

// one gain `seatbench tune` searches, and its box (every built-in box is Assumed: it
// brackets the paper's or the law's default by one to two decades, log scale for gains that
// act multiplicatively, linear for switching gains that may be 0)
struct GainBox {
  std::string key;  // the controller's JSON parameter name
  double min;
  double max;
  GainScale scale;
};

// builds the controller from its JSON parameters (strict; `path` names the JSON object in
// error messages); `model` is the control model the law uses
using MakeControllerFn =
    std::function<std::unique_ptr<Controller>(const plant::PlantParams& model, const Json& params,
                                              const std::string& path)>;
// every parameter (defaults overridden by `params`) with unit and provenance
using DescribeControllerFn = std::function<Json(const Json& params, const std::string& path)>;

struct ControllerEntry {
  std::string name;  // snake_case
  std::string description;
  MakeControllerFn make;
  DescribeControllerFn describe;
  std::vector<GainBox> gains;  // what `tune` searches (empty: the law has no free gain)
  // where the law comes from: empty for a built-in law, else e.g. "plugin /path/x.so"
  std::string origin;
};

// every entry: the built-in table, then the registered laws in order of registration.
// References stay valid as laws are registered (a deque grows at its end only).
const std::deque<ControllerEntry>& Registry();

// adds a law from outside the tree; throws std::invalid_argument when the name is not
// snake_case, is taken by a built-in law, or is taken by another registered law (unless
// `replace`, which overwrites a registered law of that name; a built-in one never). Not to be
// called while runs are under way.
const ControllerEntry& RegisterController(ControllerEntry entry, bool replace = false);

// throws std::invalid_argument listing the known names when `name` is not registered
const ControllerEntry& FindController(std::string_view name);

// names of every registered controller, in table order
std::string ControllerNames();

// the five laws compared in the paper, in its table order
std::span<const std::string_view> PaperControllers();

}  // namespace seatbench::controllers
