#include "io/csv.hpp"

#include <algorithm>

namespace seatbench::io {

CsvColumns ReadCsvColumns(std::istream& file, const std::string& path,
                          const std::vector<CsvColumnRequest>& columns, bool skip_bad_rows,
                          const std::string& skip_hint) {
  CsvColumns out;
  std::string line;
  std::size_t line_number = 0;
  bool has_header = false;
  while (std::getline(file, line)) {
    ++line_number;
    if (line_number == 1 && line.starts_with("\xEF\xBB\xBF")) line.erase(0, 3);
    const std::string_view trimmed = Trim(line);
    if (trimmed.empty() || trimmed.front() == '#') continue;
    has_header = true;
    break;
  }
  if (!has_header) throw std::invalid_argument(path + ": no header line");
  out.header_line = line_number;
  for (const auto field : SplitFields(Trim(line))) out.header.emplace_back(field);
  std::vector<std::string> wanted;
  wanted.reserve(columns.size());
  for (const CsvColumnRequest& c : columns) wanted.push_back(c.name);
  CheckUniqueColumns(out.header, wanted, path, line_number);

  // requested column → field index
  std::vector<std::size_t> index(columns.size(), 0);
  out.present.assign(columns.size(), false);
  out.values.resize(columns.size());
  std::size_t needed = 0;
  for (std::size_t c = 0; c < columns.size(); ++c) {
    const auto it = std::find(out.header.begin(), out.header.end(), columns[c].name);
    if (it == out.header.end()) {
      if (!columns[c].required) continue;
      std::string list;
      for (const auto& h : out.header) list += (list.empty() ? "'" : ", '") + h + "'";
      throw std::invalid_argument(CsvWhere(path, line_number) + ": no column '" +
                                  columns[c].name + "'; the header has " + Shorten(list, 400));
    }
    index[c] = static_cast<std::size_t>(it - out.header.begin());
    out.present[c] = true;
    needed = std::max(needed, index[c] + 1);
  }

  std::vector<double> row(columns.size());
  while (std::getline(file, line)) {
    ++line_number;
    const std::string_view trimmed = Trim(line);
    if (trimmed.empty() || trimmed.front() == '#') continue;
    const std::vector<std::string_view> fields = SplitFields(trimmed);
    std::string problem;
    if (fields.size() < needed) {
      problem = "expected at least " + std::to_string(needed) + " fields, found " +
                std::to_string(fields.size());
    } else {
      for (std::size_t c = 0; c < columns.size() && problem.empty(); ++c) {
        if (!out.present[c]) continue;
        if (!ParseNumber(fields[index[c]], row[c])) {
          problem = "column '" + columns[c].name + "': '" + Shorten(fields[index[c]]) +
                    "' is not a finite number";
        }
      }
    }
    if (!problem.empty()) {
      if (!skip_bad_rows) {
        throw std::invalid_argument(CsvWhere(path, line_number) + ": " + problem +
                                    skip_hint);
      }
      ++out.skipped_rows;
      if (out.skipped_lines.size() < CsvColumns::kMaxListedLines) out.skipped_lines.push_back(line_number);
      continue;
    }
    for (std::size_t c = 0; c < columns.size(); ++c) {
      if (out.present[c]) out.values[c].push_back(row[c]);
    }
    out.lines.push_back(line_number);
  }
  return out;
}

}  // namespace seatbench::io
