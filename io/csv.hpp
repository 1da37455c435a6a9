#pragma once
// CSV as every reader of seatbench reads it (rig data, road profiles): a header line found
// past blank and '#' lines (a UTF-8 BOM dropped), fields split on commas (a field may be
// wrapped in double quotes), strict finite numbers, and numeric columns read by header name.
#include <charconv>
#include <cmath>
#include <istream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include "io/format.hpp"
#include "io/input_file.hpp"

namespace seatbench::io {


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

// "<path>: line N", where every message about a CSV row points
inline std::string CsvWhere(const std::string& path, std::size_t line) {
  return path + ": line " + std::to_string(line);
}

// throws "<path>: line N: column 'x' appears twice in the header (fields i and j)" when one of
// the `wanted` columns is given twice: which one would be read is a guess
template <class S>
void CheckUniqueColumns(const std::vector<S>& header, const std::vector<std::string>& wanted, const std::string& path,
                        std::size_t line) {
  for (const std::string& name : wanted) {
    std::size_t first = header.size();
    for (std::size_t j = 0; j < header.size(); ++j) {
      if (std::string_view(header[j]) != name) continue;
      if (first == header.size()) {
        first = j;
        continue;
      }
      throw std::invalid_argument(CsvWhere(path, line) + ": column '" + Shorten(name) +
                                  "' appears twice in the header (fields " + std::to_string(first + 1) + " and " +
                                  std::to_string(j + 1) + "); keep one");
    }
  }
}

// the file opened for reading; throws std::invalid_argument "<path>: …" for anything but a
// regular file of bounded size (OpenInputStream)
inline std::istringstream OpenCsv(const std::string& path) { return OpenInputStream(path); }

inline bool ParseNumber(std::string_view text, double& value) {
  if (!text.empty() && text.front() == '+') text.remove_prefix(1);
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  return !text.empty() && error == std::errc() && end == text.data() + text.size() &&
         std::isfinite(value);
}

struct CsvColumnRequest {
  std::string name;
  bool required = true;
};

struct CsvColumns {
  std::vector<std::string> header;
  std::size_t header_line = 0;  // its line number (1-based)
  // one vector per request, in request order; empty for an absent optional column
  std::vector<std::vector<double>> values;
  std::vector<bool> present;
  std::vector<std::size_t> lines;  // file line number (1-based) of each kept row
  std::size_t skipped_rows = 0;
  std::vector<std::size_t> skipped_lines;  // the first kMaxListedLines skipped
  static constexpr std::size_t kMaxListedLines = 20;
};

// Reads the requested numeric columns of comma-separated text. The header is the first line
// that is neither blank nor a '#' comment (a UTF-8 BOM and surrounding double quotes are
// stripped); blank and comment lines are ignored. A row with too few fields or a value that
// is not a finite number throws std::invalid_argument "<source>: line N: …" + `skip_hint` (how
// the caller's user skips such rows, or empty), or is skipped and counted when skip_bad_rows.
// A requested column named twice in the header is an error.
CsvColumns ReadCsvColumns(std::istream& in, const std::string& source,
                          const std::vector<CsvColumnRequest>& columns, bool skip_bad_rows,
                          const std::string& skip_hint = "");

}  // namespace seatbench::io
