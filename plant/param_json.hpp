#pragma once
// The one strict JSON reader and writer for parameter structs (see plant/parameter.hpp).
// Unknown keys are rejected with their JSON path; type errors and out-of-range values
// name the JSON path, the value and the allowed range.
#include <nlohmann/json.hpp>
#include <set>
#include <string>

#include "plant/parameter.hpp"

namespace seatbench::plant {

using Json = nlohmann::json;

// "$.a.b" style path of `key` below `parent`; a key of other characters (or longer than 80)
// as a quoted, shortened JSON string: `$.scenarios["../x"]`
std::string JsonPath(const std::string& parent, std::string_view key);

// `j` as JSON text for a message, cut like a CSV field (io::Shorten): a bad value can be
// megabytes long
std::string ValueText(const Json& j);

// throws std::invalid_argument "<path>: <message>"
[[noreturn]] void ThrowAtPath(const std::string& path, const std::string& message);

// throws unless `j` is an object; `path` names it in the message
void RequireObject(const Json& j, const std::string& path);

// throws naming the first key of `j` not in `known` (and lists the known ones)
void RejectUnknownKeys(const Json& j, const std::string& path, const std::set<std::string>& known);

// visitor that overwrites fields present in a JSON object and records which keys it knew
class JsonFieldReader {
 public:
  JsonFieldReader(const Json& object, std::string path);

  void operator()(std::string_view name, double& value, const plant::FieldMeta& meta);
  void operator()(std::string_view name, int& value, const plant::FieldMeta& meta);
  void operator()(std::string_view name, bool& value, const plant::FieldMeta& meta);
  void operator()(std::string_view name, std::string& value, const plant::FieldMeta& meta);
  template <class E>
    requires std::is_enum_v<E>
  void operator()(std::string_view name, E& value, const plant::FieldMeta&) {
    known_.emplace(name);
    const Json* j = Find(name);
    if (j == nullptr) return;
    if (!j->is_string() || !plant::EnumFromString(j->get<std::string>(), value)) {
      ThrowAtPath(JsonPath(path_, name),
                  "expected one of " + plant::EnumChoices<E>() + ", got " + ValueText(*j));
    }
  }

  // throws on any key of the object that no field claimed
  void Finish() const;

 private:
  const Json* Find(std::string_view name) const;

  const Json& object_;
  std::string path_;
  std::set<std::string> known_;
};

// visitor that writes every field as a plain value
class JsonFieldWriter {
 public:
  explicit JsonFieldWriter(Json& out) : out_(out) {}
  template <class T>
  void operator()(std::string_view name, const T& value, const plant::FieldMeta&) {
    if constexpr (std::is_enum_v<T>) {
      out_[std::string(name)] = std::string(plant::EnumToString(value));
    } else {
      out_[std::string(name)] = value;
    }
  }

 private:
  Json& out_;
};

// visitor that writes every field with its unit and provenance (results files, `list`)
class JsonProvenanceWriter {
 public:
  explicit JsonProvenanceWriter(Json& out) : out_(out) {}
  template <class T>
  void operator()(std::string_view name, const T& value, const plant::FieldMeta& meta) {
    Json entry;
    if constexpr (std::is_enum_v<T>) {
      entry["value"] = std::string(plant::EnumToString(value));
      entry["choices"] = plant::EnumChoices<T>();
    } else if constexpr (std::is_same_v<T, bool> || std::is_same_v<T, std::string>) {
      entry["value"] = value;
    } else {
      entry["value"] = value;
      entry["range"] = plant::RangeText(meta);
    }
    entry["unit"] = std::string(meta.unit);
    entry["provenance"] = std::string(plant::ToString(meta.provenance));
    entry["doc"] = std::string(meta.doc);
    out_[std::string(name)] = entry;
  }

 private:
  Json& out_;
};

// `defaults` overwritten by the keys of `j` (strict), then Validate()d; errors name `path`
template <class Params>
Params ReadParams(const Json& j, const std::string& path, Params defaults = {}) {
  JsonFieldReader reader(j, path);
  defaults.VisitFields(reader);
  reader.Finish();
  try {
    defaults.Validate();
  } catch (const std::invalid_argument& e) {
    ThrowAtPath(path, e.what());
  }
  return defaults;
}

template <class Params>
Json WriteParams(Params params) {
  Json out = Json::object();
  JsonFieldWriter writer(out);
  params.VisitFields(writer);
  return out;
}

template <class Params>
Json WriteParamsWithProvenance(Params params) {
  Json out = Json::object();
  JsonProvenanceWriter writer(out);
  params.VisitFields(writer);
  return out;
}

}  // namespace seatbench::plant
