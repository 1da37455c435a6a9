#pragma once
// Field-level CSV parsing shared by every CSV reader (rig data, road profiles): trim,
// split on commas (a field may be wrapped in double quotes), and strict numbers.
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

namespace seatbench::damper {

// one CSV field without surrounding white space
inline std::string_view Trim(std::string_view s) {
  const auto not_space = [](char c) { return c != ' ' && c != '\t' && c != '\r' && c != '\n'; };
  while (!s.empty() && !not_space(s.front())) s.remove_prefix(1);
  while (!s.empty() && !not_space(s.back())) s.remove_suffix(1);
  return s;
}

inline std::string_view Unquote(std::string_view s) {
  s = Trim(s);
  if (s.size() >= 2 && s.front() == '"' && s.back() == '"') s = Trim(s.substr(1, s.size() - 2));
  return s;
}

inline std::vector<std::string_view> SplitFields(std::string_view line) {
  std::vector<std::string_view> fields;
  std::size_t start = 0;
  while (true) {
    const auto comma = line.find(',', start);
    fields.push_back(Unquote(line.substr(start, comma - start)));
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return fields;
}

// `text` for a message, cut after `max` characters (a garbage line can be megabytes long)
inline std::string Shorten(std::string_view text, std::size_t max = 80) {
  if (text.size() <= max) return std::string(text);
  return std::string(text.substr(0, max)) + "... (" + std::to_string(text.size()) + " characters)";
}

// "<path>: line N", where every message about a CSV row points
inline std::string CsvWhere(const std::string& path, std::size_t line) {
  return path + ": line " + std::to_string(line);
}

// the file opened for reading; throws std::invalid_argument "<path>: …" for a folder or a
// file that cannot be opened
inline std::ifstream OpenCsv(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    throw std::invalid_argument(path + ": is a folder, expected a file");
  }
  std::ifstream file(path);
  if (!file) throw std::invalid_argument(path + ": cannot open the file");
  return file;
}

inline bool ParseNumber(std::string_view text, double& value) {
  if (!text.empty() && text.front() == '+') text.remove_prefix(1);
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  return !text.empty() && error == std::errc() && end == text.data() + text.size() &&
         std::isfinite(value);
}

}  // namespace seatbench::damper
