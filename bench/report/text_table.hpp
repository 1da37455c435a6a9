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

// a table cell of a number: `decimals` after the point (io::FormatFixed), "n/a" for a value
// that is not available (not finite)
std::string TableNumber(double value, int decimals);

}  // namespace seatbench::bench
