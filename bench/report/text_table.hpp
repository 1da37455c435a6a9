#pragma once
// A table of strings rendered either as aligned plain text (terminal) or as a GitHub
// Markdown table (pull-request comments, reports).
#include <string>
#include <vector>

namespace seatbench::bench {

struct TextTable {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;

  // columns padded to their widest cell, two spaces apart, a dashed rule under the header
  // unless `rule` is false
  std::string Plain(bool rule = true) const;
  // "| a | b |" rows; at most `max_rows` rows, then a line saying how many were left out
  std::string Markdown(std::size_t max_rows = static_cast<std::size_t>(-1)) const;
};

// `value` with `digits` significant digits ("%.*g"); "nan"/"inf" spelt out
std::string FormatNumber(double value, int digits = 10);

// `value` through one printf conversion of a double ("%+.1f", "%.2f")
std::string FormatWith(const char* printf_format, double value);

}  // namespace seatbench::bench
