#include "bench/report/text_table.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "io/format.hpp"

namespace seatbench::bench {

namespace {

// display width of UTF-8 text: every byte that does not continue a character
std::size_t Width(const std::string& s) {
  return static_cast<std::size_t>(
      std::count_if(s.begin(), s.end(), [](char c) { return (static_cast<unsigned char>(c) & 0xC0) != 0x80; }));
}

}  // namespace

std::string TextTable::Plain(bool rule) const {
  std::vector<std::size_t> widths(header.size(), 0);
  auto grow = [&](const std::vector<std::string>& row) {
    for (std::size_t c = 0; c < row.size() && c < widths.size(); ++c) {
      widths[c] = std::max(widths[c], Width(row[c]));
    }
  };
  grow(header);
  for (const auto& row : rows) grow(row);
  auto line = [&](const std::vector<std::string>& row) {
    std::string out;
    for (std::size_t c = 0; c < widths.size(); ++c) {
      const std::string cell = c < row.size() ? row[c] : "";
      out += cell;
      if (c + 1 < widths.size()) out += std::string(widths[c] - Width(cell) + 2, ' ');
    }
    while (!out.empty() && out.back() == ' ') out.pop_back();
    return out + "\n";
  };
  std::string out = line(header);
  std::size_t total = 0;
  for (const std::size_t w : widths) total += w + 2;
  if (rule) out += std::string(total > 2 ? total - 2 : 0, '-') + "\n";
  for (const auto& row : rows) out += line(row);
  return out;
}

std::string TextTable::Markdown(std::size_t max_rows) const {
  auto line = [](const std::vector<std::string>& row) {
    std::string out = "|";
    for (const auto& cell : row) out += " " + cell + " |";
    return out + "\n";
  };
  std::string out = line(header) + "|";
  for (std::size_t c = 0; c < header.size(); ++c) out += "---|";
  out += "\n";
  for (std::size_t i = 0; i < rows.size() && i < max_rows; ++i) out += line(rows[i]);
  if (rows.size() > max_rows) {
    out += "\n… and " + std::to_string(rows.size() - max_rows) + " more rows\n";
  }
  return out;
}

std::string TableNumber(double value, int decimals) {
  return std::isfinite(value) ? io::FormatFixed(value, decimals) : "n/a";
}

}  // namespace seatbench::bench
