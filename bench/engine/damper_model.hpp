#pragma once
// The damper model registry: one row per forward model (tanh, bouc_wen, bingham) with its
// name, description, the parse/describe of its JSON parameter block and its fit to rig data.
// Used by `seatbench damper synth --model-params`, the config's "plant_damper" section,
// `seatbench list dampers`, `seatbench identify` and the damper fuzz target. Adding a model is one file pair in damper/, one alternative of
// damper::DamperModelParams and one row in damper_model.cpp.
#include <span>
#include <string>
#include <string_view>

#include "controllers/param_json.hpp"
#include "damper/damper_model_params.hpp"
#include "damper/model_selection.hpp"

namespace seatbench::bench {

struct DamperModelEntry {
  std::string_view name;
  std::string_view description;
  // the model's parameters: `base` (the model's defaults unless it holds this model)
  // overridden by the keys of `params` (strict); errors name `path`
  damper::DamperModelParams (*parse)(const controllers::Json& params, const std::string& path,
                                     const damper::DamperModelParams& base);
  // every parameter with value, unit, range, provenance and doc
  controllers::Json (*describe)(const damper::DamperModelParams& params);
  // its fit to rig data (`seatbench identify`), and the fit's place: the order `--model all`
  // fits in and the index of its random stream, DeriveSeed(seed, "identify", fit_order)
  damper::FitFn fit;
  int fit_order;
};

// alphabetical
std::span<const DamperModelEntry> DamperRegistry();

// "bingham, bouc_wen, tanh"
std::string DamperModelNames();

// throws std::invalid_argument listing the known names when `name` is not registered
const DamperModelEntry& FindDamperModel(std::string_view name);

// the registry row of a parameter set's model
const DamperModelEntry& EntryOf(const damper::DamperModelParams& params);

// `model` is a registered name; `j` an object of the model's keys (strict, over the
// defaults), a file with a "plant_damper" section of that model, or, for tanh, a parameter
// file with a "damper" section (what `seatbench identify` writes). Throws std::invalid_argument naming `source` and the JSON path.
damper::DamperModelParams ParseDamperModel(const controllers::Json& j, std::string_view model,
                                           const std::string& source);

// the config section {"model": "<name>", "params": {...}} (strict; "params" optional, as
// ParseDamperModel reads it, over `base` when `base` is of that model); errors name `path`
damper::DamperModelParams ParseDamperSection(const controllers::Json& j, const std::string& path,
                                             const damper::DamperModelParams& base);

// the section's field paths below `section` ("plant_damper.model", "plant_damper.eta_per_s")
std::vector<std::string> DamperSectionPaths(const controllers::Json& j, const std::string& section);

// {"model": {...}, <every parameter with unit and provenance>} (results files, `list`)
controllers::Json DescribeDamperSection(const damper::DamperModelParams& params);

}  // namespace seatbench::bench
