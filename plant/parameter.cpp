#include "plant/parameter.hpp"

namespace seatbench::plant {

std::string_view ToString(Provenance p) {
  switch (p) {
    case Provenance::kPaper:
      return "Paper";
    case Provenance::kDerived:
      return "Derived";
    case Provenance::kAssumed:
      return "Assumed";
    case Provenance::kCalibrated:
      return "Calibrated";
  }
  return "?";
}

std::string RangeText(const FieldMeta& meta) {
  std::ostringstream out;
  out << (meta.min_open || std::isinf(meta.min) ? "(" : "[");
  if (std::isinf(meta.min)) {
    out << "-inf";
  } else {
    out << meta.min;
  }
  out << ", ";
  if (std::isinf(meta.max)) {
    out << "inf";
  } else {
    out << meta.max;
  }
  out << (meta.max_open || std::isinf(meta.max) ? ")" : "]");
  return out.str();
}

void CheckRange(std::string_view prefix, std::string_view name, double value,
                const FieldMeta& meta) {
  const bool below = meta.min_open ? !(value > meta.min) : !(value >= meta.min);
  const bool above = meta.max_open ? !(value < meta.max) : !(value <= meta.max);
  if (!std::isfinite(value) || below || above) {
    std::ostringstream out;
    out << prefix << name << " = " << value << " is outside the allowed range "
        << RangeText(meta);
    if (!meta.unit.empty()) out << " " << meta.unit;
    throw std::invalid_argument(out.str());
  }
}

}  // namespace seatbench::plant
