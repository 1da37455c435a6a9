#pragma once
// The controller registry: an explicit, alphabetical table in registry.cpp.
// Adding a controller is one file pair and one row there.
#include <memory>
#include <span>
#include <string>
#include <string_view>

#include "controllers/controller.hpp"
#include "plant/plant_params.hpp"

namespace seatbench::controllers {

struct ControllerEntry {
  std::string_view name;
  std::string_view description;
  // builds the controller from its JSON parameters (strict; `path` names the JSON
  // object in error messages); `model` is the control model the law uses
  std::unique_ptr<Controller> (*make)(const plant::PlantParams& model, const Json& params,
                                      const std::string& path);
  // every parameter (defaults overridden by `params`) with unit and provenance
  Json (*describe)(const Json& params, const std::string& path);
};

std::span<const ControllerEntry> Registry();

// throws std::invalid_argument listing the known names when `name` is not registered
const ControllerEntry& FindController(std::string_view name);

// names of every registered controller, in table order
std::string ControllerNames();

// the five laws compared in the paper, in its table order
std::span<const std::string_view> PaperControllers();

}  // namespace seatbench::controllers
