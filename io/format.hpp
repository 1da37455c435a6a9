#pragma once
// Numbers as text, for every table, report and message: one place, one spelling of the
// values that are not finite ("nan", "inf", "-inf").
#include <string>
#include <string_view>

namespace seatbench::io {

// `value` with `digits` significant digits ("%.*g"); "nan"/"inf"/"-inf" spelt out
std::string FormatNumber(double value, int digits = 10);

// `value` with `decimals` after the point ("%.*f"); a value that rounds to zero without its
// sign ("0.0", not "-0.0"); "nan"/"inf"/"-inf" spelt out
std::string FormatFixed(double value, int decimals);

// `value` through one printf conversion of a double ("%+.1f", "%.2f"); "nan"/"inf"/"-inf" spelt
// out as by FormatNumber (printf would write "-nan" for some NaNs)
std::string FormatWith(const char* printf_format, double value);

// `text` for a message, cut after `max` characters (a garbage line can be megabytes long)
inline std::string Shorten(std::string_view text, std::size_t max = 80) {
  if (text.size() <= max) return std::string(text);
  return std::string(text.substr(0, max)) + "... (" + std::to_string(text.size()) + " characters)";
}


}  // namespace seatbench::io
