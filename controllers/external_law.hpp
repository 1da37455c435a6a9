#pragma once
// What a law from outside the tree (a plug-in, a Python class) declares about its parameters,
// read once when it is registered, and the strict checks every built-in law's JSON gets:
// unknown names and wrong types rejected naming the JSON path, numbers outside the declared
// range rejected, tunable gains over numeric parameters with their default inside the box.
#include <string>
#include <vector>

#include "plant/param_json.hpp"
#include "controllers/registry.hpp"

namespace seatbench::controllers {

class DeclaredParams {
 public:
  DeclaredParams() = default;
  // `declared`: an object of name -> default (a number, a bool or a string), or name ->
  // {"value": default, "unit", "doc", "provenance" (Paper|Derived|Assumed|Calibrated, default
  // Assumed), "min", "max"}; null means none. `where` names the law in messages.
  DeclaredParams(const Json& declared, const std::string& where);

  // every declared name with its default, overridden by `params` (strict; errors name `path`)
  Json Merge(const Json& params, const std::string& path) const;
  // Merge() with each value's unit, provenance, range and doc (the `describe` of an entry)
  Json Describe(const Json& params, const std::string& path) const;
  // the tunable gains from a JSON array of {"key", "min", "max", "scale": "linear"|"log"};
  // null means none
  std::vector<GainBox> Gains(const Json& tunable) const;

 private:
  struct Field {
    std::string name;
    Json value;
    std::string unit, doc;
    plant::Provenance provenance = plant::Provenance::kAssumed;
    double min = -plant::kInf;
    double max = plant::kInf;
  };
  const Field* Find(const std::string& name) const;

  std::string where_;
  std::vector<Field> fields_;
};

}  // namespace seatbench::controllers
