#pragma once
// The damper model registry: one row per forward model (tanh, bouc_wen, bingham) with its
// name, description, the parse/describe of its JSON parameter block and its fit to rig data.
// Used by `seatbench damper synth --model-params`, the config's "plant_damper" section,
// `seatbench list dampers`, `seatbench identify` and the damper fuzz target. Adding a model is one file pair in damper/, one alternative of
// DamperModelParams and one row in registry.cpp.
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "damper/damper_model_params.hpp"
#include "damper/model_selection.hpp"
#include "plant/param_json.hpp"

namespace seatbench::damper {

// one fit `seatbench identify` runs: a model's own (named as the model) or a richer variant
// of it, whose damper is that model's with more of its parameters free
struct DamperFitEntry {
  std::string_view name;         // "bouc_wen", "bouc_wen_n", ...
  std::string_view description;  // what it frees
  FitFn fit;
  // the fit whose result seeds this one's swarm (IdentifyOptions::start; "" none): it comes
  // earlier in fit order
  std::string_view extends;
  // the order `--model all` fits in and the index of its random stream,
  // DeriveSeed(seed, "identify", fit_order)
  int fit_order;
};

struct DamperModelEntry {
  std::string_view name;
  std::string_view description;
  // the model's parameters: `base` (the model's defaults unless it holds this model)
  // overridden by the keys of `params` (strict); errors name `path`
  DamperModelParams (*parse)(const plant::Json& params, const std::string& path,
                                     const DamperModelParams& base);
  // every parameter with value, unit, range, provenance and doc
  plant::Json (*describe)(const DamperModelParams& params);
  // its fits to rig data (`seatbench identify`): its own first, then its variants
  std::span<const DamperFitEntry> fits;
};

// alphabetical
std::span<const DamperModelEntry> DamperRegistry();

// "bingham, bouc_wen, tanh"
std::string DamperModelNames();

// throws std::invalid_argument listing the known names when `name` is not registered
const DamperModelEntry& FindDamperModel(std::string_view name);

// every model's fits, in fit order
std::vector<const DamperFitEntry*> DamperFits();

// "tanh, bouc_wen, ..." in fit order
std::string DamperFitNames();

// throws std::invalid_argument listing the known fits when `name` is none
const DamperFitEntry& FindDamperFit(std::string_view name);

// the registry row of a parameter set's model
const DamperModelEntry& EntryOf(const DamperModelParams& params);

// `model` is a registered name; `j` an object of the model's keys (strict, over the
// defaults), a file with a "plant_damper" section of that model, or, for tanh, a parameter
// file with a "damper" section (what `seatbench identify` writes). Throws std::invalid_argument naming `source` and the JSON path.
DamperModelParams ParseDamperModel(const plant::Json& j, std::string_view model,
                                           const std::string& source);

// the config section {"model": "<name>", "params": {...}} (strict; "params" optional, as
// ParseDamperModel reads it, over `base` when `base` is of that model); errors name `path`
DamperModelParams ParseDamperSection(const plant::Json& j, const std::string& path,
                                             const DamperModelParams& base);

// the section's field paths below `section` ("plant_damper.model", "plant_damper.eta_per_s")
std::vector<std::string> DamperSectionPaths(const plant::Json& j, const std::string& section);

// {"model": {...}, <every parameter with unit and provenance>} (results files, `list`)
plant::Json DescribeDamperSection(const DamperModelParams& params);

}  // namespace seatbench::damper
