#include "plant/param_json.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "io/format.hpp"

namespace seatbench::plant {

std::string JsonPath(const std::string& parent, std::string_view key) {
  const auto plain = [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '-' ||
           c == '+' || c == '@' || c == '.';
  };
  if (!key.empty() && key.size() <= 80 && std::all_of(key.begin(), key.end(), plain)) {
    return parent + "." + std::string(key);
  }
  // any other key as a quoted JSON string (escaped, shortened): `$.scenarios["../x"]`
  return parent + "[" +
         io::Shorten(Json(std::string(key)).dump(-1, ' ', false, Json::error_handler_t::replace), 80) + "]";
}

std::string ValueText(const Json& j) { return io::Shorten(j.dump()); }

void ThrowAtPath(const std::string& path, const std::string& message) {
  throw std::invalid_argument(path + ": " + message);
}

void RequireObject(const Json& j, const std::string& path) {
  if (!j.is_object()) ThrowAtPath(path, "expected a JSON object, got " + std::string(j.type_name()));
}

void RejectUnknownKeys(const Json& j, const std::string& path, const std::set<std::string>& known) {
  for (const auto& item : j.items()) {
    if (known.count(item.key()) == 0) {
      std::string list;
      for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
      ThrowAtPath(JsonPath(path, item.key()), "unknown key; known keys here: " + list);
    }
  }
}

JsonFieldReader::JsonFieldReader(const Json& object, std::string path)
    : object_(object), path_(std::move(path)) {
  RequireObject(object_, path_);
}

const Json* JsonFieldReader::Find(std::string_view name) const {
  const auto it = object_.find(std::string(name));
  return it == object_.end() ? nullptr : &*it;
}

void JsonFieldReader::operator()(std::string_view name, double& value,
                                 const plant::FieldMeta& meta) {
  known_.emplace(name);
  const Json* j = Find(name);
  if (j == nullptr) return;
  const std::string path = JsonPath(path_, name);
  if (!j->is_number()) ThrowAtPath(path, "expected a number, got " + ValueText(*j));
  value = j->get<double>();
  try {
    plant::CheckRange("", "value", value, meta);
  } catch (const std::invalid_argument& e) {
    ThrowAtPath(path, e.what());
  }
}

void JsonFieldReader::operator()(std::string_view name, int& value, const plant::FieldMeta& meta) {
  known_.emplace(name);
  const Json* j = Find(name);
  if (j == nullptr) return;
  const std::string path = JsonPath(path_, name);
  if (!j->is_number_integer()) ThrowAtPath(path, "expected an integer, got " + ValueText(*j));
  const auto wide = j->get<long long>();
  try {
    plant::CheckRange("", "value", static_cast<double>(wide), meta);
  } catch (const std::invalid_argument& e) {
    ThrowAtPath(path, e.what());
  }
  value = static_cast<int>(wide);
}

void JsonFieldReader::operator()(std::string_view name, bool& value, const plant::FieldMeta&) {
  known_.emplace(name);
  const Json* j = Find(name);
  if (j == nullptr) return;
  if (!j->is_boolean()) ThrowAtPath(JsonPath(path_, name), "expected true or false, got " + ValueText(*j));
  value = j->get<bool>();
}

void JsonFieldReader::operator()(std::string_view name, std::string& value, const plant::FieldMeta&) {
  known_.emplace(name);
  const Json* j = Find(name);
  if (j == nullptr) return;
  if (!j->is_string()) ThrowAtPath(JsonPath(path_, name), "expected a string, got " + ValueText(*j));
  value = j->get<std::string>();
}

void JsonFieldReader::Finish() const { RejectUnknownKeys(object_, path_, known_); }

}  // namespace seatbench::plant
