#pragma once
// Parameter metadata shared by every parameter struct in seatbench.
//
// A parameter struct is an aggregate with default member initialisers and one
// `template <class V> void VisitFields(V& v)` that calls, for each field,
//   v("name_with_unit_suffix", field, FieldMeta{...});
// That single table drives validation, JSON reading and writing, `seatbench list`
// and the provenance block of every results file, so a field is described once.
#include <cmath>
#include <limits>
#include <span>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>

namespace seatbench::plant {

// where a parameter value comes from (docs/model.md: the provenance words)
enum class Provenance { kPaper, kDerived, kAssumed, kCalibrated };

std::string_view ToString(Provenance p);

inline constexpr double kInf = std::numeric_limits<double>::infinity();

// unit, provenance, allowed range and a one-line description of one field
struct FieldMeta {
  std::string_view unit;  // "kg", "N/m", "" for dimensionless
  Provenance provenance = Provenance::kAssumed;
  double min = -kInf;
  double max = kInf;
  bool min_open = false;  // true: value must be > min rather than >= min
  bool max_open = false;
  std::string_view doc;
};

// named enumerators for enum-valued fields; specialise EnumNames<E>::kTable
template <class E>
struct EnumNames;

template <class E>
std::string_view EnumToString(E value) {
  for (const auto& [v, name] : EnumNames<E>::kTable) {
    if (v == value) return name;
  }
  return "?";
}

// all names of an enum joined by ", " (for error messages and --help)
template <class E>
std::string EnumChoices() {
  std::string out;
  for (const auto& entry : EnumNames<E>::kTable) {
    if (!out.empty()) out += ", ";
    out += entry.second;
  }
  return out;
}

template <class E>
bool EnumFromString(std::string_view name, E& value) {
  for (const auto& [v, n] : EnumNames<E>::kTable) {
    if (n == name) {
      value = v;
      return true;
    }
  }
  return false;
}

// "[min, max)" style text of a field's allowed range
std::string RangeText(const FieldMeta& meta);

// throws std::invalid_argument "<prefix><name> = <value> is outside <range>"
// when value is not finite or not in the field's range
void CheckRange(std::string_view prefix, std::string_view name, double value,
                const FieldMeta& meta);

// visitor that range-checks every numeric field of a parameter struct
class RangeValidator {
 public:
  explicit RangeValidator(std::string prefix) : prefix_(std::move(prefix)) {}
  void operator()(std::string_view name, const double& value, const FieldMeta& meta) const {
    CheckRange(prefix_, name, value, meta);
  }
  void operator()(std::string_view name, const int& value, const FieldMeta& meta) const {
    CheckRange(prefix_, name, static_cast<double>(value), meta);
  }
  void operator()(std::string_view, const bool&, const FieldMeta&) const {}
  void operator()(std::string_view, const std::string&, const FieldMeta&) const {}
  template <class E>
    requires std::is_enum_v<E>
  void operator()(std::string_view, const E&, const FieldMeta&) const {}

 private:
  std::string prefix_;
};

// range-checks every field of `params`; `prefix` names the struct in messages ("plant.").
// VisitFields hands out references to the fields, so it runs on a copy.
template <class Params>
void ValidateFields(const Params& params, std::string prefix) {
  Params copy = params;
  RangeValidator validator(std::move(prefix));
  copy.VisitFields(validator);
}

}  // namespace seatbench::plant
