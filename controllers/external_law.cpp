#include "controllers/external_law.hpp"
#include "io/format.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace seatbench::controllers {

namespace {

[[noreturn]] void Reject(const std::string& where, const std::string& message) {
  throw std::invalid_argument(where + ": " + message);
}

bool SameType(const Json& a, const Json& b) {
  return (a.is_number() && b.is_number()) || (a.is_boolean() && b.is_boolean()) ||
         (a.is_string() && b.is_string());
}

std::string TypeName(const Json& j) {
  if (j.is_number()) return "a number";
  if (j.is_boolean()) return "true or false";
  if (j.is_string()) return "a string";
  return std::string("a JSON ") + j.type_name();
}

// "[min, max]"
std::string Range(double min, double max) {
  std::ostringstream out;
  out << '[' << min << ", " << max << ']';
  return out.str();
}

double ReadBound(const Json& spec, const char* key, double fallback, const std::string& where) {
  if (!spec.contains(key)) return fallback;
  const Json& j = spec[key];
  if (!j.is_number() || !std::isfinite(j.get<double>())) {
    Reject(where, std::string("'") + key + "' must be a finite number, got " + plant::ValueText(j));
  }
  return j.get<double>();
}

}  // namespace

DeclaredParams::DeclaredParams(const Json& declared, const std::string& where) : where_(where) {
  if (declared.is_null()) return;
  if (!declared.is_object()) Reject(where, "the parameters must be a JSON object, got " + plant::ValueText(declared));
  for (const auto& item : declared.items()) {
    const std::string at = where + " parameter '" + item.key() + "'";
    Field f;
    f.name = item.key();
    const Json& spec = item.value();
    if (spec.is_object()) {
      plant::RejectUnknownKeys(spec, at, {"value", "unit", "doc", "provenance", "min", "max"});
      if (!spec.contains("value")) Reject(at, "needs a \"value\" (its default)");
      f.value = spec["value"];
      for (const auto& [key, target] : {std::pair{"unit", &f.unit}, std::pair{"doc", &f.doc}}) {
        if (!spec.contains(key)) continue;
        if (!spec[key].is_string()) Reject(at, std::string("'") + key + "' must be a string");
        *target = spec[key].get<std::string>();
      }
      if (spec.contains("provenance")) {
        const Json& p = spec["provenance"];
        bool found = false;
        for (const auto candidate : {plant::Provenance::kPaper, plant::Provenance::kDerived,
                                     plant::Provenance::kAssumed, plant::Provenance::kCalibrated}) {
          if (p.is_string() && p.get<std::string>() == plant::ToString(candidate)) {
            f.provenance = candidate;
            found = true;
          }
        }
        if (!found) Reject(at, "provenance must be one of Paper, Derived, Assumed, Calibrated, got " + plant::ValueText(p));
      }
      f.min = ReadBound(spec, "min", f.min, at);
      f.max = ReadBound(spec, "max", f.max, at);
    } else {
      f.value = spec;
    }
    if (!f.value.is_number() && !f.value.is_boolean() && !f.value.is_string()) {
      Reject(at, "the default must be a number, true/false or a string, got " + plant::ValueText(f.value));
    }
    if (f.value.is_number()) {
      const double v = f.value.get<double>();
      if (!std::isfinite(v) || v < f.min || v > f.max) {
        Reject(at, "the default " + plant::ValueText(f.value) + " is outside " + Range(f.min, f.max));
      }
      f.value = v;  // every number a double, so that a law reads one type
    }
    fields_.push_back(std::move(f));
  }
}

const DeclaredParams::Field* DeclaredParams::Find(const std::string& name) const {
  for (const Field& f : fields_) {
    if (f.name == name) return &f;
  }
  return nullptr;
}

Json DeclaredParams::Merge(const Json& params, const std::string& path) const {
  plant::RequireObject(params, path);
  Json out = Json::object();
  for (const Field& f : fields_) out[f.name] = f.value;
  for (const auto& item : params.items()) {
    const Field* f = Find(item.key());
    const std::string at = plant::JsonPath(path, item.key());
    if (f == nullptr) {
      std::string known;
      for (const Field& g : fields_) known += (known.empty() ? "" : ", ") + g.name;
      plant::ThrowAtPath(at, "unknown parameter" + (known.empty() ? std::string(" (the law has none)") : "; known: " + known));
    }
    const Json& v = item.value();
    if (!SameType(v, f->value)) plant::ThrowAtPath(at, "expected " + TypeName(f->value) + ", got " + plant::ValueText(v));
    if (v.is_number()) {
      const double x = v.get<double>();
      if (!std::isfinite(x) || x < f->min || x > f->max) {
        plant::ThrowAtPath(at, plant::ValueText(v) + " is outside " + Range(f->min, f->max));
      }
      out[f->name] = x;
    } else {
      out[f->name] = v;
    }
  }
  return out;
}

Json DeclaredParams::Describe(const Json& params, const std::string& path) const {
  const Json merged = Merge(params, path);
  Json out = Json::object();
  for (const Field& f : fields_) {
    Json entry;
    entry["value"] = merged[f.name];
    if (f.value.is_number()) entry["range"] = Range(f.min, f.max);
    entry["unit"] = f.unit;
    entry["provenance"] = std::string(plant::ToString(f.provenance));
    entry["doc"] = f.doc;
    out[f.name] = entry;
  }
  return out;
}

std::vector<GainBox> DeclaredParams::Gains(const Json& tunable) const {
  std::vector<GainBox> gains;
  if (tunable.is_null()) return gains;
  if (!tunable.is_array()) Reject(where_, "the tunable gains must be a JSON array, got " + plant::ValueText(tunable));
  for (const Json& g : tunable) {
    const std::string at = where_ + " tunable gain " + plant::ValueText(g);
    if (!g.is_object()) Reject(at, "expected an object {\"key\", \"min\", \"max\", \"scale\"}");
    plant::RejectUnknownKeys(g, at, {"key", "min", "max", "scale"});
    if (!g.contains("key") || !g["key"].is_string()) Reject(at, "needs a \"key\" naming a parameter");
    const Field* f = Find(g["key"].get<std::string>());
    if (f == nullptr || !f->value.is_number()) Reject(at, "the key must name a numeric parameter");
    GainBox box{f->name, ReadBound(g, "min", f->min, at), ReadBound(g, "max", f->max, at), GainScale::kLinear};
    if (g.contains("scale")) {
      const Json& s = g["scale"];
      if (s == "log") {
        box.scale = GainScale::kLog;
      } else if (s != "linear") {
        Reject(at, "scale must be \"linear\" or \"log\", got " + plant::ValueText(s));
      }
    }
    const double v = f->value.get<double>();
    if (!std::isfinite(box.min) || !std::isfinite(box.max) || !(box.min < box.max)) {
      Reject(at, "needs finite min < max");
    }
    if (box.scale == GainScale::kLog && !(box.min > 0.0)) Reject(at, "a log-scaled box needs min > 0");
    if (box.min < f->min || box.max > f->max) Reject(at, "the box leaves the parameter's range");
    if (v < box.min || v > box.max) Reject(at, "the default " + io::FormatNumber(v, 6) + " is outside the box");
    gains.push_back(std::move(box));
  }
  return gains;
}

}  // namespace seatbench::controllers
